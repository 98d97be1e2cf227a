// CPU contrast enhancement (sequence_search.hpp): sliding window sums in double, O(n) per column
// whatever the radius. The column is cut into segments of kSegment entries spread over oneTBB
// tasks; each segment starts its window afresh and slides it across the segment:
//   - the sums are of d - c, c being the segment's first window mean, so the variance
//     S2/count - (S1/count)^2 does not cancel away the digits of a large common level, and the
//     rounding that adding and removing values leaves behind stays within kSegment steps;
//   - a flat window (all values equal) is recognised exactly, by counting the neighbouring pairs
//     inside the window that differ (an integer), not by a variance that rounding can leave a
//     little above zero. Such a window gives 0, as the reference's two-pass sum does.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "cpu/cpu_kernels.hpp"

namespace ratslam::engine::cpu {
namespace {

constexpr std::size_t kSegment = 256;  // entries between fresh windows
constexpr std::size_t kSegmentsPerTask = 16;

// One segment [begin, end) of the column d[0..n).
void enhance_segment(const float* d, std::size_t n, std::size_t r, std::size_t begin,
                     std::size_t end, float* e) {
  // The pair (w - 1, w) differs; counted for w in (lo, hi] of a window [lo, hi].
  auto differs = [d](std::size_t w) { return w > 0 && d[w] != d[w - 1] ? 1 : 0; };
  std::size_t lo = begin > r ? begin - r : 0;
  std::size_t hi = std::min(n - 1, begin + r);
  double level = 0.0;
  for (std::size_t w = lo; w <= hi; ++w) level += d[w];
  level /= static_cast<double>(hi - lo + 1);
  double s1 = 0.0, s2 = 0.0;
  long changes = 0;
  for (std::size_t w = lo; w <= hi; ++w) {
    const double x = d[w] - level;
    s1 += x;
    s2 += x * x;
    if (w > lo) changes += differs(w);
  }
  for (std::size_t i = begin; i < end; ++i) {
    if (i > begin) {  // slide from i - 1: add the new right end before dropping the left one
      if (i + r <= n - 1) {
        hi = i + r;
        const double x = d[hi] - level;
        s1 += x;
        s2 += x * x;
        changes += differs(hi);
      }
      if (i > r) {
        const double x = d[lo] - level;
        s1 -= x;
        s2 -= x * x;
        ++lo;
        changes -= differs(lo);
      }
    }
    const double count = static_cast<double>(hi - lo + 1);
    const double shifted_mean = s1 / count;
    const double variance = std::max(0.0, s2 / count - shifted_mean * shifted_mean);
    const double mean = level + shifted_mean;
    const double spread = std::sqrt(variance);
    e[i] = changes == 0 || spread <= 1e-12 * std::max(1.0, std::abs(mean))
               ? 0.0f
               : static_cast<float>((d[i] - mean) / spread);
  }
}

}  // namespace

void contrast_enhancement(const float* distances, std::size_t n, int radius, float* enhanced) {
  const std::size_t r = static_cast<std::size_t>(radius);
  const std::size_t segments = (n + kSegment - 1) / kSegment;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segments, kSegmentsPerTask),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t s = range.begin(); s != range.end(); ++s)
                        enhance_segment(distances, n, r, s * kSegment,
                                        std::min(n, (s + 1) * kSegment), enhanced);
                    });
}

}  // namespace ratslam::engine::cpu
