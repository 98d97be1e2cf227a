// SadTemplateStore::match_among: the best over a list of templates equals match()'s
// per-template results restricted to that list (every backend, both prefilters, duplicate
// templates for ties, the cpu scan with and without pruning), and bad lists are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "support/backend_fixture.hpp"
#include "support/template_data.hpp"

namespace ratslam::engine {
namespace {

using test::template_bytes;

// The full scan's answer restricted to `ids`, by hand from the reference's per-template bests:
// the lowest SAD, ties to the lowest index (ids ascending, strict <), the template's own offset.
SadMatch restricted(const SadPerTemplate& all, const std::vector<std::uint32_t>& ids) {
  SadMatch best;
  for (std::uint32_t t : ids) {
    if (all.sad[t] == SadMatch::kNoMatch) continue;  // prefiltered
    ++best.templates_read;
    if (all.sad[t] < best.sad) {
      best.sad = all.sad[t];
      best.template_index = t;
      best.offset = all.offset[t];
    }
  }
  return best;
}

// read_all: the backend reads every listed template that passes the prefilter (reference,
// vulkan; the cpu backend's pruning may read fewer).
void expect_equal(const SadMatch& want, const SadMatch& got, bool read_all = true) {
  EXPECT_EQ(got.template_index, want.template_index);
  EXPECT_EQ(got.offset, want.offset);
  EXPECT_EQ(got.sad, want.sad);
  if (read_all) {
    EXPECT_EQ(got.templates_read, want.templates_read);
  } else {
    EXPECT_LE(got.templates_read, want.templates_read);
  }
}

// A random ascending subset of [0, n), about `share` of it.
std::vector<std::uint32_t> subset(std::size_t n, double share, std::mt19937& rng) {
  std::bernoulli_distribution keep(share);
  std::vector<std::uint32_t> ids;
  for (std::size_t t = 0; t < n; ++t)
    if (keep(rng)) ids.push_back(static_cast<std::uint32_t>(t));
  return ids;
}

class SadMatchAmongTest : public test::BackendTest {
 protected:
  // The same templates in the reference and the backend under test.
  void fill(const SadShape& shape, const std::vector<std::uint8_t>& pixels) {
    expected_ = reference_->create_sad_store(shape);
    actual_ = backend_->create_sad_store(shape);
    const std::size_t n = pixels.size() / template_bytes(shape);
    expected_->append(pixels.data(), n);
    actual_->append(pixels.data(), n);
  }

  // Against the reference's full scan restricted to ids (so a list holding the full scan's best
  // gives that best).
  void check(const std::vector<std::uint8_t>& query, const std::vector<std::uint32_t>& ids,
             const SadQuery& options) {
    SadPerTemplate all;
    const SadMatch full = expected_->match(query.data(), options, &all);
    const SadMatch want = restricted(all, ids);
    expect_equal(want, actual_->match_among(query.data(), options, ids.data(), ids.size()),
                 GetParam() != BackendKind::kCpu);
    expect_equal(want, expected_->match_among(query.data(), options, ids.data(), ids.size()));
    if (full.template_index >= 0 &&
        std::binary_search(ids.begin(), ids.end(),
                           static_cast<std::uint32_t>(full.template_index))) {
      EXPECT_EQ(want.template_index, full.template_index);
      EXPECT_EQ(want.offset, full.offset);
    }
  }

