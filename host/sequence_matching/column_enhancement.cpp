// Contrast enhancement of a column stretch (column_enhancement.hpp).
#include "sequence_matching/column_enhancement.hpp"

#include <algorithm>
#include <cmath>

namespace ratslam::sequence_matching {
namespace {

// Built for AVX2 and for baseline x86-64, picked at load time (as engine/cpu/sad_match.cpp).
// No FMA clone: a fused multiply-add would round the squares otherwise than the baseline does.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define RATSLAM_ENHANCE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RATSLAM_ENHANCE_CLONES
#endif

constexpr int kLanes = 4;  // entries at a time: plain arrays the compiler vectorises

float enhanced(double d, double mean, double squares, double count) {
  const double spread = std::sqrt(squares / count);
  return spread <= 1e-12 * std::max(1.0, std::abs(mean)) ? 0.0f
                                                         : static_cast<float>((d - mean) / spread);
}

// One entry, its window truncated at the column's ends.
float enhance_one(const float* raw, long long raw_lo, long long n, long long radius, long long i) {
  const long long w_lo = std::max(0LL, i - radius), w_hi = std::min(n - 1, i + radius);
  double sum = 0.0;
  for (long long w = w_lo; w <= w_hi; ++w) sum += raw[w - raw_lo];
  const double count = static_cast<double>(w_hi - w_lo + 1);
  const double mean = sum / count;
  double squares = 0.0;
  for (long long w = w_lo; w <= w_hi; ++w) {
    const double d = raw[w - raw_lo] - mean;
    squares += d * d;
  }
  return enhanced(raw[i - raw_lo], mean, squares, count);
}

}  // namespace

RATSLAM_ENHANCE_CLONES void enhance_entries(const float* raw, long long raw_lo, long long n,
                                            long long radius, long long from, long long to,
                                            float* out) {
  // Entries whose window [i - radius, i + radius] lies inside the column.
  const long long whole_lo = std::max(from, radius), whole_hi = std::min(to, n - 1 - radius);
  long long i = from;
  for (; i <= to && i < whole_lo; ++i) out[i - from] = enhance_one(raw, raw_lo, n, radius, i);
  const double count = static_cast<double>(2 * radius + 1);
  for (; i + kLanes - 1 <= whole_hi; i += kLanes) {
    const float* window = raw + (i - radius - raw_lo);  // lane j's window starts at window + j
    double sum[kLanes] = {}, mean[kLanes], squares[kLanes] = {};
    for (long long t = 0; t <= 2 * radius; ++t)
      for (int j = 0; j < kLanes; ++j) sum[j] += window[t + j];
    for (int j = 0; j < kLanes; ++j) mean[j] = sum[j] / count;
    for (long long t = 0; t <= 2 * radius; ++t)
      for (int j = 0; j < kLanes; ++j) {
        const double d = window[t + j] - mean[j];
        squares[j] += d * d;
      }
    for (int j = 0; j < kLanes; ++j)
      out[i + j - from] = enhanced(raw[i + j - raw_lo], mean[j], squares[j], count);
  }
  for (; i <= to; ++i) out[i - from] = enhance_one(raw, raw_lo, n, radius, i);
}

}  // namespace ratslam::sequence_matching
