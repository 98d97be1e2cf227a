// Fuzzes the TUC dataset reader. Contract: any text either gives measurements whose values are
// all finite, each type's times in order, every loop pointing back in time with a similarity in
// [0, 1], or throws InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/frame_source.hpp"
#include "io/tuc_dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ratslam::TucDataset d = ratslam::parse_tuc_dataset(text, "fuzz.txt");
    for (std::size_t i = 0; i < d.odometry.size(); ++i) {
      const auto& o = d.odometry[i];
      if (!std::isfinite(o.time) || !std::isfinite(o.vx) || !std::isfinite(o.vy) ||
          !std::isfinite(o.omega))
        std::abort();
      if (i > 0 && !(o.time > d.odometry[i - 1].time)) std::abort();
    }
    for (std::size_t i = 0; i < d.loops.size(); ++i) {
      const auto& l = d.loops[i];
      if (!(l.t2 < l.t1) || !(l.similarity >= 0.0 && l.similarity <= 1.0)) std::abort();
      if (!d.odometry.empty() && l.t2 < d.odometry.front().time) std::abort();
      if (i > 0 && l.t1 < d.loops[i - 1].t1) std::abort();
    }
    for (std::size_t i = 0; i < d.positions.size(); ++i) {
      const auto& p = d.positions[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) std::abort();
      if (i > 0 && !(p.time > d.positions[i - 1].time)) std::abort();
    }
    for (std::size_t i = 1; i < d.headings.size(); ++i)
      if (!(d.headings[i].time > d.headings[i - 1].time)) std::abort();
  } catch (const ratslam::InputError&) {
  }
  return 0;
}
