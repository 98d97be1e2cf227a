// Transitional: SystemConfig moved to config/system_config.hpp (it holds the front ends' and
// sequence matching's parameters, which the slam layer must not see). Only the map store still
// includes it by this name; this folder is on ratslam_store's include path alone and goes when
// the store includes config/system_config.hpp.
#pragma once

#include "config/system_config.hpp"
