// ViewTemplateMatcher: SAD search over shifts (normal) and circular shifts (panoramic), the mean
// pre-filter and the tie-break (reference §3). Templates are quantised to 8 bits, so most inputs
// are built from integer levels k as k/255: the expected errors are then exact, an integer SAD
// over 255 * compared pixels, and are worked out by hand.
#include "slam/view_template_matcher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace ratslam {
namespace {

constexpr double kTol = 1e-12;
constexpr double kPi = 3.14159265358979323846;

ViewTemplate make_template(std::vector<double> pixels) {
  ViewTemplate t;
  t.mean = std::accumulate(pixels.begin(), pixels.end(), 0.0) / pixels.size();
  t.pixels = std::move(pixels);
  return t;
}

// A template of 8-bit levels: pixel i is levels[i] / 255, which quantises back to levels[i].
ViewTemplate from_levels(const std::vector<int>& levels) {
  std::vector<double> pixels(levels.size());
  std::transform(levels.begin(), levels.end(), pixels.begin(), [](int k) { return k / 255.0; });
  return make_template(std::move(pixels));
}

// Error of an 8-bit SAD over `pixels` compared pixels.
double sad_error(int sad, int pixels) { return sad / (255.0 * pixels); }

ViewTemplateParams normal_params(int cells_x, int cells_y, int shift, int step) {
  ViewTemplateParams p;
  p.template_x_size = cells_x;
  p.template_y_size = cells_y;
  p.vt_shift_match = shift;
  p.vt_step_match = step;
  p.vt_match_threshold = 1.0;  // pre-filter off unless a test sets it
  return p;
}

ViewTemplateParams panoramic_params(int cells_x, int cells_y, int step) {
  ViewTemplateParams p = normal_params(cells_x, cells_y, 0, step);
  p.vt_panoramic = true;
  return p;
}

// Stored template: two rows of six levels (mostly distinct).
const std::vector<int> kStored = {230, 26,  128, 77,  204, 51,    // row 0
                                  102, 179, 0,   153, 26,  255};  // row 1

// Query whose central columns 1..4 equal stored columns 2..5 (offset o = 2, shift +1), with
// one level off in each row (+13 in row 0, +12 in row 1: SAD 25). Edge columns are junk that
// must never be compared.
const std::vector<int> kQuery = {255, 128, 77,  204, 64,  255,   // row 0
                                 255, 0,   153, 38,  255, 255};  // row 1

TEST(ViewTemplateMatcher, EmptyStoreMatchesNothing) {
  const ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  const TemplateMatch m = matcher.match(from_levels(kQuery));
  EXPECT_EQ(m.template_id, -1);
  EXPECT_EQ(m.error, std::numeric_limits<double>::infinity());
  EXPECT_EQ(matcher.size(), 0u);
}

TEST(ViewTemplateMatcher, FindsShiftAndExactError) {
  ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  EXPECT_EQ(matcher.add(from_levels(kStored)), 0);
  const TemplateMatch m = matcher.match(from_levels(kQuery));
  EXPECT_EQ(m.template_id, 0);
  EXPECT_EQ(m.offset, 2);
  EXPECT_DOUBLE_EQ(m.error, sad_error(13 + 12, 4 * 2));  // SAD / (255 * (X - 2S) * Y)
  EXPECT_EQ(m.relative_rad, 0.0);
}

TEST(ViewTemplateMatcher, StepSkipsOffsets) {
  // With step 2 only offsets 0 and 2 exist; a query matching at offset 1 is not found there.
  // (A ramp of 32 levels a column, so that the two remaining offsets tie exactly.)
  const std::vector<int> ramp = {0, 32, 64, 96, 128, 160};
  ViewTemplateMatcher matcher(normal_params(6, 1, 1, 2));
  matcher.add(from_levels(ramp));
  const TemplateMatch m = matcher.match(from_levels(ramp));
  EXPECT_EQ(m.template_id, 0);
  EXPECT_EQ(m.offset, 0);  // offsets 0 and 2 tie (every column off by 32); lowest wins
  EXPECT_DOUBLE_EQ(m.error, sad_error(4 * 32, 4));  // = 32/255; offset 1 would give 0
}

TEST(ViewTemplateMatcher, IdenticalTemplateMatchesAtZeroShift) {
  ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  matcher.add(from_levels(kStored));
  const TemplateMatch m = matcher.match(from_levels(kStored));
  EXPECT_EQ(m.offset, 1);  // o = S
  EXPECT_EQ(m.error, 0.0);
}

TEST(ViewTemplateMatcher, PanoramicFindsCircularShift) {
  const std::vector<int> stored = {26, 230, 77, 179, 128, 51, 204, 102};
  for (int shift : {0, 3, 4, 5}) {
    ViewTemplateMatcher matcher(panoramic_params(8, 1, 1));
    matcher.add(from_levels(stored));
    std::vector<int> query(8);
    for (int c = 0; c < 8; ++c) query[c] = stored[(c + shift) % 8];
    query[6] += 20;  // SAD 20 over all 8 pixels
    const TemplateMatch m = matcher.match(from_levels(query));
    SCOPED_TRACE(shift);
    EXPECT_EQ(m.template_id, 0);
    EXPECT_EQ(m.offset, shift);
    EXPECT_DOUBLE_EQ(m.error, sad_error(20, 8));
    const double expected_rad = shift == 5 ? -3.0 * kPi / 4 : 2.0 * kPi * shift / 8;
    EXPECT_NEAR(m.relative_rad, expected_rad, kTol);  // shift 4 gives +pi, not -pi
  }
}

TEST(ViewTemplateMatcher, PanoramicComparesAllRows) {
  ViewTemplateMatcher matcher(panoramic_params(4, 2, 1));
  matcher.add(make_template({0.0, 0.1, 0.2, 0.3, 0.5, 0.6, 0.7, 0.8}));
  // Shifted by one column in both rows; row 1 differs by 0.1 in every column.
  const TemplateMatch m = matcher.match(make_template({0.1, 0.2, 0.3, 0.0, 0.7, 0.8, 0.9, 0.6}));
  EXPECT_EQ(m.offset, 1);
  EXPECT_NEAR(m.error, 0.4 / 8, kTol);
  EXPECT_NEAR(m.relative_rad, kPi / 2, kTol);
}

TEST(ViewTemplateMatcher, MeanFilterSkipsDistantTemplates) {
  // Compared columns 1..2 are identical (SAD 0), but the means are 0.25 vs 0.75.
  const ViewTemplate query = make_template({0.0, 0.5, 0.5, 0.0});
  const ViewTemplate stored = make_template({1.0, 0.5, 0.5, 1.0});
  ViewTemplateParams p = normal_params(4, 1, 1, 1);
  p.vt_match_threshold = 0.49;  // 0.5 > 0.49 + 0.005: skipped
  ViewTemplateMatcher strict(p);
  strict.add(stored);
  EXPECT_EQ(strict.match(query).template_id, -1);
  EXPECT_EQ(strict.match(query).error, std::numeric_limits<double>::infinity());

  p.vt_match_threshold = 0.5;  // within threshold + 0.005
  ViewTemplateMatcher loose(p);
  loose.add(stored);
  const TemplateMatch m = loose.match(query);
  EXPECT_EQ(m.template_id, 0);
  EXPECT_EQ(m.error, 0.0);
}

TEST(ViewTemplateMatcher, MeanFilterUsesSlack) {
  // 4x1, shift 1: the filter sees all 4 pixels, the SAD only columns 1..2. The limit on the
  // 8-bit sums is floor((0.03 + 0.005) * 255 * 4) = floor(35.7) = 35.
  ViewTemplateParams p = normal_params(4, 1, 1, 1);
  p.vt_match_threshold = 0.03;
  ViewTemplateMatcher matcher(p);
  // Sum 436, 36 above the query's: skipped, although its SAD at offset 0 would be 0.
  matcher.add(from_levels({100, 100, 100, 136}));
  // Sum 364, 36 below: skipped likewise (SAD 0 at offset 0).
  matcher.add(from_levels({100, 100, 100, 64}));
  // Sum 435, exactly at the limit: kept, although its mean differs by 35/1020 > 0.03. Best SAD
  // 10 (offsets 0 and 1; offset 2 gives 25).
  matcher.add(from_levels({100, 110, 100, 125}));
  const TemplateMatch m = matcher.match(from_levels({100, 100, 100, 100}));  // sum 400
  EXPECT_EQ(m.template_id, 2);
  EXPECT_EQ(m.offset, 0);
  EXPECT_DOUBLE_EQ(m.error, sad_error(10, 2));

  // Alone, the templates just past the limit are not compared at all.
  ViewTemplateMatcher past(p);
  past.add(from_levels({100, 100, 100, 136}));
  past.add(from_levels({100, 100, 100, 64}));
  EXPECT_EQ(past.match(from_levels({100, 100, 100, 100})).template_id, -1);
}

TEST(ViewTemplateMatcher, TiesGoToLowestIdThenOffset) {
  ViewTemplateMatcher matcher(normal_params(6, 1, 2, 1));
  matcher.add(make_template({0.3, 0.3, 0.3, 0.3, 0.3, 0.3}));
  matcher.add(make_template({0.3, 0.3, 0.3, 0.3, 0.3, 0.3}));
  const TemplateMatch m = matcher.match(make_template({0.5, 0.5, 0.5, 0.5, 0.5, 0.5}));
  EXPECT_EQ(m.template_id, 0);
  EXPECT_EQ(m.offset, 0);
  EXPECT_NEAR(m.error, 0.2, kTol);
}

TEST(ViewTemplateMatcher, LaterBetterTemplateWins) {
  ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  matcher.add(make_template(std::vector<double>(12, 0.5)));
  matcher.add(from_levels(kStored));
  EXPECT_EQ(matcher.match(from_levels(kQuery)).template_id, 1);
}

TEST(ViewTemplateMatcher, MatchAmongSeesTheListedTemplatesOnly) {
  ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  matcher.add(make_template(std::vector<double>(12, 0.5)));  // 0: a poor match
  matcher.add(from_levels(kStored));                         // 1: the best (SAD 25)
  matcher.add(make_template(std::vector<double>(12, 0.4)));  // 2
  const TemplateMatch all = matcher.match(from_levels(kQuery));
  const ViewScanStatistics before = matcher.scan_statistics();
  const TemplateMatch listed = matcher.match_among(from_levels(kQuery), {1, 2});
  EXPECT_EQ(listed.template_id, 1);  // the full scan's best, listed: the full scan's answer
  EXPECT_EQ(listed.offset, all.offset);
  EXPECT_EQ(listed.error, all.error);
  const TemplateMatch without = matcher.match_among(from_levels(kQuery), {0, 2});
  EXPECT_NE(without.template_id, 1);
  EXPECT_EQ(matcher.match_among(from_levels(kQuery), {}).template_id, -1);
  // Statistics: three more scans of the 3-template store, reading at most the 2 + 2 + 0 listed
  // templates (the cpu backend's bound may skip a listed one) and at least each list's first.
  EXPECT_EQ(matcher.scan_statistics().templates_scanned, before.templates_scanned + 3u * 3u);
  EXPECT_LE(matcher.scan_statistics().templates_read, before.templates_read + 4u);
  EXPECT_GE(matcher.scan_statistics().templates_read, before.templates_read + 2u);
  EXPECT_THROW(matcher.match_among(from_levels(kQuery), {2, 1}), std::invalid_argument);
  EXPECT_THROW(matcher.match_among(from_levels(kQuery), {-1, 1}), std::invalid_argument);
  EXPECT_THROW(matcher.match_among(from_levels(kQuery), {3}), std::invalid_argument);
}

// The test's own 8-bit quantisation: nearest level, clamped to [0, 255].
std::vector<int> to_levels(const std::vector<double>& pixels) {
  std::vector<int> levels(pixels.size());
  std::transform(pixels.begin(), pixels.end(), levels.begin(), [](double v) {
    return static_cast<int>(std::clamp(std::lround(v * 255.0), 0L, 255L));
  });
  return levels;
}

// The obvious exhaustive search on the 8-bit levels, to check that early exit (and whatever the
// backend does) never changes the answer: integer sums for the mean filter, integer SADs.
TemplateMatch brute_force(const std::vector<ViewTemplate>& store, const ViewTemplate& query,
                          const ViewTemplateParams& p) {
  const int nx = p.template_x_size;
  const int ny = p.template_y_size;
  const int s = p.vt_panoramic ? 0 : p.vt_shift_match;
  const int last = p.vt_panoramic ? nx - 1 : 2 * s;
  const long limit =
      static_cast<long>(std::floor((p.vt_match_threshold + 0.005) * 255.0 * nx * ny));
  const std::vector<int> q = to_levels(query.pixels);
  const long q_sum = std::accumulate(q.begin(), q.end(), 0L);
  TemplateMatch best;
  long best_sad = std::numeric_limits<long>::max();
  for (std::size_t id = 0; id < store.size(); ++id) {
    const std::vector<int> t = to_levels(store[id].pixels);
    if (std::labs(q_sum - std::accumulate(t.begin(), t.end(), 0L)) > limit) continue;
    for (int o = 0; o <= last; o += p.vt_step_match) {
      long sad = 0;
      for (int y = 0; y < ny; ++y) {
        for (int c = s; c < nx - s; ++c) {
          const int tc = p.vt_panoramic ? (c + o) % nx : c - s + o;
          sad += std::abs(q[c + y * nx] - t[tc + y * nx]);
        }
      }
      if (sad < best_sad) {
        best_sad = sad;
        best = TemplateMatch{static_cast<int>(id), o, sad / (255.0 * (nx - 2 * s) * ny), 0.0};
      }
    }
  }
  return best;
}

TEST(ViewTemplateMatcher, AgreesWithExhaustiveSearch) {
  std::mt19937 rng(7767517);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  auto random_template = [&](int n) {
    std::vector<double> pixels(n);
    for (double& v : pixels) v = value(rng);
    return make_template(std::move(pixels));
  };
  for (bool panoramic : {false, true}) {
    ViewTemplateParams p = panoramic ? panoramic_params(13, 5, 2) : normal_params(13, 5, 3, 2);
    p.vt_match_threshold = 0.1;  // some templates are pre-filtered
    ViewTemplateMatcher matcher(p);
    std::vector<ViewTemplate> store;
    for (int i = 0; i < 40; ++i) {
      store.push_back(random_template(13 * 5));
      matcher.add(store.back());
    }
    int matched = 0;
    for (int i = 0; i < 20; ++i) {
      const ViewTemplate q = random_template(13 * 5);
      const TemplateMatch expected = brute_force(store, q, p);
      const TemplateMatch m = matcher.match(q);
      SCOPED_TRACE(panoramic);
      EXPECT_EQ(m.template_id, expected.template_id);
      EXPECT_EQ(m.offset, expected.offset);
      if (expected.template_id >= 0) {
        ++matched;
        EXPECT_DOUBLE_EQ(m.error, expected.error);
      } else {
        EXPECT_EQ(m.error, std::numeric_limits<double>::infinity());
      }
    }
    EXPECT_GT(matched, 0);  // the comparison is not vacuous
  }
}

TEST(ViewTemplateMatcher, RejectsWrongSize) {
  ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  EXPECT_THROW(matcher.add(make_template({0.1, 0.2})), std::invalid_argument);
  EXPECT_THROW(matcher.match(make_template({0.1, 0.2})), std::invalid_argument);
  EXPECT_EQ(matcher.size(), 0u);
}

TEST(ViewTemplateMatcher, StoresTemplatesById) {
  ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  EXPECT_EQ(matcher.add(from_levels(kStored)), 0);
  EXPECT_EQ(matcher.add(from_levels(kQuery)), 1);
  // Values off the 8-bit grid are stored rounded: 0.301*255 = 76.755 -> 77, 0.6*255 = 153.
  EXPECT_EQ(matcher.add(make_template({0.301, 0.6, 0.301, 0.6, 0.301, 0.6,  //
                                       0.6, 0.301, 0.6, 0.301, 0.6, 0.301})),
            2);
  EXPECT_EQ(matcher.size(), 3u);

  // at() gives the stored levels back as k/255, with their mean.
  const ViewTemplate query = from_levels(kQuery);
  EXPECT_EQ(matcher.at(1).pixels, query.pixels);
  EXPECT_DOUBLE_EQ(matcher.at(1).mean, query.mean);
  EXPECT_EQ(matcher.pixels(1), std::vector<std::uint8_t>(kQuery.begin(), kQuery.end()));
  EXPECT_EQ(matcher.at(0).pixels, from_levels(kStored).pixels);

  const ViewTemplate rounded = matcher.at(2);
  const std::vector<int> rounded_levels = {77,  153, 77,  153, 77,  153,  //
                                           153, 77,  153, 77,  153, 77};
  EXPECT_EQ(rounded.pixels, from_levels(rounded_levels).pixels);
  EXPECT_DOUBLE_EQ(rounded.mean, 115.0 / 255);  // (77 + 153) / 2 levels

  EXPECT_THROW(matcher.at(3), std::out_of_range);
  EXPECT_THROW(matcher.at(-1), std::out_of_range);
  EXPECT_THROW(matcher.pixels(3), std::out_of_range);
}

TEST(ViewTemplateMatcher, QuantiseRoundsToNearestAndClamps) {
  // 0.5 * 255 = 127.5 exactly: a true tie, rounded away from zero. The others sit well clear
  // of a half level: 0.4/255 -> 0, 0.6/255 -> 1, 254.4/255 -> 254, 254.6/255 -> 255.
  const std::vector<double> values = {0.0,         1.0,         0.5,         0.4 / 255,   0.6 / 255,
                                      100.3 / 255, 100.7 / 255, 254.4 / 255, 254.6 / 255, -0.1,
                                      -1e-9,       1.2,         1.0 + 1e-9,  1e6,         -1e6};
  const std::vector<std::uint8_t> expected = {0,   255, 128, 0,   1,   100, 101, 254,
                                              255, 0,   0,   255, 255, 255, 0};
  EXPECT_EQ(ViewTemplateMatcher::quantise(values), expected);
  EXPECT_TRUE(ViewTemplateMatcher::quantise({}).empty());
}

}  // namespace
}  // namespace ratslam
