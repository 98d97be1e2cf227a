// CPU contrast enhancement (sequence_search.hpp): window sums from prefix sums in double, O(n)
// per column whatever the radius. The column is cut into segments of max(kSegment, 2R) entries
// spread over oneTBB tasks; each segment takes prefix sums afresh over its entries and the
// windows' reach beyond them (at most 2R more, so at most twice its own length: about 3 sums
// per entry with the level's, for every R):
//   - the sums are of d - c, c being the segment's first window mean, so the variance
//     S2/count - (S1/count)^2 does not cancel away the digits of a large common level, and the
//     prefix sums span at most 2 * max(kSegment, 2R) entries, which bounds the rounding they
//     carry;
//   - a flat window (all values equal) is recognised exactly, by counting the neighbouring pairs
//     inside the window that differ (integers, exact in double), not by a variance that rounding
//     can leave a little above zero. Such a window gives 0, as the reference's two-pass sum does.
// Measured e against the reference: within 1e-6 (tests/engine/sequence_search_test.cpp).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cpu/cpu_kernels.hpp"

namespace ratslam::engine::cpu {
namespace {

constexpr std::size_t kSegment = 256;  // entries between fresh windows (at least; 2R when wider)
constexpr std::size_t kSegmentsPerTask = 16;

// Per task: prefix sums over one segment's entries and the windows' reach beyond them.
struct Prefix {
  std::vector<double> s1, s2;   // of d - level and its square over [0, w) of the range
  std::vector<double> changes;  // differing neighbour pairs (w - 1, w), w in (first, w] (exact)
};

// e = (d - m) / s of one window, given its sums relative to `level`.
float enhanced(float d, double level, double s1, double s2, double changes, double count) {
  const double shifted_mean = s1 / count;
  const double variance = std::max(0.0, s2 / count - shifted_mean * shifted_mean);
  const double mean = level + shifted_mean;
  const double spread = std::sqrt(variance);
  return changes == 0.0 || spread <= 1e-12 * std::max(1.0, std::abs(mean))
             ? 0.0f
             : static_cast<float>((d - mean) / spread);
}

// Built twice, for AVX2 and for baseline x86-64, and picked at load time (as cpu/sad_match.cpp).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RATSLAM_ENHANCE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RATSLAM_ENHANCE_CLONES
#endif

// `count` untruncated windows of `width` entries: entry t's window sums are s[t + width] - s[t]
// and its differing pairs changes[t + width - 1] - changes[t]. Branch-free (the value computed
// for every window, a flat one's division by zero discarded) so that it vectorises; that needs
// -fno-math-errno and -fno-trapping-math, which engine/CMakeLists.txt gives this file.
RATSLAM_ENHANCE_CLONES void enhance_full_windows(const float* d, std::size_t count,
                                                 std::size_t width, double level, const double* s1,
                                                 const double* s2, const double* changes,
                                                 float* e) {
  const double inverse_count = 1.0 / static_cast<double>(width);
  for (std::size_t t = 0; t < count; ++t) {
    const double shifted_mean = (s1[t + width] - s1[t]) * inverse_count;
    const double variance =
        std::max(0.0, (s2[t + width] - s2[t]) * inverse_count - shifted_mean * shifted_mean);
    const double spread = std::sqrt(variance);
    const double mean = level + shifted_mean;
    const double value = (static_cast<double>(d[t]) - mean) / spread;
    const bool flat = (changes[t + width - 1] - changes[t] == 0.0) |
                      (spread <= 1e-12 * std::max(1.0, std::abs(mean)));
    e[t] = flat ? 0.0f : static_cast<float>(value);
  }
}

// One segment [begin, end) of the column d[0..n).
void enhance_segment(const float* d, std::size_t n, std::size_t r, std::size_t begin,
                     std::size_t end, Prefix& p, float* e) {
  const std::size_t first = begin > r ? begin - r : 0;  // every window lies in [first, last]
  const std::size_t last = std::min(n - 1, end - 1 + r);
  const std::size_t span = last - first + 1;
  // The level: the segment's first window mean, so the sums stay near zero.
  const std::size_t hi0 = std::min(n - 1, begin + r);
  double level = 0.0;
  for (std::size_t w = first; w <= hi0; ++w) level += d[w];
  level /= static_cast<double>(hi0 - first + 1);

  p.s1.resize(span + 1);
  p.s2.resize(span + 1);
  p.changes.resize(span);
  p.s1[0] = p.s2[0] = 0.0;
  p.changes[0] = 0.0;
  for (std::size_t w = 0; w < span; ++w) {
    const double x = d[first + w] - level;
    p.s1[w + 1] = p.s1[w] + x;
    p.s2[w + 1] = p.s2[w] + x * x;
    if (w > 0) p.changes[w] = p.changes[w - 1] + (d[first + w] != d[first + w - 1] ? 1.0 : 0.0);
  }
  // Window [lo, hi] in range indices: sums s[hi + 1] - s[lo], pairs changes[hi] - changes[lo].
  auto window = [&](std::size_t i, std::size_t lo, std::size_t hi) {
    e[i] = enhanced(d[i], level, p.s1[hi + 1] - p.s1[lo], p.s2[hi + 1] - p.s2[lo],
                    p.changes[hi] - p.changes[lo], static_cast<double>(hi - lo + 1));
  };
  // Untruncated windows (the bulk) in a loop of fixed shape, which vectorises; the ends apart.
  const std::size_t full_begin = std::max(begin, r), full_end = std::min(end, n > r ? n - r : 0);
  std::size_t i = begin;
  for (; i < std::min(end, full_begin); ++i)
    window(i, (i > r ? i - r : 0) - first, std::min(n - 1, i + r) - first);
  if (full_end > i) {
    const std::size_t at = i - r - first;  // range index of entry i's window
    enhance_full_windows(d + i, full_end - i, 2 * r + 1, level, p.s1.data() + at, p.s2.data() + at,
                         p.changes.data() + at, e + i);
    i = full_end;
  }
  for (; i < end; ++i) window(i, (i > r ? i - r : 0) - first, std::min(n - 1, i + r) - first);
}

}  // namespace

void contrast_enhancement(const float* distances, std::size_t n, int radius, float* enhanced) {
  const std::size_t r = static_cast<std::size_t>(radius);
  // A segment no shorter than its windows' reach, so its prefix sums cost O(its length).
  const std::size_t segment = std::max(kSegment, 2 * r);
  const std::size_t segments = (n + segment - 1) / segment;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, segments, kSegmentsPerTask),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      Prefix prefix;
                      for (std::size_t s = range.begin(); s != range.end(); ++s)
                        enhance_segment(distances, n, r, s * segment,
                                        std::min(n, (s + 1) * segment), prefix, enhanced);
                    });
}

}  // namespace ratslam::engine::cpu
