// Reading OpenRatSLAM's INI configuration files (sections [general], [ratslam],
// [visual_odometry], [draw]) into a SystemConfig, and the built-in presets. [hsi] (ours) holds
// the HSI front end's parameters, [sequence] (ours) those of sequence matching.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "config/system_config.hpp"

namespace ratslam {

//! Thrown for a malformed file, an unknown section or key, or a bad value; what() names the
//! file, the line and the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Parses INI text. Keys absent from the text keep the values already in `base` (the OpenRatSLAM
//! code defaults when `base` is default-constructed). Accepts `key=value` and `key = value`,
//! CRLF line ends, blank and whitespace-only lines, `#`/`;` comments. The [draw] keys that
//! OpenRatSLAM reads (enable, vt_window_width, vt_window_height, posecells_size, exp_map_size,
//! media_path, image_file: viewer settings) are accepted and ignored; any other key there is an
//! error. `source_name` appears in error messages.
//! Validates the result (ParameterError is rethrown as ConfigError naming the key).
SystemConfig parse_ini_config(const std::string& text, const std::string& source_name,
                              SystemConfig base = SystemConfig{});

//! Reads and parses a file; throws ConfigError if it cannot be read.
SystemConfig load_ini_config(const std::string& path, SystemConfig base = SystemConfig{});

//! Applies `--set SECTION.KEY=VALUE` overrides in order, each parsed and checked as the same key
//! in a file would be, then validates the result. Throws ConfigError naming the assignment, e.g.
//! "--set ratslam.vt_match_threshold=x: key 'vt_match_threshold': value 'x' is not a finite
//! number", or an unknown key with the section's valid keys.
SystemConfig apply_config_overrides(SystemConfig config,
                                    const std::vector<std::string>& assignments);

//! One key of a SystemConfig and its value as INI text.
struct ConfigEntry {
  std::string section, key, value;
};
//! Every key parse_ini_config understands, with its value in `config`, in a fixed order. Numbers
//! are written in the shortest form that reads back to the same value exactly.
std::vector<ConfigEntry> config_entries(const SystemConfig& config);
//! INI text holding every key; parse_ini_config reads it back to an identical SystemConfig.
std::string format_ini_config(const SystemConfig& config);

//! Built-in presets: "stlucia", "irat", "oxford" (OpenRatSLAM's shipped configs), "demo"
//! (the generated route), "gardens_point", "tuc" and "general" (the commands' default: any
//! image size). Throws ConfigError naming the preset and listing the valid ones.
SystemConfig preset_config(const std::string& name);
std::vector<std::string> preset_names();

}  // namespace ratslam
