// Batch view-template SAD (engine/*/sad_match.cpp): every backend against the reference on
// random templates, planted matches and hand-computed cases; the cpu backend's exact pruning
// against its own full scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "support/backend_fixture.hpp"
#include "support/template_data.hpp"
#include "vulkan_test_support.hpp"

namespace ratslam::engine {
namespace {

using test::template_bytes;

// The shapes of the comparisons: OpenRatSLAM's 60x10 +-5, an odd one with a step, panoramic.
std::vector<SadShape> shapes() {
  return {test::sad_shape(60, 10, 5, 1, false), test::sad_shape(17, 3, 2, 2, false),
          test::sad_shape(60, 10, 0, 5, true), test::sad_shape(60, 10, 0, 1, true)};
}

bool same_match(const SadMatch& a, const SadMatch& b) {
  return a.template_index == b.template_index && a.offset == b.offset && a.sad == b.sad;
}

class SadMatchTest : public test::BackendTest {
 protected:
  // Stores the same templates in the reference and the backend under test.
  void fill(const SadShape& shape, const std::vector<std::uint8_t>& pixels) {
    expected_ = reference_->create_sad_store(shape);
    actual_ = backend_->create_sad_store(shape);
    const std::size_t count = pixels.size() / template_bytes(shape);
    expected_->append(pixels.data(), count);
    actual_->append(pixels.data(), count);
  }

  // Both stores answer `query` identically, with and without per-template results.
  void expect_same(const std::vector<std::uint8_t>& query, const SadQuery& options = {}) {
    const SadMatch want = expected_->match(query.data(), options);
    const SadMatch got = actual_->match(query.data(), options);
    EXPECT_PRED2(same_match, want, got);
    SadPerTemplate want_all, got_all;
    const SadMatch got_with_all = actual_->match(query.data(), options, &got_all);
    expected_->match(query.data(), options, &want_all);
    EXPECT_PRED2(same_match, want, got_with_all);
    EXPECT_EQ(want_all.sad, got_all.sad);
    EXPECT_EQ(want_all.offset, got_all.offset);
  }