  std::unique_ptr<SadTemplateStore> expected_, actual_;
};

TEST_P(SadMatchAmongTest, EqualsTheFullScanRestrictedToTheList) {
  std::mt19937 rng(2024);
  for (const SadShape& shape :
       {test::sad_shape(60, 10, 5, 1, false), test::sad_shape(17, 3, 2, 2, false),
        test::sad_shape(16, 8, 0, 3, true)}) {
    SCOPED_TRACE(testing::Message() << shape.width << "x" << shape.height << " S=" << shape.shift
                                    << " step=" << shape.step << " pano=" << shape.panoramic);
    const std::size_t n = 300, bytes = template_bytes(shape);
    std::vector<std::uint8_t> pixels = test::drifting_templates(shape, n, rng);
    // Duplicates of template 200: ties across the list go to the lowest listed index.
    for (std::size_t t : {17, 90, 263})
      std::copy_n(&pixels[200 * bytes], bytes, &pixels[t * bytes]);
    fill(shape, pixels);
    for (int i = 0; i < 4; ++i) {
      const std::size_t planted =
          i % 2 ? 200 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
      const std::vector<std::uint8_t> query =
          test::planted_query(shape, &pixels[planted * bytes], shape.step, i, rng);
      SadQuery options;
      if (i >= 2) options.max_sum_difference = 40 * bytes / 10;  // some templates prefiltered
      std::vector<std::uint32_t> ids = subset(n, i % 2 == 0 ? 0.05 : 0.4, rng);
      check(query, ids, options);
      ids.push_back(static_cast<std::uint32_t>(planted));  // with the planted one listed
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      check(query, ids, options);
    }
  }
}

TEST_P(SadMatchAmongTest, EmptyListAndBadListsAreRefusedAlike) {
  const SadShape shape = test::sad_shape(4, 1, 1, 1, false);
  const std::vector<std::uint8_t> pixels = {90, 90, 90, 90, 60, 60, 60, 60, 60, 60, 60, 60};
  auto store = backend_->create_sad_store(shape);
  store->append(pixels.data(), 3);
  const std::vector<std::uint8_t> query = {0, 50, 50, 0};
  const SadMatch none = store->match_among(query.data(), {}, nullptr, 0);
  EXPECT_EQ(none.template_index, -1);
  EXPECT_EQ(none.templates_read, 0u);
  // Templates 1 and 2 tie (SAD 20): the lower listed index wins; listing 0 and 2 gives 2.
  const std::vector<std::uint32_t> both = {1, 2}, skip = {0, 2};
  EXPECT_EQ(store->match_among(query.data(), {}, both.data(), 2).template_index, 1);
  const SadMatch second = store->match_among(query.data(), {}, skip.data(), 2);
  EXPECT_EQ(second.template_index, 2);
  EXPECT_EQ(second.sad, 20u);
  const std::vector<std::uint32_t> unsorted = {2, 1}, twice = {1, 1}, beyond = {0, 3};
  EXPECT_THROW(store->match_among(query.data(), {}, unsorted.data(), 2), std::invalid_argument);
  EXPECT_THROW(store->match_among(query.data(), {}, twice.data(), 2), std::invalid_argument);
  EXPECT_THROW(store->match_among(query.data(), {}, beyond.data(), 2), std::invalid_argument);
}

RATSLAM_INSTANTIATE_BACKEND_SUITE(SadMatchAmongTest);

// The cpu backend's list scan skips offsets by its bounds only where that is exact: the same
// answers with pruning on and off, on drifting scenes where many offsets come close.
TEST(CpuSadMatchAmong, PrunedEqualsUnprunedOnDriftingScenes) {
  std::mt19937 rng(77);
  const SadShape shape = test::sad_shape(60, 10, 5, 1, false);
  const std::size_t n = 800;
  const std::vector<std::uint8_t> pixels = test::drifting_templates(shape, n, rng);
  BackendOptions on, off;
  on.prune = true;
  off.prune = false;
  auto pruned = create_backend(BackendKind::kCpu, on)->create_sad_store(shape);
  auto full = create_backend(BackendKind::kCpu, off)->create_sad_store(shape);
  pruned->append(pixels.data(), n);
  full->append(pixels.data(), n);
  std::uint64_t read_full = 0, read_pruned = 0;
  for (int i = 0; i < 20; ++i) {
    const std::vector<std::uint32_t> ids = subset(n, 0.3, rng);
    const auto query = test::planted_query(
        shape, &pixels[std::uniform_int_distribution<std::size_t>(0, n - 1)(rng) * 600], i % 11,
        i % 5, rng);
    const SadMatch a = full->match_among(query.data(), {}, ids.data(), ids.size());
    const SadMatch b = pruned->match_among(query.data(), {}, ids.data(), ids.size());
    expect_equal(a, b, false);
    read_full += a.templates_read;
    read_pruned += b.templates_read;
  }
  EXPECT_LT(read_pruned, read_full);  // the bounds skipped some templates whole
}

}  // namespace
}  // namespace ratslam::engine
