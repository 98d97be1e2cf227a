// Similarity matrix (SadTemplateStore::similarity): M queries x N templates of best SADs over
// all offsets, no prefilter. Every backend against the reference, and against its own match().
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "support/backend_fixture.hpp"
#include "support/template_data.hpp"

namespace ratslam::engine {
namespace {

using test::template_bytes;

class SimilarityMatrixTest : public test::BackendTest {
 protected:
  // The matrix of `queries` against `templates` from the backend under test and the reference.
  void compare(const SadShape& shape, const std::vector<std::uint8_t>& templates,
               const std::vector<std::uint8_t>& queries) {
    const std::size_t n = templates.size() / template_bytes(shape);
    const std::size_t m = queries.size() / template_bytes(shape);
    auto expected = reference_->create_sad_store(shape);
    auto actual = backend_->create_sad_store(shape);
    expected->append(templates.data(), n);
    actual->append(templates.data(), n);
    std::vector<std::uint32_t> want(m * n, 1), got(m * n, 2);
    expected->similarity(queries.data(), m, want.data());
    actual->similarity(queries.data(), m, got.data());
    ASSERT_EQ(want, got);
    // Row i is query i's per-template best from match() with the default (open) prefilter.
    for (std::size_t i = 0; i < m; i += std::max<std::size_t>(1, m / 3)) {
      SadPerTemplate all;
      actual->match(queries.data() + i * template_bytes(shape), {}, &all);
      EXPECT_EQ(all.sad, std::vector<std::uint32_t>(got.begin() + i * n, got.begin() + (i + 1) * n))
          << "query " << i;
    }
  }
};

TEST_P(SimilarityMatrixTest, MatchesReferenceAtAwkwardSizes) {
  std::mt19937 rng(7767517);
  const std::vector<SadShape> shapes = {test::sad_shape(60, 10, 5, 1, false),
                                        test::sad_shape(17, 3, 2, 2, false),
                                        test::sad_shape(60, 10, 0, 5, true)};
  for (const SadShape& shape : shapes)
    for (auto [m, n] :
         {std::pair<std::size_t, std::size_t>{1, 1}, {13, 127}, {5, 128}, {3, 1000}}) {
      SCOPED_TRACE(testing::Message()
                   << shape.width << "x" << shape.height << " M=" << m << " N=" << n);
      compare(shape, test::noise_pixels(n * template_bytes(shape), rng),
              test::noise_pixels(m * template_bytes(shape), rng));
    }
}

TEST_P(SimilarityMatrixTest, PlantedQueriesGiveZeroOnTheirTemplate) {
  std::mt19937 rng(8);
  const SadShape shape = test::sad_shape(17, 3, 2, 2, false);
  const auto templates = test::drifting_templates(shape, 300, rng);
  std::vector<std::uint8_t> queries;
  for (std::size_t t : {0, 150, 299}) {
    const auto q =
        test::planted_query(shape, templates.data() + t * template_bytes(shape), 4, 0, rng);
    queries.insert(queries.end(), q.begin(), q.end());
  }
  compare(shape, templates, queries);
  auto store = backend_->create_sad_store(shape);
  store->append(templates.data(), 300);
  std::vector<std::uint32_t> out(3 * 300);
  store->similarity(queries.data(), 3, out.data());
  EXPECT_EQ(out[0 * 300 + 0], 0u);
  EXPECT_EQ(out[1 * 300 + 150], 0u);
  EXPECT_EQ(out[2 * 300 + 299], 0u);
}

TEST_P(SimilarityMatrixTest, NoQueriesOrNoTemplatesWriteNothing) {
  const SadShape shape = test::sad_shape(60, 10, 5, 1, false);
  auto store = backend_->create_sad_store(shape);
  std::vector<std::uint32_t> out(4, 7);
  const std::vector<std::uint8_t> query(600, 1);
  store->similarity(query.data(), 1, out.data());  // empty store
  EXPECT_EQ(out, std::vector<std::uint32_t>(4, 7));
  store->append(query.data(), 1);
  store->similarity(query.data(), 0, out.data());
  EXPECT_EQ(out, std::vector<std::uint32_t>(4, 7));
}

RATSLAM_INSTANTIATE_BACKEND_SUITE(SimilarityMatrixTest);

}  // namespace
}  // namespace ratslam::engine
