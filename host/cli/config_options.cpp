// The shared parameter options (cli/config_options.hpp).
#include "cli/config_options.hpp"

#include <spdlog/spdlog.h>

#include <cstddef>
#include <filesystem>
#include <stdexcept>

#include "config/ini_config.hpp"

namespace ratslam::cli {

namespace {

// The pixel regions --no-crop resets: the image crop and the visual odometry's two regions.
constexpr int ViewTemplateParams::*kCropFields[] = {
    &ViewTemplateParams::image_crop_x_min, &ViewTemplateParams::image_crop_x_max,
    &ViewTemplateParams::image_crop_y_min, &ViewTemplateParams::image_crop_y_max};
constexpr int VisualOdometryParams::*kOdometryRegionFields[] = {
    &VisualOdometryParams::vtrans_image_x_min, &VisualOdometryParams::vtrans_image_x_max,
    &VisualOdometryParams::vtrans_image_y_min, &VisualOdometryParams::vtrans_image_y_max,
    &VisualOdometryParams::vrot_image_x_min,   &VisualOdometryParams::vrot_image_x_max,
    &VisualOdometryParams::vrot_image_y_min,   &VisualOdometryParams::vrot_image_y_max};

// Sets `fields` of `params` to their defaults (the full image); true if any was different.
template <typename Params, std::size_t N>
bool reset_to_defaults(Params& params, int Params::*const (&fields)[N]) {
  const Params defaults;
  bool changed = false;
  for (int Params::*field : fields) {
    changed = changed || params.*field != defaults.*field;
    params.*field = defaults.*field;
  }
  return changed;
}

}  // namespace

bool use_full_image(SystemConfig& c) {
  const bool view_changed = reset_to_defaults(c.view, kCropFields);
  const bool odometry_changed = reset_to_defaults(c.visual_odometry, kOdometryRegionFields);
  return view_changed || odometry_changed;
}

std::vector<LabelledConfig> ConfigChoice::resolve_all(const std::string& fallback) const {
  std::vector<LabelledConfig> configs;
  for (const std::string& f : files)
    configs.push_back({std::filesystem::path(f).stem().string(), load_ini_config(f)});
  for (const std::string& p : presets) configs.push_back({p, preset_config(p)});
  if (configs.empty()) {
    spdlog::info("no --config or --preset given: using the '{}' preset", fallback);
    configs.push_back({fallback, preset_config(fallback)});
  }
  for (LabelledConfig& c : configs) {
    if (!overrides.empty()) c.config = apply_config_overrides(c.config, overrides);
    if (no_crop && use_full_image(c.config)) c.label += "_nocrop";
  }
  return configs;
}

LabelledConfig ConfigChoice::resolve_one(const std::string& fallback) const {
  if (files.size() + presets.size() > 1)
    throw std::invalid_argument("give one --config or one --preset, not several");
  return resolve_all(fallback).front();
}

std::optional<SystemConfig> ConfigChoice::resolve_given() const {
  if (empty()) {
    if (!overrides.empty() || no_crop)
      throw std::invalid_argument(
          "--set and --no-crop change a configuration: give --config or --preset with them");
    return std::nullopt;
  }
  return resolve_one("").config;
}

void add_config_options(CLI::App* command, ConfigChoice& choice, ConfigCount count,
                        const std::string& preset_note) {
  const bool many = count == ConfigCount::kMany;
  std::string presets;
  for (const std::string& p : preset_names()) presets += (presets.empty() ? "" : ", ") + p;
  auto* config = command
                     ->add_option("--config", choice.files,
                                  many ? "OpenRatSLAM INI config (repeat: configurations side by "
                                         "side)"
                                       : "OpenRatSLAM INI config file (e.g. config_stlucia.txt)")
                     ->check(CLI::ExistingFile);
  auto* preset =
      command->add_option("--preset", choice.presets,
                          std::string("built-in parameter set") + (many ? " (repeat)" : "") + ": " +
                              presets + (preset_note.empty() ? "" : " (" + preset_note + ")"));
  if (!many) config->excludes(preset);  // more than one of either: resolve_one says so
  command->add_option("--set", choice.overrides,
                      "override one config key, SECTION.KEY=VALUE (repeatable), e.g. "
                      "--set ratslam.vt_match_threshold=0.1; `ratslam config` prints the keys");
  command->add_flag(
      "--no-crop", choice.no_crop,
      "drop the config's image crop and odometry regions (use the full image)" +
          std::string(many ? "; adds _nocrop to the names of the configs it changes" : ""));
}

}  // namespace ratslam::cli
