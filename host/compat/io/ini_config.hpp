// Transitional: the INI configuration moved to config/ini_config.hpp (it fills a whole
// SystemConfig). Only the map store still includes it by this name; this folder is on
// ratslam_store's include path alone and goes when the store includes config/ini_config.hpp.
#pragma once

#include "config/ini_config.hpp"