  std::unique_ptr<SadTemplateStore> expected_, actual_;
};

TEST_P(SadMatchTest, MatchesReferenceOnNoiseAtAwkwardSizes) {
  std::mt19937 rng(7767517);
  for (const SadShape& shape : shapes())
    for (std::size_t n : {1, 13, 127, 128, 1000}) {
      if (n == 1000 && shape.panoramic && shape.step == 1) continue;  // 60 offsets: slow here
      SCOPED_TRACE(testing::Message()
                   << shape.width << "x" << shape.height << " S=" << shape.shift
                   << " step=" << shape.step << " pano=" << shape.panoramic << " N=" << n);
      fill(shape, test::noise_pixels(n * template_bytes(shape), rng));
      expect_same(test::noise_pixels(template_bytes(shape), rng));
    }
}

TEST_P(SadMatchTest, MatchesReferenceOnManyDriftingTemplates) {
  std::mt19937 rng(11);
  const SadShape shape = test::sad_shape(60, 10, 5, 1, false);
  const std::vector<std::uint8_t> pixels = test::drifting_templates(shape, 5000, rng);
  fill(shape, pixels);
  for (std::size_t t : {0, 4999})
    expect_same(test::planted_query(shape, pixels.data() + t * template_bytes(shape), 7, 6, rng));
}

TEST_P(SadMatchTest, FindsPlantedExactAndNearMatches) {
  std::mt19937 rng(5);
  for (const SadShape& shape : shapes()) {
    const std::vector<std::uint8_t> pixels = test::noise_pixels(300 * template_bytes(shape), rng);
    fill(shape, pixels);
    const int offset = (shape.offset_count() - 1) * shape.step;  // the last offset
    const std::uint8_t* planted = pixels.data() + 217 * template_bytes(shape);
    const SadMatch exact =
        actual_->match(test::planted_query(shape, planted, offset, 0, rng).data(), {});
    EXPECT_EQ(exact.template_index, 217);
    EXPECT_EQ(exact.offset, offset);
    EXPECT_EQ(exact.sad, 0u);
    const auto near = test::planted_query(shape, planted, offset, 3, rng);
    const SadMatch got = actual_->match(near.data(), {});
    EXPECT_EQ(got.template_index, 217);
    EXPECT_EQ(got.offset, offset);
    expect_same(near);
  }
}

TEST_P(SadMatchTest, PrefilterSkipsEverythingOrNothing) {
  std::mt19937 rng(3);
  const SadShape shape = test::sad_shape(17, 3, 2, 2, false);
  fill(shape, test::noise_pixels(127 * template_bytes(shape), rng, 0, 100));
  const auto query = test::noise_pixels(template_bytes(shape), rng, 155, 255);  // far brighter
  SadQuery strict;
  strict.max_sum_difference = 10;
  const SadMatch none = actual_->match(query.data(), strict);
  EXPECT_EQ(none.template_index, -1);
  EXPECT_EQ(none.sad, SadMatch::kNoMatch);
  EXPECT_EQ(none.templates_read, 0u);
  SadPerTemplate all;
  actual_->match(query.data(), strict, &all);
  EXPECT_EQ(all.sad, std::vector<std::uint32_t>(127, SadMatch::kNoMatch));
  expect_same(query, strict);
  expect_same(query);  // the default never skips
}

TEST_P(SadMatchTest, PrefilterKeepsATemplateExactlyAtTheThreshold) {
  const SadShape shape = test::sad_shape(4, 2, 1, 1, false);
  std::vector<std::uint8_t> templ(8, 10);
  fill(shape, templ);
  std::vector<std::uint8_t> query(8, 10);
  query[0] = 17;  // pixel sums differ by 7
  SadQuery options;
  options.max_sum_difference = 7;
  EXPECT_EQ(actual_->match(query.data(), options).template_index, 0);
  options.max_sum_difference = 6;
  EXPECT_EQ(actual_->match(query.data(), options).template_index, -1);
}

TEST_P(SadMatchTest, EmptyStoreHasNoMatch) {
  const SadShape shape = test::sad_shape(60, 10, 5, 1, false);
  fill(shape, {});
  const std::vector<std::uint8_t> query(600, 9);
  const SadMatch m = actual_->match(query.data(), {});
  EXPECT_EQ(m.template_index, -1);
  EXPECT_EQ(m.sad, SadMatch::kNoMatch);
  SadPerTemplate all;
  actual_->match(query.data(), {}, &all);
  EXPECT_TRUE(all.sad.empty());
}

// 4x2, shift 1: query columns 1..2 against template columns o..o+1, o = 0, 1, 2.
TEST_P(SadMatchTest, HandComputedFourByTwo) {
  const SadShape shape = test::sad_shape(4, 2, 1, 1, false);
  const std::vector<std::uint8_t> templ = {10, 20, 30, 40,   // row 0
                                           50, 60, 70, 80};  // row 1
  const std::vector<std::uint8_t> query = {0, 21, 33, 0,     // compared: 21 33 / 64 69
                                           0, 64, 69, 0};
  fill(shape, templ);
  // o=0: |21-10|+|33-20|+|64-50|+|69-60| = 11+13+14+9 = 47
  // o=1: |21-20|+|33-30|+|64-60|+|69-70| = 1+3+4+1 = 9
  // o=2: |21-30|+|33-40|+|64-70|+|69-80| = 9+7+6+11 = 33
  const SadMatch m = actual_->match(query.data(), {});
  EXPECT_EQ(m.template_index, 0);
  EXPECT_EQ(m.offset, 1);
  EXPECT_EQ(m.sad, 9u);
  std::vector<std::uint32_t> row(1);
  actual_->similarity(query.data(), 1, row.data());
  EXPECT_EQ(row[0], 9u);
}

TEST_P(SadMatchTest, PanoramicOffsetsWrapAround) {
  const SadShape shape = test::sad_shape(4, 2, 0, 1, true);
  const std::vector<std::uint8_t> templ = {1, 2, 3, 4, 5, 6, 7, 8};
  // Query column c = template column (c + 3) mod 4: {4,1,2,3 / 8,5,6,7}.
  const std::vector<std::uint8_t> query = {4, 1, 2, 3, 8, 5, 6, 7};
  fill(shape, templ);
  const SadMatch m = actual_->match(query.data(), {});
  EXPECT_EQ(m.offset, 3);
  EXPECT_EQ(m.sad, 0u);
  SadPerTemplate all;
  actual_->match(query.data(), {}, &all);
  EXPECT_EQ(all.sad, std::vector<std::uint32_t>{0});
}

TEST_P(SadMatchTest, TiesGoToTheLowestIndexThenTheLowestOffset) {
  const SadShape shape = test::sad_shape(4, 1, 1, 1, false);
  // Template 1 and 2 equal; constant rows make every offset tie within a template.
  const std::vector<std::uint8_t> pixels = {90, 90, 90, 90,  // 0: SAD 2*40 = 80 everywhere
                                            60, 60, 60, 60,  // 1: SAD 2*10 = 20 everywhere
                                            60, 60, 60, 60,  // 2: same as 1
                                            30, 30, 30, 30};
  fill(shape, pixels);
  const std::vector<std::uint8_t> query = {0, 50, 50, 0};
  const SadMatch m = actual_->match(query.data(), {});
  EXPECT_EQ(m.template_index, 1);
  EXPECT_EQ(m.offset, 0);
  EXPECT_EQ(m.sad, 20u);
  expect_same(query);
}

TEST_P(SadMatchTest, AppendingInPiecesEqualsAppendingAtOnce) {
  std::mt19937 rng(9);
  const SadShape shape = test::sad_shape(60, 10, 0, 5, true);
  const std::vector<std::uint8_t> pixels = test::drifting_templates(shape, 200, rng);
  expected_ = reference_->create_sad_store(shape);
  actual_ = backend_->create_sad_store(shape);
  expected_->append(pixels.data(), 200);
  for (std::size_t done = 0; done < 200; done += 37) {
    const std::size_t n = std::min<std::size_t>(37, 200 - done);
    actual_->append(pixels.data() + done * template_bytes(shape), n);
  }
  EXPECT_EQ(actual_->size(), 200u);
  expect_same(test::planted_query(shape, pixels.data() + 150 * 600, 25, 5, rng));
}

TEST_P(SadMatchTest, ReadGivesBackTheAppendedTemplates) {
  std::mt19937 rng(11);
  for (const SadShape& shape : shapes()) {
    SCOPED_TRACE(testing::Message()
                 << shape.width << "x" << shape.height << (shape.panoramic ? " panoramic" : ""));
    const std::size_t bytes = template_bytes(shape);
    const std::vector<std::uint8_t> pixels = test::drifting_templates(shape, 40, rng);
    actual_ = backend_->create_sad_store(shape);
    actual_->append(pixels.data(), 25);
    actual_->append(pixels.data() + 25 * bytes, 15);
    std::vector<std::uint8_t> back(40 * bytes);
    actual_->read(0, 40, back.data());
    EXPECT_EQ(back, pixels);
    std::vector<std::uint8_t> part(3 * bytes);
    actual_->read(24, 3, part.data());  // across the two appends
    EXPECT_TRUE(std::equal(part.begin(), part.end(), pixels.begin() + 24 * bytes));
    actual_->read(40, 0, part.data());  // nothing, at the end
    EXPECT_THROW(actual_->read(38, 3, part.data()), std::out_of_range);
  }
}

// min_sads over a stretch is the similarity row's stretch (computed by the reference, each
// template alone), and best_sad of the pair is the same number; the hand-computed case above
// gives 9 at its middle offset.
TEST_P(SadMatchTest, MinSadsOverAStretchAreTheSimilarityRowsStretch) {
  std::mt19937 rng(12);
  for (const SadShape& shape : shapes()) {
    SCOPED_TRACE(testing::Message()
                 << shape.width << "x" << shape.height << (shape.panoramic ? " panoramic" : ""));
    const std::size_t bytes = template_bytes(shape);
    const std::vector<std::uint8_t> pixels = test::drifting_templates(shape, 40, rng);
    fill(shape, pixels);
    const std::vector<std::uint8_t> query(pixels.begin() + 17 * bytes, pixels.begin() + 18 * bytes);
    std::vector<std::uint32_t> row(40);
    expected_->similarity(query.data(), 1, row.data());
    // Several stretches in one call, one after another; an empty one, and the store's end.
    const std::vector<StoreRange> ranges = {{0, 40}, {11, 13}, {30, 0}, {39, 1}, {40, 0}};
    std::vector<std::uint32_t> got(54 + 1, 7u);  // one past the stretches: left alone
    actual_->min_sads(query.data(), ranges.data(), ranges.size(), got.data());
    std::size_t at = 0;
    for (const StoreRange& r : ranges)
      for (std::size_t i = 0; i < r.count; ++i, ++at) {
        EXPECT_EQ(got[at], row[r.first + i]) << "template " << r.first + i;
        EXPECT_EQ(best_sad(shape, query.data(), pixels.data() + (r.first + i) * bytes),
                  row[r.first + i]);
      }
    EXPECT_EQ(at, 54u);
    EXPECT_EQ(got[54], 7u);
    EXPECT_EQ(row[17], 0u);  // the query is template 17
    const StoreRange beyond[2] = {{0, 2}, {38, 3}};
    EXPECT_THROW(actual_->min_sads(query.data(), beyond, 2, got.data()), std::out_of_range);
  }
  const SadShape shape = test::sad_shape(4, 2, 1, 1, false);
  const std::vector<std::uint8_t> templ = {10, 20, 30, 40, 50, 60, 70, 80};
  const std::vector<std::uint8_t> query = {0, 21, 33, 0, 0, 64, 69, 0};
  fill(shape, templ);
  std::uint32_t sad = 0;
  const StoreRange only{0, 1};
  actual_->min_sads(query.data(), &only, 1, &sad);
  EXPECT_EQ(sad, 9u);
  EXPECT_EQ(best_sad(shape, query.data(), templ.data()), 9u);
}

RATSLAM_INSTANTIATE_BACKEND_SUITE(SadMatchTest);

// Runs body(backend, want, got, pixels, n, limited) for stores of n = 200 and 2,000 drifting
// 32x16 templates (shift `shift`) on vulkan (`got`) and the reference (`want`), with the
// device's storage-buffer limit and with 16 KiB (`limited`: chunks of 32 templates of 512 B);
// then checks that the backend stayed validation-clean.
template <typename Body>
void for_each_vulkan_store(int shift, std::uint32_t seed, Body body) {
  for (const char* limit : {"", "16384"}) {
    SCOPED_TRACE(testing::Message() << "max buffer bytes " << limit);
    std::optional<test::ScopedEnv> bytes;
    if (*limit) bytes.emplace("RATSLAM_VULKAN_MAX_BUFFER_BYTES", limit);
    BackendOptions options;
    RATSLAM_VULKAN_OR_SKIP(backend, options);
    auto reference = create_backend(BackendKind::kReference);
    const SadShape shape = test::sad_shape(32, 16, shift, 1, false);
    std::mt19937 rng(seed);
    for (std::size_t n : {200, 2000}) {
      SCOPED_TRACE(n);
      const auto pixels = test::drifting_templates(shape, n, rng);
      auto want = reference->create_sad_store(shape);
      auto got = backend->create_sad_store(shape);
      want->append(pixels.data(), n);
      got->append(pixels.data(), n);
      body(*backend, *want, *got, pixels, n, *limit != 0, rng);
    }
    test::expect_validation_clean(*backend);
  }
}

std::uint64_t up(const TransferCounters& before, const TransferCounters& after) {
  return after.host_to_device_bytes - before.host_to_device_bytes;
}
std::uint64_t down(const TransferCounters& before, const TransferCounters& after) {
  return after.device_to_host_bytes - before.device_to_host_bytes;
}

// What one front-end match moves on vulkan: up, the packed query; down, each chunk's best
// (16 bytes), reduced on the device; the per-template results (8 bytes each) only when asked
// for. So a frame's bytes do not grow with the templates, only with the chunks (each up to the
// storage-buffer limit: 16 KiB here, 32 templates of 512 bytes).
TEST(SadMatchVulkanTest, AMatchMovesTheQueryAndEachChunksBest) {
  for_each_vulkan_store(
      5, 22,
      [](ComputeBackend& backend, SadTemplateStore& want, SadTemplateStore& got,
         const std::vector<std::uint8_t>& pixels, std::size_t n, bool limited, std::mt19937& rng) {
        const std::uint64_t chunks = limited ? (n + 31) / 32 : 1;
        const auto query = test::planted_query(got.shape(), &pixels[(n / 2) * 512], 2, 3, rng);
        for (bool per_template : {false, true}) {
          SadPerTemplate per;
          const TransferCounters before = backend.transfers();
          const SadMatch m = got.match(query.data(), {}, per_template ? &per : nullptr);
          const TransferCounters after = backend.transfers();
          EXPECT_EQ(up(before, after), 512u);
          EXPECT_EQ(down(before, after), 16 * chunks + (per_template ? 8 * n : 0));
          SadPerTemplate want_per;
          const SadMatch w = want.match(query.data(), {}, &want_per);
          EXPECT_TRUE(same_match(m, w))
              << testing::PrintToString(m) << " vs " << testing::PrintToString(w);
          EXPECT_EQ(m.templates_read, w.templates_read);
          if (per_template) {
            EXPECT_EQ(per.sad, want_per.sad);
          }
        }
      });
}

// What min_sads moves on vulkan: up, the packed query and 8 bytes a stretch (a stretch cut
// where a chunk ends counts twice); down, 4 bytes an entry (its best SAD). Not 4 bytes an entry
// up and 8 back, as it was; and never more with a larger store. match_among: the list up, 16
// bytes down.
TEST(SadMatchVulkanTest, ListedMatchesMoveTheQueryTheirListAndTheirResults) {
  for_each_vulkan_store(
      4, 23,
      [](ComputeBackend& backend, SadTemplateStore& want, SadTemplateStore& got,
         const std::vector<std::uint8_t>& pixels, std::size_t, bool limited, std::mt19937& rng) {
        // Three stretches; with the limit (32-template chunks) the first and last cross a chunk
        // end.
        const std::vector<StoreRange> ranges = {{20, 30}, {100, 7}, {150, 41}};
        const std::uint64_t pieces = limited ? 5 : 3;
        const auto query = test::planted_query(got.shape(), &pixels[105 * 512], 1, 3, rng);
        std::vector<std::uint32_t> sads(78), want_sads(78);
        TransferCounters before = backend.transfers();
        got.min_sads(query.data(), ranges.data(), ranges.size(), sads.data());
        TransferCounters after = backend.transfers();
        EXPECT_EQ(up(before, after), 512u + 8 * pieces);
        EXPECT_EQ(down(before, after), 4u * 78);
        want.min_sads(query.data(), ranges.data(), ranges.size(), want_sads.data());
        EXPECT_EQ(sads, want_sads);
        // match_among: the query and 4 bytes an index up; the list's best, reduced on the device,
        // 16 bytes down (one batch), across chunk ends when limited.
        std::vector<std::uint32_t> ids;
        for (std::uint32_t t = 0; t < 190; t += 3) ids.push_back(t);
        before = backend.transfers();
        const SadMatch m = got.match_among(query.data(), {}, ids.data(), ids.size());
        after = backend.transfers();
        EXPECT_EQ(up(before, after), 512u + 4 * ids.size());
        EXPECT_EQ(down(before, after), 16u);
        const SadMatch w = want.match_among(query.data(), {}, ids.data(), ids.size());
        EXPECT_TRUE(same_match(m, w))
            << testing::PrintToString(m) << " vs " << testing::PrintToString(w);
        EXPECT_EQ(m.templates_read, w.templates_read);
      });
}

// Exact pruning: the pruned cpu scan returns what its full scan returns, on every query.
class CpuPruningTest : public testing::Test {
 protected:
  static std::unique_ptr<SadTemplateStore> store(bool prune, const SadShape& shape,
                                                 const std::vector<std::uint8_t>& pixels) {
    BackendOptions options;
    options.prune = prune;
    auto s = create_backend(BackendKind::kCpu, options)->create_sad_store(shape);
    s->append(pixels.data(), pixels.size() / template_bytes(shape));
    return s;
  }
};

TEST_F(CpuPruningTest, PrunedEqualsFullScanOnDriftingScenes) {
  std::mt19937 rng(42);
  for (const SadShape& shape :
       {test::sad_shape(60, 10, 5, 1, false), test::sad_shape(60, 10, 0, 1, true)}) {
    const std::size_t n = 1500;
    const auto pixels = test::drifting_templates(shape, n, rng);
    const auto pruned = store(true, shape, pixels), full = store(false, shape, pixels);
    std::uniform_int_distribution<std::size_t> pick(0, n - 1);
    std::uniform_int_distribution<int> offset(0, shape.offset_count() - 1);
    std::uint64_t read = 0;
    for (int i = 0; i < 100; ++i) {
      const auto query =
          test::planted_query(shape, pixels.data() + pick(rng) * template_bytes(shape),
                              offset(rng) * shape.step, i % 8, rng);
      const SadMatch a = pruned->match(query.data(), {}), b = full->match(query.data(), {});
      ASSERT_PRED2(same_match, a, b) << "query " << i;
      EXPECT_EQ(b.templates_read, n);
      read += a.templates_read;
    }
    EXPECT_LT(read, 100 * n) << "pruning read every template";
    if (!shape.panoramic) {
      EXPECT_LT(read, 100 * n / 2);
    }
  }
}

TEST_F(CpuPruningTest, PrunedEqualsFullScanOnNoiseDuplicatesAndPrefilter) {
  std::mt19937 rng(43);
  const SadShape shape = test::sad_shape(17, 3, 2, 2, false);
  auto pixels = test::noise_pixels(1000 * template_bytes(shape), rng);
  // Duplicates: ties between templates in different pruning blocks.
  std::copy_n(pixels.begin() + 900 * 51, 51, pixels.begin() + 5 * 51);
  std::copy_n(pixels.begin() + 900 * 51, 51, pixels.begin() + 700 * 51);
  const auto pruned = store(true, shape, pixels), full = store(false, shape, pixels);
  for (int i = 0; i < 100; ++i) {
    const auto query = i % 2 ? test::noise_pixels(51, rng)
                             : test::planted_query(shape, pixels.data() + 900 * 51, 2, i % 3, rng);
    SadQuery options;
    if (i % 4 == 1) options.max_sum_difference = 300;
    ASSERT_PRED2(same_match, pruned->match(query.data(), options),
                 full->match(query.data(), options))
        << "query " << i;
  }
}

}  // namespace
}  // namespace ratslam::engine
