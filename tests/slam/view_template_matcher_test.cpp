// ViewTemplateMatcher: SAD search over shifts (normal) and circular shifts (panoramic), the mean
// pre-filter and the tie-break (reference §3). Expected errors are worked out by hand.
#include "slam/view_template_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>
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

// Stored template: two rows of six distinct values.
const std::vector<double> kStored = {0.9, 0.1, 0.5, 0.3, 0.8, 0.2,   // row 0
                                     0.4, 0.7, 0.0, 0.6, 0.1, 1.0};  // row 1

// Query whose central columns 1..4 equal stored columns 2..5 (offset o = 2, shift +1), with
// one value off by 0.05 in each row. Edge columns are junk that must never be compared.
const std::vector<double> kQuery = {1.0, 0.5, 0.3, 0.8,  0.25, 1.0,   // row 0
                                    1.0, 0.0, 0.6, 0.15, 1.0,  1.0};  // row 1

TEST(ViewTemplateMatcher, EmptyStoreMatchesNothing) {
  const ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  const TemplateMatch m = matcher.match(make_template(kQuery));
  EXPECT_EQ(m.template_id, -1);
  EXPECT_EQ(m.error, std::numeric_limits<double>::infinity());
  EXPECT_EQ(matcher.size(), 0u);
}

TEST(ViewTemplateMatcher, FindsShiftAndExactError) {
  ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  EXPECT_EQ(matcher.add(make_template(kStored)), 0);
  const TemplateMatch m = matcher.match(make_template(kQuery));
  EXPECT_EQ(m.template_id, 0);
  EXPECT_EQ(m.offset, 2);
  EXPECT_NEAR(m.error, (0.05 + 0.05) / (4 * 2), kTol);  // SAD / ((X - 2S) * Y)
  EXPECT_EQ(m.relative_rad, 0.0);
}

TEST(ViewTemplateMatcher, StepSkipsOffsets) {
  // With step 2 only offsets 0 and 2 exist; a query matching at offset 1 is not found there.
  // (Values are binary fractions so that the two remaining offsets tie exactly.)
  const std::vector<double> ramp = {0.0, 0.125, 0.25, 0.375, 0.5, 0.625};
  ViewTemplateMatcher matcher(normal_params(6, 1, 1, 2));
  matcher.add(make_template(ramp));
  const TemplateMatch m = matcher.match(make_template(ramp));
  EXPECT_EQ(m.template_id, 0);
  EXPECT_EQ(m.offset, 0);  // offsets 0 and 2 tie (every column off by 0.125); lowest wins
  EXPECT_EQ(m.error, 0.125);
}

TEST(ViewTemplateMatcher, IdenticalTemplateMatchesAtZeroShift) {
  ViewTemplateMatcher matcher(normal_params(6, 2, 1, 1));
  matcher.add(make_template(kStored));
  const TemplateMatch m = matcher.match(make_template(kStored));
  EXPECT_EQ(m.offset, 1);  // o = S
  EXPECT_EQ(m.error, 0.0);
}

TEST(ViewTemplateMatcher, PanoramicFindsCircularShift) {
  const std::vector<double> stored = {0.1, 0.9, 0.3, 0.7, 0.5, 0.2, 0.8, 0.4};
  for (int shift : {0, 3, 4, 5}) {
    ViewTemplateMatcher matcher(panoramic_params(8, 1, 1));
    matcher.add(make_template(stored));
    std::vector<double> query(8);
    for (int c = 0; c < 8; ++c) query[c] = stored[(c + shift) % 8];
    query[6] += 0.08;  // SAD 0.08 over 8 pixels
    const TemplateMatch m = matcher.match(make_template(query));
    SCOPED_TRACE(shift);
    EXPECT_EQ(m.offset, shift);
    EXPECT_NEAR(m.error, 0.01, kTol);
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
  ViewTemplateParams p = normal_params(2, 1, 0, 1);
  p.vt_match_threshold = 0.03;
  ViewTemplateMatcher matcher(p);
  matcher.add(make_template({0.54, 0.54}));    // mean diff 0.04 > 0.035: skipped
  matcher.add(make_template({0.532, 0.532}));  // 0.032: compared although above 0.03
  const TemplateMatch m = matcher.match(make_template({0.5, 0.5}));
  EXPECT_EQ(m.template_id, 1);
  EXPECT_NEAR(m.error, 0.032, kTol);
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
  matcher.add(make_template(kStored));
  EXPECT_EQ(matcher.match(make_template(kQuery)).template_id, 1);
}

// The obvious exhaustive search, to check that early exit never changes the answer.
TemplateMatch brute_force(const std::vector<ViewTemplate>& store, const ViewTemplate& q,
                          const ViewTemplateParams& p) {
  const int nx = p.template_x_size;
  const int ny = p.template_y_size;
  const int s = p.vt_panoramic ? 0 : p.vt_shift_match;
  const int last = p.vt_panoramic ? nx - 1 : 2 * s;
  TemplateMatch best;
  for (std::size_t id = 0; id < store.size(); ++id) {
    if (std::fabs(q.mean - store[id].mean) > p.vt_match_threshold + 0.005) continue;
    for (int o = 0; o <= last; o += p.vt_step_match) {
      double sad = 0.0;
      for (int y = 0; y < ny; ++y) {
        for (int c = s; c < nx - s; ++c) {
          const int tc = p.vt_panoramic ? (c + o) % nx : c - s + o;
          sad += std::fabs(q.pixels[c + y * nx] - store[id].pixels[tc + y * nx]);
        }
      }
      const double error = sad / ((nx - 2 * s) * ny);
      if (error < best.error) best = TemplateMatch{static_cast<int>(id), o, error, 0.0};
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
    for (int i = 0; i < 20; ++i) {
      const ViewTemplate q = random_template(13 * 5);
      const TemplateMatch expected = brute_force(store, q, p);
      const TemplateMatch m = matcher.match(q);
      SCOPED_TRACE(panoramic);
      EXPECT_EQ(m.template_id, expected.template_id);
      EXPECT_EQ(m.offset, expected.offset);
      if (expected.template_id >= 0) {
        EXPECT_NEAR(m.error, expected.error, kTol);
      }
    }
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
  EXPECT_EQ(matcher.add(make_template(kStored)), 0);
  EXPECT_EQ(matcher.add(make_template(kQuery)), 1);
  EXPECT_EQ(matcher.size(), 2u);
  EXPECT_EQ(matcher.at(1).pixels, kQuery);
  EXPECT_THROW(matcher.at(2), std::out_of_range);
}

}  // namespace
}  // namespace ratslam
