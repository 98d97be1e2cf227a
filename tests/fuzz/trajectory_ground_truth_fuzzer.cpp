// Fuzzes the trajectory ground-truth reader (time,x,y[,th] CSV or TUC point2 lines). Contract: any
// text either gives at least one position, all finite, times strictly increasing, or throws
// InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "eval/trajectory_error.hpp"
#include "io/frame_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto truth = ratslam::eval::parse_trajectory_ground_truth(text, "fuzz.csv");
    if (truth.empty()) std::abort();
    for (std::size_t i = 0; i < truth.size(); ++i) {
      const auto& p = truth[i];
      if (!std::isfinite(p.time) || !std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
      if (i > 0 && !(p.time > truth[i - 1].time)) std::abort();
    }
  } catch (const ratslam::InputError&) {
  }
  return 0;
}
