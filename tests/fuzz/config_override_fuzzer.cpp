// Fuzzes the --set SECTION.KEY=VALUE parser (config/ini_config.hpp, apply_config_overrides).
// Contract: any list of assignments (the input's lines) either gives a configuration that passes
// validate() and prints as INI that reads back to the same text, or throws ConfigError; any other
// exception, a crash or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "config/ini_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<std::string> assignments;
  for (std::string line; std::getline(in, line);) assignments.push_back(line);
  try {
    const ratslam::SystemConfig config =
        ratslam::apply_config_overrides(ratslam::preset_config("demo"), assignments);
    const std::string ini = ratslam::format_ini_config(config);
    try {
      config.validate();
      if (ratslam::format_ini_config(ratslam::parse_ini_config(ini, "printed")) != ini)
        std::abort();
    } catch (...) {
      std::abort();
    }
  } catch (const ratslam::ConfigError&) {
    // Rejected with a message naming the assignment.
  }
  return 0;
}
