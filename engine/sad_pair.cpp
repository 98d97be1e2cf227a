// The best SAD of one pair of row-major templates (sad_match.hpp's best_sad): the host-side
// comparison that the Vulkan backend's fallbacks and the host's one-pair distances share.
#include <cstdlib>

#include "ratslam/engine/sad_match.hpp"

namespace ratslam::engine {

std::uint32_t best_sad(const SadShape& shape, const std::uint8_t* query,
                       const std::uint8_t* stored) {
  const int width = shape.width;
  const int last = shape.panoramic ? width - 1 : 2 * shape.shift;
  const int compared = shape.panoramic ? width : width - 2 * shape.shift;
  std::uint32_t best = SadMatch::kNoMatch;
  for (int o = 0; o <= last; o += shape.step) {
    std::uint32_t sum = 0;
    // Rows stop once the sum passes the best: the offset can then only lose.
    for (int y = 0; y < shape.height && sum < best; ++y) {
      const std::uint8_t* q = query + static_cast<std::size_t>(y) * width;
      const std::uint8_t* t = stored + static_cast<std::size_t>(y) * width;
      if (shape.panoramic) {
        // Query column c against stored column (c + o) mod width, in two straight runs.
        const int wrap = width - o;
        for (int c = 0; c < wrap; ++c) sum += static_cast<std::uint32_t>(std::abs(q[c] - t[c + o]));
        for (int c = wrap; c < width; ++c)
          sum += static_cast<std::uint32_t>(std::abs(q[c] - t[c - wrap]));
      } else {
        // Query columns [S, X-S) against stored columns [o, o + X - 2S).
        const std::uint8_t* qs = q + shape.shift;
        const std::uint8_t* ts = t + o;
        for (int c = 0; c < compared; ++c)
          sum += static_cast<std::uint32_t>(std::abs(qs[c] - ts[c]));
      }
    }
    if (sum < best) best = sum;
  }
  return best;
}

}  // namespace ratslam::engine
