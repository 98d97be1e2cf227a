#include "eval/recall_at_n.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "support/expect_error.hpp"

namespace ratslam::eval {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Two traversals of places 0..3 (frames 0-3, then 4-7), tolerance 0 unless said.
LoopGroundTruth two_laps(long long tolerance = 0) {
  return LoopGroundTruth::traversals({0, 0, 0, 0, 1, 1, 1, 1}, {0, 1, 2, 3, 0, 1, 2, 3}, tolerance);
}

TEST(FirstCorrectRank, HandMadeRankingsOverAnEarlierTraversal) {
  const LoopGroundTruth truth = two_laps();
  // Frame 4 (place 0): its true frame 0 is the farthest of four candidates.
  EXPECT_EQ(first_correct_rank({0.5f, 0.1f, 0.2f, 0.3f}, 4, truth), 3u);
  // Frame 5 (place 1): frame 4 is closest but in the same traversal, so no candidate.
  EXPECT_EQ(first_correct_rank({0.3f, 0.1f, 0.2f, 0.4f, 0.0f}, 5, truth), 0u);
  // Frame 6 (place 2): frame 0 is not ranked (infinite); frame 1 ties with the true frame 2 and
  // goes first (lower index), frame 3 is closer: rank 2.
  EXPECT_EQ(first_correct_rank({kInf, 0.2f, 0.2f, 0.1f, 0.0f, 0.0f}, 6, truth), 2u);
  // Frame 7: nothing ranked.
  EXPECT_EQ(first_correct_rank({}, 7, truth), kNoCorrectCandidate);
  // NaN is no candidate either.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(first_correct_rank({nan, 0.1f, 0.2f, 0.3f}, 4, truth), kNoCorrectCandidate);
}

TEST(FirstCorrectRank, ToleranceWidensTheCorrectCandidates) {
  // At tolerance 1 frame 1 (place 1) is also a true place of frame 4 (place 0), and the closest.
  EXPECT_EQ(first_correct_rank({0.5f, 0.1f, 0.2f, 0.3f}, 4, two_laps(1)), 0u);
}

TEST(FirstCorrectRank, SequenceCandidatesLieAtLeastMinGapBack) {
  // Frame 5's true place is frame 0; min_gap 3 leaves candidates 0, 1, 2 (frames 3 and 4, though
  // closer, are too recent).
  const LoopGroundTruth truth = LoopGroundTruth::sequence(6, {{5, 0}}, 3, 0);
  EXPECT_EQ(first_correct_rank({0.4f, 0.3f, 0.2f, 0.0f, 0.1f}, 5, truth), 2u);
}

TEST(FirstCorrectRank, ReferenceListsRankOnlyReferences) {
  // References 0-2, queries 3-4; query 3's true references are 0 and 2.
  const LoopGroundTruth truth = LoopGroundTruth::reference_lists(
      {0, 0, 0, 1, 1}, {{}, {}, {}, {0, 2}, {}}, {false, false, false, true, true}, 0);
  EXPECT_EQ(first_correct_rank({0.3f, 0.1f, 0.2f}, 3, truth), 1u);
  // Query 4's list is empty: it has no true place, so no rank.
  EXPECT_EQ(first_correct_rank({0.3f, 0.1f, 0.2f, 0.0f}, 4, truth), kNoCorrectCandidate);
}

TEST(RecallAtNCounter, CountsHitsOverEveryQueryWithATruePlace) {
  // Ranks of the four frames of the traversal example: 3, 0, 2, none.
  RecallAtNCounter counter({1, 3, 4, 20});
  for (std::size_t rank : {std::size_t{3}, std::size_t{0}, std::size_t{2}, kNoCorrectCandidate})
    counter.add(rank);
  const std::vector<RecallAtN> r = counter.result();
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].n, 1u);
  EXPECT_EQ(r[0].hits, 1u);
  EXPECT_EQ(r[0].queries, 4u);
  EXPECT_DOUBLE_EQ(r[0].recall(), 0.25);
  EXPECT_DOUBLE_EQ(r[1].recall(), 0.5);   // ranks 0 and 2
  EXPECT_DOUBLE_EQ(r[2].recall(), 0.75);  // and 3
  EXPECT_DOUBLE_EQ(r[3].recall(), 0.75);  // the unranked query is a miss at every N
  EXPECT_DOUBLE_EQ(RecallAtNCounter({1}).result()[0].recall(), 0.0);  // no query: 0
}

TEST(ParseRecallAt, SortsAndValidates) {
  EXPECT_EQ(parse_recall_at(kDefaultRecallAt), (std::vector<std::size_t>{1, 5, 10, 20}));
  EXPECT_EQ(parse_recall_at("20, 1"), (std::vector<std::size_t>{1, 20}));
  for (const char* bad : {"", "0", "a", "-1", "1.5", "1,,5", "100001"})
    test::expect_error_mentioning<std::invalid_argument>([&] { parse_recall_at(bad); },
                                                         {"--recall-at"});
  test::expect_error_mentioning<std::invalid_argument>([] { parse_recall_at("5,1,5"); }, {"twice"});
}

}  // namespace
}  // namespace ratslam::eval
