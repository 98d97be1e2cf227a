// Fuzzes the odometry CSV reader. Contract: any text either gives samples whose values are all
// finite and whose times strictly increase, or throws InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto samples = ratslam::parse_odometry_csv(text, "fuzz.csv");
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const auto& s = samples[i];
      if (!std::isfinite(s.time) || !std::isfinite(s.vtrans) || !std::isfinite(s.vrot))
        std::abort();
      if (i > 0 && !(s.time > samples[i - 1].time)) std::abort();
    }
  } catch (const ratslam::InputError&) {
  }
  return 0;
}
