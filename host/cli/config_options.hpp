// --config, --preset, --set and --no-crop: how every subcommand that runs the system chooses its
// parameters, so that run, eval, localise and match accept the same options with one meaning.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "config/system_config.hpp"

namespace ratslam::cli {

struct LabelledConfig {
  std::string label;  //!< the file's stem or the preset's name; "_nocrop" added by --no-crop
  SystemConfig config;
};

struct ConfigChoice {
  std::vector<std::string> files;      //!< --config
  std::vector<std::string> presets;    //!< --preset
  std::vector<std::string> overrides;  //!< --set SECTION.KEY=VALUE, applied to each config
  bool no_crop = false;                //!< --no-crop

  bool empty() const { return files.empty() && presets.empty(); }
  //! Every configuration chosen, files first, each with the overrides and --no-crop applied;
  //! the `fallback` preset (said in the log) when none was given.
  std::vector<LabelledConfig> resolve_all(const std::string& fallback) const;
  //! The one configuration of a command that takes one (at most one --config or --preset).
  LabelledConfig resolve_one(const std::string& fallback) const;
  //! Like resolve_one, but none when neither --config nor --preset was given (localise: the
  //! map's own); --set and --no-crop then need one of them.
  std::optional<SystemConfig> resolve_given() const;
};

enum class ConfigCount {
  kOne,   //!< at most one --config or --preset
  kMany,  //!< each repeatable (eval: configurations side by side)
};

//! Adds --config, --preset, --set and --no-crop. `preset_note` ends the --preset help line (the
//! command's default).
void add_config_options(CLI::App* command, ConfigChoice& choice, ConfigCount count,
                        const std::string& preset_note);

//! Drops the image crop and the visual-odometry regions (the full image), for datasets whose
//! image size differs from the one a config's pixel regions were written for. True if anything
//! changed.
bool use_full_image(SystemConfig& config);

}  // namespace ratslam::cli
