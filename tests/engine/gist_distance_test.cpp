// Batch Gist distance (engine/*/gist_distance.cpp): every backend against the reference on
// random vectors. Float kernel: distances agree within a relative 1e-5 (sums run in different
// orders); the nearest index must be identical (inputs keep the best well separated).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "support/backend_fixture.hpp"

namespace ratslam::engine {
namespace {

constexpr float kRelativeTolerance = 1e-5f;

std::vector<float> random_vectors(std::size_t count, std::size_t dimension, std::mt19937& rng) {
  std::uniform_real_distribution<float> value(-1.0f, 1.0f);
  std::vector<float> out(count * dimension);
  for (float& v : out) v = value(rng);
  return out;
}

class GistDistanceTest : public test::BackendTest {};

TEST_P(GistDistanceTest, MatchesReferenceAtAwkwardSizes) {
  std::mt19937 rng(7767517);
  for (std::size_t dimension : {1, 13, 512})
    for (std::size_t n : {1, 13, 127, 128, 1000}) {
      SCOPED_TRACE(testing::Message() << "dimension " << dimension << ", N " << n);
      const auto vectors = random_vectors(n, dimension, rng);
      auto expected = reference_->create_gist_store(dimension);
      auto actual = backend_->create_gist_store(dimension);
      expected->append(vectors.data(), n);
      actual->append(vectors.data(), n);
      ASSERT_EQ(actual->size(), n);
      // A query near a chosen vector (on it in one dimension, where 1000 random values crowd),
      // so the nearest one is unambiguous.
      std::vector<float> query(vectors.begin() + (n / 2) * dimension,
                               vectors.begin() + (n / 2 + 1) * dimension);
      if (dimension > 1)
        for (float& v : query) v += 0.001f;
      std::vector<float> want, got;
      const GistMatch a = expected->match(query.data(), &want);
      const GistMatch b = actual->match(query.data(), &got);
      EXPECT_EQ(a.index, static_cast<std::int64_t>(n / 2));
      EXPECT_EQ(b.index, a.index);
      EXPECT_NEAR(b.distance, a.distance, kRelativeTolerance * (a.distance + 1e-6f));
      ASSERT_EQ(got.size(), n);
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_NEAR(got[i], want[i], kRelativeTolerance * want[i]) << "vector " << i;
      EXPECT_EQ(actual->match(query.data()).index, a.index);  // without distances too
    }
}

TEST_P(GistDistanceTest, HandComputedDistanceAndTieGoesToTheLowestIndex) {
  auto store = backend_->create_gist_store(3);
  const std::vector<float> vectors = {0, 0, 0, 1, 2, 2, 1, 2, 2};  // 1 and 2 equal
  store->append(vectors.data(), 3);
  const std::vector<float> query = {1, 2, 3};
  std::vector<float> distances;
  const GistMatch m = store->match(query.data(), &distances);
  EXPECT_EQ(m.index, 1);
  EXPECT_FLOAT_EQ(m.distance, 1.0f);
  EXPECT_FLOAT_EQ(distances[0], 14.0f);  // 1 + 4 + 9
}

TEST_P(GistDistanceTest, UpdateOverwritesOneVector) {
  std::mt19937 rng(2);
  auto store = backend_->create_gist_store(512);
  const auto vectors = random_vectors(300, 512, rng);
  store->append(vectors.data(), 300);
  const auto replacement = random_vectors(1, 512, rng);
  store->update(42, replacement.data());
  const GistMatch m = store->match(replacement.data());
  EXPECT_EQ(m.index, 42);
  EXPECT_EQ(m.distance, 0.0f);
  EXPECT_THROW(store->update(300, replacement.data()), std::out_of_range);
}

TEST_P(GistDistanceTest, EmptyStoreHasNoMatch) {
  auto store = backend_->create_gist_store(512);
  const std::vector<float> query(512, 0.5f);
  std::vector<float> distances(3);
  const GistMatch m = store->match(query.data(), &distances);
  EXPECT_EQ(m.index, -1);
  EXPECT_TRUE(std::isinf(m.distance));
  EXPECT_TRUE(distances.empty());
}

TEST_P(GistDistanceTest, ReadGivesBackTheStoredVectors) {
  std::mt19937 rng(3);
  auto store = backend_->create_gist_store(32);
  std::vector<float> vectors = random_vectors(20, 32, rng);
  store->append(vectors.data(), 20);
  const auto replacement = random_vectors(1, 32, rng);
  store->update(7, replacement.data());
  std::copy(replacement.begin(), replacement.end(), vectors.begin() + 7 * 32);
  std::vector<float> back(20 * 32);
  store->read(0, 20, back.data());
  EXPECT_EQ(back, vectors);
  std::vector<float> one(32);
  store->read(19, 1, one.data());
  EXPECT_TRUE(std::equal(one.begin(), one.end(), vectors.begin() + 19 * 32));
  EXPECT_THROW(store->read(19, 2, one.data()), std::out_of_range);
}

RATSLAM_INSTANTIATE_BACKEND_SUITE(GistDistanceTest);

}  // namespace
}  // namespace ratslam::engine
