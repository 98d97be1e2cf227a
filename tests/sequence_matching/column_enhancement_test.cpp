// enhance_entries (column_enhancement.hpp): every entry bit for bit the definition's two-pass
// double sums, whichever of its lanes or its truncated-window path computes it.
#include "sequence_matching/column_enhancement.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace ratslam::sequence_matching {
namespace {

// The definition (sequence_search.hpp), one entry at a time, written out here on its own.
float by_definition(const std::vector<float>& d, long long i, long long radius) {
  const long long n = static_cast<long long>(d.size());
  const long long lo = std::max(0LL, i - radius), hi = std::min(n - 1, i + radius);
  double sum = 0.0;
  for (long long w = lo; w <= hi; ++w) sum += d[static_cast<std::size_t>(w)];
  const double count = static_cast<double>(hi - lo + 1), mean = sum / count;
  double squares = 0.0;
  for (long long w = lo; w <= hi; ++w) {
    const double x = d[static_cast<std::size_t>(w)] - mean;
    squares += x * x;
  }
  const double s = std::sqrt(squares / count);
  if (s <= 1e-12 * std::max(1.0, std::abs(mean))) return 0.0f;
  return static_cast<float>((d[static_cast<std::size_t>(i)] - mean) / s);
}

// enhance_entries over [from, to], given only the entries those windows read.
std::vector<float> enhanced(const std::vector<float>& d, long long from, long long to,
                            long long radius) {
  const long long n = static_cast<long long>(d.size());
  const long long raw_lo = std::max(0LL, from - radius), raw_hi = std::min(n - 1, to + radius);
  const std::vector<float> raw(d.begin() + raw_lo, d.begin() + raw_hi + 1);
  std::vector<float> out(static_cast<std::size_t>(to - from + 1), -7.0f);
  enhance_entries(raw.data(), raw_lo, n, radius, from, to, out.data());
  return out;
}

TEST(ColumnEnhancement, EveryStretchIsTheDefinitionBitForBit) {
  std::mt19937 random(5);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int compared = 0;
  for (long long n : {1LL, 2LL, 5LL, 21LL, 22LL, 40LL, 97LL})
    for (long long radius : {0LL, 1LL, 3LL, 10LL}) {
      std::vector<float> d(static_cast<std::size_t>(n));
      // Values of very different magnitudes (1e-12 to 1e9), where rounding is most fragile.
      for (float& x : d) x = unit(random) * std::pow(10.0f, static_cast<float>(random() % 21) - 12);
      for (long long from = 0; from < n; from += 3)
        for (long long to = from; to < n; to += 4) {
          const std::vector<float> got = enhanced(d, from, to, radius);
          for (long long i = from; i <= to; ++i) {
            const float want = by_definition(d, i, radius);
            EXPECT_EQ(got[static_cast<std::size_t>(i - from)], want)
                << "n " << n << " R " << radius << " [" << from << ", " << to << "] entry " << i;
            ++compared;
          }
        }
    }
  EXPECT_GT(compared, 3000);
}

TEST(ColumnEnhancement, AFlatWindowGivesZeroAndAStepItsZScore) {
  // 30 equal entries then 30 others: windows inside either half are flat (0); a window across
  // the step holds two values, so its entries are +-1 times the share that makes them z-scores.
  std::vector<float> d(60, 0.25f);
  std::fill(d.begin() + 30, d.end(), 0.75f);
  const std::vector<float> got = enhanced(d, 0, 59, 2);
  for (long long i = 0; i < 60; ++i) {
    const float e = got[static_cast<std::size_t>(i)];
    if (i < 28 || i > 31) {
      EXPECT_EQ(e, 0.0f) << i;
    } else {
      // Window of 5 around i with a values of 0.25 (i < 30: the entry is one of them).
      const int low = static_cast<int>(std::clamp(30 - (i - 2), 0LL, 5LL));
      const double p = low / 5.0, mean = 0.25 * p + 0.75 * (1 - p);
      const double s = 0.5 * std::sqrt(p * (1 - p));
      const double want = ((i < 30 ? 0.25 : 0.75) - mean) / s;
      EXPECT_NEAR(e, want, 1e-5) << i;
      EXPECT_EQ(e, by_definition(d, i, 2)) << i;
    }
  }
}

}  // namespace
}  // namespace ratslam::sequence_matching
