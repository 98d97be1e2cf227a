// Fuzzes the OpenRatSLAM INI parser. Contract: any text either parses into a configuration that
// passes validate() or throws ConfigError; any other exception, a crash or a sanitizer report is a
// bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "config/ini_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ratslam::SystemConfig config = ratslam::parse_ini_config(text, "fuzz.ini");
    // What the parser accepted must be a valid configuration (parse validates; a second
    // validation must agree).
    try {
      config.validate();
    } catch (...) {
      std::abort();
    }
  } catch (const ratslam::ConfigError&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  return 0;
}
