// Sequence matching (engine/*/contrast_enhancement.cpp, engine/*/sequence_search.cpp): the
// definitions of sequence_search.hpp on hand-computed cases for every backend, the input checks,
// and every backend against the reference on generated columns (random distances with a planted
// diagonal, columns that grow push after push), within the header's tolerances. The Vulkan cases
// run with the validation layer on and must leave it silent; one crosses chunk and dispatch
// boundaries with limits forced down through the environment.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "support/backend_fixture.hpp"
#include "vulkan_test_support.hpp"

namespace ratslam::engine {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// sequence_search.hpp: e within 1e-4 of the reference on vulkan (float), 1e-6 on cpu (double).
constexpr float kEnhancedTolerance = 1e-4f;
constexpr float kCpuEnhancedTolerance = 1e-6f;

SequenceSearchParams params_of(int length, std::vector<double> speeds, int enhancement_radius,
                               int uniqueness_radius) {
  SequenceSearchParams p;
  p.length = length;
  p.speeds = std::move(speeds);
  p.enhancement_radius = enhancement_radius;
  p.uniqueness_radius = uniqueness_radius;
  return p;
}

void push(SequenceSearch& search, const std::vector<float>& distances) {
  search.push_column(distances.data(), distances.size());
}

class SequenceSearchTest : public test::BackendTest {
 protected:
  void TearDown() override {
    if (backend_ && is_vulkan()) test::expect_validation_clean(*backend_);
  }
};

TEST_P(SequenceSearchTest, EnhancementOfAHandComputedColumn) {
  auto search = backend_->create_sequence_search(params_of(1, {1.0}, 1, 0));
  // R = 1, d = [0, 2, 2, 2, 6]; windows truncated at both ends:
  //   i=0: {0,2}    m=1,    s=1,      e = (0-1)/1 = -1
  //   i=1: {0,2,2}  m=4/3,  s=2√2/3,  e = (2/3)/(2√2/3) = 1/√2
  //   i=2: {2,2,2}  flat,             e = 0
  //   i=3: {2,2,6}  m=10/3, s=4√2/3,  e = (-4/3)/(4√2/3) = -1/√2
  //   i=4: {2,6}    m=4,    s=2,      e = (6-4)/2 = 1
  push(*search, {0, 2, 2, 2, 6});
  const std::vector<float> e = search->enhanced_column();
  const float r = 1.0f / std::sqrt(2.0f);
  const std::vector<float> want = {-1.0f, r, 0.0f, -r, 1.0f};
  ASSERT_EQ(e.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(e[i], want[i], 1e-6f) << "entry " << i;
  EXPECT_EQ(e[2], 0.0f);  // a flat window is exactly 0, not a rounding residue over a tiny spread
}

TEST_P(SequenceSearchTest, FlatWindowsGiveZero) {
  // Large random distances, then a flat run at a level not exact in binary (0.1): windows
  // inside the run are exactly 0, even after windows of far larger values slid over it (sliding
  // sums of their squares leave rounding behind). R = 0: every window is one value, all flat.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(0.0f, 1e6f);
  std::vector<float> column(700, 0.1f);
  for (std::size_t i = 0; i < 400; ++i) column[i] = noise(rng);
  for (int radius : {0, 3, 300}) {
    SCOPED_TRACE(testing::Message() << "R " << radius);
    auto search = backend_->create_sequence_search(params_of(1, {1.0}, radius, 0));
    push(*search, column);
    const std::vector<float> e = search->enhanced_column();
    ASSERT_EQ(e.size(), column.size());
    for (int i = 0; i < 700; ++i) {
      if (i - radius >= 400 || radius == 0) {
        ASSERT_EQ(e[i], 0.0f) << "entry " << i;
      } else {
        ASSERT_NE(e[i], 0.0f) << "entry " << i;  // distinct values in its window
      }
    }
  }
}

TEST_P(SequenceSearchTest, WholeColumnWindowIsItsZScore) {
  // R >= n: every window is the whole column. Half 0s and half 1s: m = 0.5, s = 0.5, e = 2d - 1.
  auto search = backend_->create_sequence_search(params_of(1, {1.0}, 100, 0));
  push(*search, {1, 0, 0, 1, 1, 0});
  const std::vector<float> want = {1, -1, -1, 1, 1, -1};
  EXPECT_EQ(search->enhanced_column().size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_NEAR(search->enhanced_column()[i], want[i], 1e-6f);
}

// L = 3, speeds {1, 2} (offsets 0,1,2 and 0,2,4), R = 100 > n so e = 2d - 1 (see above):
//   e2 (oldest) = [+1,-1,+1,+1,-1,-1,+1,-1]
//   e1          = [-1,+1,+1,-1,+1,-1,+1,-1]
//   e0 (newest) = [+1,+1,-1,+1,-1,-1,-1,+1]
// score(j) = min(e0[j]+e1[j-1]+e2[j-2] (j >= 2), e0[j]+e1[j-2]+e2[j-4] (j >= 4)):
//   j=0,1: no valid line, +inf
//   j=2: -1+1+1 = 1            j=3: 1+1-1 = 1
//   j=4: min(-1-1+1, -1+1+1) = -1
//   j=5: min(-1+1+1, -1-1-1) = -3
//   j=6: min(-1-1-1, -1+1+1) = -3
//   j=7: min(1+1-1, 1-1+1) = 1
std::unique_ptr<SequenceSearch> three_columns(ComputeBackend& backend, int uniqueness_radius) {
  auto search = backend.create_sequence_search(params_of(3, {1.0, 2.0}, 100, uniqueness_radius));
  push(*search, {1, 0, 1, 1, 0, 0, 1, 0});
  push(*search, {0, 1, 1, 0, 1, 0, 1, 0});
  push(*search, {1, 1, 0, 1, 0, 0, 0, 1});
  return search;
}

void expect_scores(const std::vector<float>& got, const std::vector<float>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t j = 0; j < want.size(); ++j) {
    if (std::isinf(want[j]))
      EXPECT_EQ(got[j], want[j]) << "end " << j;
    else
      EXPECT_NEAR(got[j], want[j], 1e-5f) << "end " << j;
  }
}

TEST_P(SequenceSearchTest, HandComputedScoresTieAndSecond) {
  auto search = three_columns(*backend_, 1);
  ASSERT_EQ(search->columns(), 3u);
  std::vector<float> scores;
  const SequenceResult r = search->search(0, 8, &scores);
  expect_scores(scores, {kInf, kInf, 1, 1, -1, -3, -3, 1});
  EXPECT_EQ(r.end, 5);  // tied with 6: the lowest end wins
  EXPECT_NEAR(r.score, -3.0f, 1e-5f);
  // Outside 5 ± 1 (so not 4, 5, 6): the lowest is 1, first at 2.
  EXPECT_NEAR(r.second_score, 1.0f, 1e-5f);
  EXPECT_EQ(r.second_end, 2);
  // Without the scores: the same decision.
  const SequenceResult again = search->search(0, 8);
  EXPECT_EQ(again.end, 5);
  EXPECT_EQ(again.second_end, 2);
  EXPECT_EQ(again.score, r.score);
  EXPECT_EQ(again.second_score, r.second_score);
}

TEST_P(SequenceSearchTest, SecondScoreRadiusZeroTakesTheTie) {
  auto search = three_columns(*backend_, 0);
  const SequenceResult r = search->search(0, 8);
  EXPECT_EQ(r.end, 5);
  EXPECT_EQ(r.second_end, 6);  // only 5 itself is excluded
  EXPECT_EQ(r.second_score, r.score);
}

TEST_P(SequenceSearchTest, EndRangeIsClampedAndRestrictsBothScores) {
  auto search = three_columns(*backend_, 1);
  std::vector<float> scores;
  // [6, 100) clamps to [6, 8): best 6 (-3); 7 is within ±1 of it, so no second.
  SequenceResult r = search->search(6, 100, &scores);
  expect_scores(scores, {kInf, kInf, kInf, kInf, kInf, kInf, -3, 1});
  EXPECT_EQ(r.end, 6);
  EXPECT_EQ(r.second_end, -1);
  EXPECT_EQ(r.second_score, kInf);
  // [0, 3): only 2 has a valid line; 0 and 1 (outside ±1 of 2 only for 0) score +inf.
  r = search->search(0, 3, &scores);
  EXPECT_EQ(r.end, 2);
  EXPECT_NEAR(r.score, 1.0f, 1e-5f);
  EXPECT_EQ(r.second_end, -1);
  // [0, 2): no valid line at all.
  r = search->search(0, 2, &scores);
  EXPECT_EQ(r.end, -1);
  EXPECT_EQ(r.score, kInf);
  expect_scores(scores, std::vector<float>(8, kInf));
  // An empty range (and one past the column's end).
  EXPECT_EQ(search->search(5, 5).end, -1);
  EXPECT_EQ(search->search(9, 20, &scores).end, -1);
  EXPECT_EQ(scores.size(), 8u);
}

TEST_P(SequenceSearchTest, ShorterOlderColumnsInvalidateLines) {
  // L = 2, speed 1 (offsets 0, 1), R = 100. The older column has 4 entries, the newest 6:
  //   e1 = [-1, 1, 1, -1], e0 = [1, -1, -1, 1, 1, -1]
  //   j=0: entry -1 of e1, +inf;  j=1: -1-1 = -2;  j=2: -1+1 = 0;  j=3: 1+1 = 2;
  //   j=4: 1-1 = 0;  j=5: entry 4 of a 4-entry column, +inf.
  auto search = backend_->create_sequence_search(params_of(2, {1.0}, 100, 0));
  push(*search, {0, 1, 1, 0});
  push(*search, {1, 0, 0, 1, 1, 0});
  std::vector<float> scores;
  const SequenceResult r = search->search(0, 6, &scores);
  expect_scores(scores, {kInf, -2, 0, 2, 0, kInf});
  EXPECT_EQ(r.end, 1);
  EXPECT_EQ(r.second_end, 2);  // ties with 4: the lowest
}

TEST_P(SequenceSearchTest, OldestColumnIsDroppedAndClearEmpties) {
  auto search = backend_->create_sequence_search(params_of(2, {1.0}, 100, 0));
  push(*search, {5, 5, 5, 5});  // dropped by the third push
  push(*search, {0, 1, 1, 0});
  EXPECT_EQ(search->columns(), 2u);
  push(*search, {1, 0, 0, 1, 1, 0});
  EXPECT_EQ(search->columns(), 2u);
  std::vector<float> scores;
  search->search(0, 6, &scores);
  expect_scores(scores, {kInf, -2, 0, 2, 0, kInf});  // as above: {5,5,5,5} is gone
  search->clear();
  EXPECT_EQ(search->columns(), 0u);
  EXPECT_TRUE(search->enhanced_column().empty());
  EXPECT_THROW(search->search(0, 6), std::logic_error);
  push(*search, {0, 1, 1, 0});
  EXPECT_EQ(search->columns(), 1u);
}

TEST_P(SequenceSearchTest, RejectsBadColumnsAndKeepsTheResidentOnes) {
  auto search = backend_->create_sequence_search(params_of(2, {1.0}, 1, 0));
  push(*search, {1, 2, 3});
  EXPECT_THROW(search->push_column(nullptr, 0), std::invalid_argument);
  std::vector<float> bad = {1, 2, 3, std::nanf(""), 5};
  try {
    push(*search, bad);
    FAIL() << "a NaN was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("distance 3"), std::string::npos) << e.what();
  }
  bad[3] = kInf;
  EXPECT_THROW(push(*search, bad), std::invalid_argument);
  EXPECT_EQ(search->columns(), 1u);
  EXPECT_EQ(search->enhanced_column().size(), 3u);
  // Searching needs L columns.
  EXPECT_THROW(search->search(0, 3), std::logic_error);
  push(*search, {1, 2, 3});
  EXPECT_NO_THROW(search->search(0, 3));
}

TEST_P(SequenceSearchTest, RejectsBadParams) {
  const SequenceSearchParams good;
  auto expect_rejected = [&](SequenceSearchParams p, const char* field) {
    try {
      backend_->create_sequence_search(p);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SequenceSearchParams p = good;
  p.length = 0;
  expect_rejected(p, "length");
  for (double v : {0.0, -1.0, 16.5, std::nan("")}) {
    p = good;
    p.speeds = {1.0, v};
    expect_rejected(p, "speed");
  }
  p = good;
  p.speeds.clear();
  expect_rejected(p, "speeds");
  p = good;
  p.enhancement_radius = -1;
  expect_rejected(p, "enhancement_radius");
  p = good;
  p.uniqueness_radius = -1;
  expect_rejected(p, "uniqueness_radius");
  EXPECT_NO_THROW(backend_->create_sequence_search(good));
}

// Random distances with a route: push t's column has low distances along entries
// planted_end - (pushes - 1 - t) * speed (a diagonal at `speed` entries per frame), and the
// column grows by one entry per push when `grow`.
std::vector<std::vector<float>> planted_columns(std::size_t n, int pushes, double speed,
                                                std::size_t planted_end, bool grow,
                                                std::mt19937& rng) {
  std::uniform_real_distribution<float> noise(100.0f, 200.0f);
  std::vector<std::vector<float>> columns;
  for (int t = 0; t < pushes; ++t) {
    std::vector<float> column(n + (grow ? t : 0));
    for (float& d : column) d = noise(rng);
    const double back = (pushes - 1 - t) * speed;
    const long long at = static_cast<long long>(planted_end) - std::llround(back);
    for (long long w = at - 1; w <= at + 1; ++w)
      if (w >= 0 && w < static_cast<long long>(column.size()))
        column[w] = (w == at ? 20.0f : 60.0f) + noise(rng) * 0.05f;
    columns.push_back(std::move(column));
  }
  return columns;
}

// Both searches have been fed the same columns: the enhanced column, every score and the
// decisions agree within the header's tolerances.
void expect_equivalent(SequenceSearch& want, SequenceSearch& got, std::size_t end_begin,
                       std::size_t end_end, float enhanced_tolerance) {
  const std::vector<float> e_want = want.enhanced_column(), e_got = got.enhanced_column();
  ASSERT_EQ(e_got.size(), e_want.size());
  float worst = 0.0f;
  for (std::size_t i = 0; i < e_want.size(); ++i)
    worst = std::max(worst, std::abs(e_got[i] - e_want[i]));
  EXPECT_LE(worst, enhanced_tolerance);
  if (want.columns() != static_cast<std::size_t>(want.params().length)) return;

  const float score_tolerance = static_cast<float>(want.params().length) * enhanced_tolerance;
  std::vector<float> s_want, s_got;
  const SequenceResult a = want.search(end_begin, end_end, &s_want);
  const SequenceResult b = got.search(end_begin, end_end, &s_got);
  ASSERT_EQ(s_got.size(), s_want.size());
  for (std::size_t j = 0; j < s_want.size(); ++j) {
    if (std::isinf(s_want[j]))
      ASSERT_EQ(s_got[j], s_want[j]) << "end " << j;
    else
      ASSERT_NEAR(s_got[j], s_want[j], score_tolerance) << "end " << j;
  }
  EXPECT_EQ(b.end, a.end);  // the planted route wins by far more than the tolerance
  EXPECT_NEAR(b.score, a.score, score_tolerance);
  EXPECT_NEAR(b.second_score, a.second_score, score_tolerance);
  // The second's position may differ on a near tie; its score must be the reference's there.
  ASSERT_GE(b.second_end, 0);
  EXPECT_NEAR(s_want[b.second_end], a.second_score, score_tolerance);
  const long long gap = b.second_end - b.end;
  EXPECT_GT(std::abs(gap), want.params().uniqueness_radius);
  // Without the scores: the same result.
  const SequenceResult c = got.search(end_begin, end_end);
  EXPECT_EQ(c.end, b.end);
  EXPECT_EQ(c.score, b.score);
  EXPECT_EQ(c.second_end, b.second_end);
  EXPECT_EQ(c.second_score, b.second_score);
}

TEST_P(SequenceSearchTest, MatchesReferenceOnPlantedRoutes) {
  std::mt19937 rng(20240611);
  struct Case {
    std::size_t n;
    double speed;
    std::size_t planted_end;
    bool grow;
    std::size_t end_begin, end_end;
  };
  for (const Case& c :
       {Case{5000, 1.0, 3210, false, 0, 5000}, Case{4999, 1.2, 4990, true, 100, 100000},
        Case{5003, 0.8, 17, true, 0, 2500}}) {
    SCOPED_TRACE(testing::Message() << "N " << c.n << ", speed " << c.speed);
    const SequenceSearchParams params;  // L = 10, speeds 0.8 .. 1.2, R = 10, radius 10
    auto want = reference_->create_sequence_search(params);
    auto got = backend_->create_sequence_search(params);
    const int pushes = 14;  // the ring wraps
    const auto columns = planted_columns(c.n, pushes, c.speed, c.planted_end, c.grow, rng);
    for (int t = 0; t < pushes; ++t) {
      push(*want, columns[t]);
      push(*got, columns[t]);
      ASSERT_EQ(got->columns(), want->columns());
      expect_equivalent(*want, *got, c.end_begin, c.end_end,
                        is_vulkan() ? kEnhancedTolerance : kCpuEnhancedTolerance);
    }
    EXPECT_EQ(got->search(c.end_begin, c.end_end).end, static_cast<std::int64_t>(c.planted_end));
  }
}

TEST_P(SequenceSearchTest, MatchesReferenceWhenColumnsShrinkAndGrow) {
  // Lengths jump both ways between pushes (longer and shorter older columns, slots reused at
  // other sizes); the route ends at 1500, inside every column.
  std::mt19937 rng(4);
  const SequenceSearchParams params;
  auto want = reference_->create_sequence_search(params);
  auto got = backend_->create_sequence_search(params);
  auto columns = planted_columns(2000, 13, 1.0, 1500, false, rng);
  std::uniform_int_distribution<std::size_t> length(1600, 4000);
  std::uniform_real_distribution<float> noise(100.0f, 200.0f);
  for (auto& column : columns) {
    const std::size_t n = length(rng);
    while (column.size() < n) column.push_back(noise(rng));
    column.resize(n);
  }
  for (const auto& column : columns) {
    push(*want, column);
    push(*got, column);
    expect_equivalent(*want, *got, 0, 4000,
                      is_vulkan() ? kEnhancedTolerance : kCpuEnhancedTolerance);
  }
  EXPECT_EQ(got->search(0, 4000).end, 1500);
}

RATSLAM_INSTANTIATE_BACKEND_SUITE(SequenceSearchTest);

// Vulkan with its limits forced down: chunks of a few hundred entries (halos included) and three
// workgroups per dispatch, so columns, lines and the best/second reduction cross boundaries.
TEST(SequenceSearchVulkanLimitsTest, EqualsTheReferenceAcrossChunks) {
  test::ScopedEnv bytes("RATSLAM_VULKAN_MAX_BUFFER_BYTES", "16384");
  test::ScopedEnv groups("RATSLAM_VULKAN_MAX_GROUPS", "3");
  test::ScopedEnv local("RATSLAM_VULKAN_LOCAL_SIZE", "16");
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  auto reference = create_backend(BackendKind::kReference);
  std::mt19937 rng(99);
  const SequenceSearchParams params;
  auto want = reference->create_sequence_search(params);
  auto got = backend->create_sequence_search(params);
  const int pushes = 12;
  const auto columns = planted_columns(3000, pushes, 1.1, 1234, true, rng);
  for (int t = 0; t < pushes; ++t) {
    push(*want, columns[t]);
    push(*got, columns[t]);
    expect_equivalent(*want, *got, 0, 5000, kEnhancedTolerance);
  }
  EXPECT_EQ(got->search(0, 5000).end, 1234);
  test::expect_validation_clean(*backend);
}

// An online store grows by one entry per frame: the device ring must grow geometrically (a
// handful of growth copies over hundreds of pushes), not once per push, and keep its columns.
TEST(SequenceSearchVulkanGrowthTest, ColumnsGrowingByOneEntryRarelyReallocate) {
  BackendOptions options;
  RATSLAM_VULKAN_OR_SKIP(backend, options);
  auto reference = create_backend(BackendKind::kReference);
  std::mt19937 rng(8);
  const SequenceSearchParams params;
  auto want = reference->create_sequence_search(params);
  auto got = backend->create_sequence_search(params);
  const int pushes = 300;
  const auto columns = planted_columns(1000, pushes, 1.0, 900, true, rng);  // 1000 .. 1299
  push(*want, columns[0]);
  push(*got, columns[0]);
  const std::uint64_t copies_before = vulkan_diagnostics(*backend)->growth_copies;
  for (int t = 1; t < pushes; ++t) {
    push(*want, columns[t]);
    push(*got, columns[t]);
  }
  // 1011 floats per slot at first (1000 entries + the 11-entry halo), then doubled once.
  EXPECT_LE(vulkan_diagnostics(*backend)->growth_copies - copies_before, 2u);
  expect_equivalent(*want, *got, 0, 2000, kEnhancedTolerance);
  EXPECT_EQ(got->search(0, 2000).end, 900);
  test::expect_validation_clean(*backend);
}

}  // namespace
}  // namespace ratslam::engine
