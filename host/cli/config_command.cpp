// `ratslam config`: a preset or a config file, with --set overrides, printed as INI holding every
// key, so that a user can start a file of their own from it (or list the presets).
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "cli/commands.hpp"
#include "cli/config_options.hpp"
#include "config/ini_config.hpp"

namespace ratslam::cli {
namespace {

struct ConfigArguments {
  ConfigChoice choice;
  bool list = false;
};

void execute(const ConfigArguments& args) {
  if (args.list) {
    for (const std::string& name : preset_names()) std::printf("%s\n", name.c_str());
    return;
  }
  if (args.choice.empty())
    throw std::invalid_argument("give --preset NAME or --config FILE (or --list for the presets)");
  const LabelledConfig c = args.choice.resolve_one("");
  std::printf("# %s\n%s", c.label.c_str(), format_ini_config(c.config).c_str());
}

}  // namespace

void add_config_command(CLI::App& app) {
  auto args = std::make_shared<ConfigArguments>();
  CLI::App* cmd = app.add_subcommand(
      "config", "Print a preset or a config file (with --set overrides) as INI with every key");
  add_config_options(cmd, args->choice, ConfigCount::kOne, "");
  cmd->add_flag("--list", args->list, "list the built-in presets, one per line");
  cmd->callback([args] { execute(*args); });
}

}  // namespace ratslam::cli
