// BatchSequenceMatcher, its heat map and its scoring: a generated route where single frames
// repeat but sequences do not, and small cases computed by hand.
#include "sequence_matching/batch_sequence_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/batch_match_scoring.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/batch_difference_image.hpp"
#include "sequence_matching/frame_descriptor_encoder.hpp"
#include "sequence_matching/repeating_route.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::sequence_matching {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<engine::ComputeBackend> reference_backend() {
  return std::shared_ptr<engine::ComputeBackend>(
      engine::create_backend(engine::BackendKind::kReference));
}

// 16x8 templates of the 64x32 route images, no shifts: mean |difference| per pixel.
SystemConfig route_config() {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 0;
  c.view.vt_step_match = 1;
  return c;
}

std::vector<FrameDescriptor> encode_all(const FrameDescriptorEncoder& encoder,
                                        const std::vector<cv::Mat>& images) {
  std::vector<FrameDescriptor> out;
  for (const cv::Mat& image : images) out.push_back(encoder.encode(image, ChannelOrder::kBGR));
  return out;
}

engine::SequenceSearchParams route_search(int length) {
  engine::SequenceSearchParams p;
  p.length = length;
  p.enhancement_radius = 5;
  p.uniqueness_radius = 2;
  return p;  // speeds 0.8 .. 1.2
}

TEST(BatchSequenceMatcher, FindsEveryTrueMatchWhereSingleFramesAreAmbiguous) {
  const int length = 8;
  const test::RepeatingRoute route = test::make_repeating_route(60, 4, 6);
  const auto encoder = make_frame_descriptor_encoder("raw", route_config());
  const auto references = encode_all(*encoder, route.references);
  const auto queries = encode_all(*encoder, route.queries);

  // The single-frame nearest neighbour: it can only pick among identical twins by noise.
  DistanceColumnStore store(encoder->layout(), reference_backend());
  for (const auto& r : references) store.append(r);
  std::size_t nearest_correct = 0;
  std::vector<float> column(references.size());
  for (std::size_t q = 0; q < queries.size(); ++q) {
    store.column(queries[q], column.data());
    const auto best = std::min_element(column.begin(), column.end()) - column.begin();
    nearest_correct += static_cast<std::size_t>(best) == q ? 1 : 0;
  }
  EXPECT_LT(nearest_correct, queries.size() / 2) << "single frames should be ambiguous";

  BatchSequenceMatcher matcher(encoder->layout(), reference_backend(), route_search(length));
  matcher.add_references(references);
  std::size_t progress_calls = 0, last_done = 0;
  const auto matches = matcher.match(queries, {}, [&](std::size_t done) {
    ++progress_calls;
    EXPECT_GT(done, last_done);
    last_done = done;
  });
  ASSERT_EQ(matches.size(), queries.size());
  EXPECT_GE(progress_calls, 1u);
  EXPECT_EQ(last_done, queries.size());
  for (std::size_t q = 0; q < matches.size(); ++q) {
    if (q + 1 < static_cast<std::size_t>(length)) {
      EXPECT_FALSE(matches[q].decided()) << "query " << q << " has fewer than L frames";
      EXPECT_EQ(matches[q].reference, -1);
      continue;
    }
    EXPECT_EQ(matches[q].reference, static_cast<std::int64_t>(q)) << "query " << q;
    // Strictly better than every line ending elsewhere; at least one frame of any other line
    // shows another texture, so the gap is a clear fraction of a z-score per frame.
    EXPECT_GT(matches[q].uniqueness, 0.1) << "query " << q;
    EXPECT_GT(std::abs(matches[q].second_end - matches[q].reference), 2) << "query " << q;
  }
}

// start_length: query q < L - 1 (q + 1 >= S) is searched as a sequence of its q + 1 queries,
// exactly as a matcher of length q + 1 searches it, whatever the tiling; the rest are unchanged.
TEST(BatchSequenceMatcher, StartLengthSearchesTheFirstQueriesWithTheirSequence) {
  const int length = 8, start = 3;
  const test::RepeatingRoute route = test::make_repeating_route(60, 4, 6);
  const auto encoder = make_frame_descriptor_encoder("raw", route_config());
  const auto references = encode_all(*encoder, route.references);
  const auto queries = encode_all(*encoder, route.queries);
  BatchSequenceMatcher plain(encoder->layout(), reference_backend(), route_search(length));
  plain.add_references(references);
  const auto without = plain.match(queries);
  BatchSequenceMatcher started(encoder->layout(), reference_backend(), route_search(length), 2);
  started.add_references(references);
  started.set_start_length(start);
  const auto with = started.match(queries);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    if (q + 1 >= static_cast<std::size_t>(length)) {
      EXPECT_EQ(with[q].reference, without[q].reference) << "query " << q;
      EXPECT_EQ(with[q].uniqueness, without[q].uniqueness) << "query " << q;
      continue;
    }
    if (q + 1 < static_cast<std::size_t>(start)) {
      EXPECT_FALSE(with[q].decided()) << "query " << q;
      continue;
    }
    BatchSequenceMatcher shorter(encoder->layout(), reference_backend(),
                                 route_search(static_cast<int>(q) + 1));
    shorter.add_references(references);
    const auto want = shorter.match(queries);
    EXPECT_EQ(with[q].reference, want[q].reference) << "query " << q;
    EXPECT_EQ(with[q].score, want[q].score) << "query " << q;
    EXPECT_EQ(with[q].uniqueness, want[q].uniqueness) << "query " << q;
  }
  test::expect_error_mentioning<std::invalid_argument>([&] { started.set_start_length(1); },
                                                       {"sequence.start_length", "1"});
}

TEST(BatchSequenceMatcher, TilesAndTheRowSinkDoNotChangeTheResult) {
  const test::RepeatingRoute route = test::make_repeating_route(40, 4, 6, 11);
  const auto encoder = make_frame_descriptor_encoder("raw", route_config());
  const auto references = encode_all(*encoder, route.references);
  const auto queries = encode_all(*encoder, route.queries);
  std::vector<std::vector<SequenceMatch>> results;
  for (std::size_t tile : {std::size_t{1}, std::size_t{7}, std::size_t{0}}) {
    BatchSequenceMatcher matcher(encoder->layout(), reference_backend(), route_search(6), tile);
    matcher.add_references(references);
    std::vector<float> matrix(queries.size() * references.size(), -1.0f);
    std::vector<int> seen(queries.size(), 0);
    results.push_back(
        matcher.match(queries, [&](std::size_t first, const float* rows, std::size_t count) {
          if (tile) {
            EXPECT_LE(count, tile);
          }
          for (std::size_t i = 0; i < count * references.size(); ++i)
            matrix[first * references.size() + i] = rows[i];
          for (std::size_t q = first; q < first + count; ++q) ++seen[q];
        }));
    for (int s : seen) EXPECT_EQ(s, 1);
    // Every row is the query's distance column.
    DistanceColumnStore store(encoder->layout(), reference_backend());
    for (const auto& r : references) store.append(r);
    std::vector<float> column(references.size());
    for (std::size_t q = 0; q < queries.size(); q += 13) {
      store.column(queries[q], column.data());
      for (std::size_t j = 0; j < references.size(); ++j)
        EXPECT_EQ(matrix[q * references.size() + j], column[j]) << q << "," << j;
    }
  }
  for (std::size_t r = 1; r < results.size(); ++r)
    for (std::size_t q = 0; q < queries.size(); ++q) {
      EXPECT_EQ(results[r][q].reference, results[0][q].reference) << q;
      EXPECT_EQ(results[r][q].score, results[0][q].score) << q;
      EXPECT_EQ(results[r][q].uniqueness, results[0][q].uniqueness) << q;
    }
}

// One-pixel descriptors so every number can be worked out on paper (see the comments).
TEST(BatchSequenceMatcher, HandComputedTwoFrameSequence) {
  DescriptorLayout layout;
  layout.sad_shape.width = 1;
  layout.sad_shape.height = 1;
  auto pixel = [](std::uint8_t v) {
    FrameDescriptor d;
    d.bytes = {v};
    return d;
  };
  engine::SequenceSearchParams p;
  p.length = 2;
  p.speeds = {1.0};
  p.enhancement_radius = 1;
  p.uniqueness_radius = 0;
  BatchSequenceMatcher matcher(layout, reference_backend(), p);
  matcher.add_references({pixel(0), pixel(255), pixel(0)});
  // Query 0's distances [0, 1, 0] enhance (windows truncated at the ends) to [-1, sqrt2, -1];
  // query 1's [1, 0, 1] to [1, -sqrt2, 1]. At query 1, end j scores e1[j] + e0[j-1]: end 0 has
  // no valid line, end 1 -sqrt2 - 1, end 2 1 + sqrt2. Uniqueness (second - best) / L = 1 + sqrt2.
  const auto m = matcher.match({pixel(0), pixel(255)});
  ASSERT_EQ(m.size(), 2u);
  EXPECT_FALSE(m[0].decided());
  EXPECT_EQ(m[0].uniqueness, 0.0);
  EXPECT_EQ(m[1].reference, 1);
  EXPECT_NEAR(m[1].score, -1.0 - std::sqrt(2.0), 1e-5);
  EXPECT_EQ(m[1].second_end, 2);
  EXPECT_NEAR(m[1].second_score, 1.0 + std::sqrt(2.0), 1e-5);
  EXPECT_NEAR(m[1].uniqueness, 1.0 + std::sqrt(2.0), 1e-5);
  EXPECT_TRUE(m[1].declared(2.4));
  EXPECT_FALSE(m[1].declared(2.5));
}

TEST(BatchSequenceMatcher, CheckFitsNamesTheValue) {
  engine::SequenceSearchParams p;
  p.length = 10;
  p.enhancement_radius = 10;
  EXPECT_NO_THROW(BatchSequenceMatcher::check_fits(p, 21, 10));
  try {
    BatchSequenceMatcher::check_fits(p, 100, 9);
    FAIL() << "a sequence longer than the queries";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sequence.length 10"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("9 query frames"), std::string::npos) << e.what();
  }
  try {
    BatchSequenceMatcher::check_fits(p, 20, 100);
    FAIL() << "an enhancement window wider than the references";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2R+1 = 21"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("20 reference frames"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BatchSequenceMatcher::check_fits(p, 0, 100), std::invalid_argument);
}

TEST(BatchSequenceMatcher, TileSizeIsBounded) {
  EXPECT_EQ(BatchSequenceMatcher::tile_queries_for(1788), 512u);
  EXPECT_EQ(BatchSequenceMatcher::tile_queries_for(100000), (std::size_t{1} << 24) / 100000);
  EXPECT_EQ(BatchSequenceMatcher::tile_queries_for(std::size_t{1} << 30), 1u);
}

TEST(SequenceUniqueness, IsTheScoreGapPerFrameAndNeedsASecondCandidate) {
  engine::SequenceResult r;
  r.end = 4;
  r.score = 1.0f;
  r.second_end = 9;
  r.second_score = 3.0f;
  EXPECT_TRUE(sequence_uniqueness(r, 2).has_second);
  EXPECT_DOUBLE_EQ(sequence_uniqueness(r, 2).value, 1.0);
  EXPECT_TRUE(sequence_uniqueness(r, 2).unique_at(1.0));
  EXPECT_FALSE(sequence_uniqueness(r, 2).unique_at(1.01));
  // No candidate outside the uniqueness window: no match at any threshold, 0 included.
  r.second_end = -1;
  r.second_score = engine::SequenceResult::kNoScore;
  EXPECT_FALSE(sequence_uniqueness(r, 2).has_second);
  EXPECT_EQ(sequence_uniqueness(r, 2).value, 0.0);
  EXPECT_FALSE(sequence_uniqueness(r, 2).unique_at(0.0));
  // No best at all.
  EXPECT_FALSE(sequence_uniqueness(engine::SequenceResult{}, 2).unique_at(0.0));
}

// Three references all within ±uniqueness_radius of any best end: every query is decided (it has
// a best end) but nothing shows the best is unique, so no threshold declares it, as online
// (SequenceViewCells gives such a frame no sequence decision).
TEST(BatchSequenceMatcher, WithoutASecondCandidateNothingIsDeclared) {
  DescriptorLayout layout;
  layout.sad_shape.width = 1;
  layout.sad_shape.height = 1;
  auto pixel = [](std::uint8_t v) {
    FrameDescriptor d;
    d.bytes = {v};
    return d;
  };
  engine::SequenceSearchParams p;
  p.length = 2;
  p.speeds = {1.0};
  p.enhancement_radius = 1;
  p.uniqueness_radius = 5;
  BatchSequenceMatcher matcher(layout, reference_backend(), p);
  matcher.add_references({pixel(0), pixel(255), pixel(0)});
  const auto m = matcher.match({pixel(0), pixel(255), pixel(0)});
  ASSERT_EQ(m.size(), 3u);
  for (std::size_t q = 1; q < 3; ++q) {
    EXPECT_TRUE(m[q].decided()) << q;
    EXPECT_FALSE(m[q].has_second()) << q;
    EXPECT_EQ(m[q].uniqueness, 0.0) << q;
    EXPECT_FALSE(m[q].declared(0.0)) << q;
  }
  EXPECT_TRUE(exact_uniqueness_thresholds(m).empty());
}

TEST(ResidentRing, RefusesWhatCannotFitWithTheEstimate) {
  EXPECT_EQ(resident_ring_bytes(1000, 1000000), 4000000000u);  // the 4 GB
  EXPECT_NO_THROW(check_resident_ring(1000, 1000000, 4000000000u));
  test::expect_error_mentioning<std::invalid_argument>(
      [] { check_resident_ring(1000, 1000000, 2000000000u); },
      {"sequence.length 1000", "1000000 stored frames", "4.0 GB", "2.0 GB"});
  EXPECT_NO_THROW(check_resident_ring(1000, 1000000, 0));  // memory unknown: no limit
  // The machine's bound: half of its memory, far above a small run's ring.
  EXPECT_GT(resident_ring_limit_bytes(), resident_ring_bytes(1000, 10000));
  // Batch: the references' ring, before any work.
  engine::SequenceSearchParams p;
  p.length = 1000;
  p.enhancement_radius = 10;
  test::expect_error_mentioning<std::invalid_argument>(
      [&] { BatchSequenceMatcher::check_fits(p, 1000000, 1000, 1000000000u); },
      {"sequence.length 1000", "4.0 GB"});
  EXPECT_NO_THROW(BatchSequenceMatcher::check_fits(p, 1000000, 1000, 0));
}

// Three places seen in both traversals, tolerance 0: hand-counted outcomes.
TEST(BatchMatchScoring, CountsDeclaredMatchesAgainstTheTruth) {
  const auto truth = eval::LoopGroundTruth::traversals({0, 0, 0, 1, 1, 1}, {0, 1, 2, 0, 1, 2}, 0);
  std::vector<SequenceMatch> m(3);
  m[1].reference = 1;   // true
  m[1].second_end = 2;  // a rival outside the window: the uniqueness means something
  m[1].uniqueness = 2.0;
  m[2].reference = 0;  // false
  m[2].second_end = 2;
  m[2].uniqueness = 0.5;
  eval::MatchCounts c = score_batch_matches(m, truth, 3, 0.0);
  EXPECT_EQ(c.true_matches, 1u);
  EXPECT_EQ(c.false_matches, 1u);
  EXPECT_EQ(c.positives, 3u);
  EXPECT_EQ(c.view_cells, 3u);
  c = score_batch_matches(m, truth, 3, 1.0);
  EXPECT_EQ(c.true_matches, 1u);
  EXPECT_EQ(c.false_matches, 0u);
  EXPECT_EQ(exact_uniqueness_thresholds(m), (std::vector<double>{0.5, 2.0}));
  const auto curve = sweep_uniqueness(m, truth, 3, {0.5, 2.0});
  ASSERT_EQ(curve.size(), 2u);
  EXPECT_DOUBLE_EQ(curve[0].precision, 0.5);
  EXPECT_DOUBLE_EQ(curve[1].precision, 1.0);
  EXPECT_DOUBLE_EQ(curve[1].recall, 1.0 / 3.0);
  EXPECT_TRUE(batch_match_correct(truth, 3, 1, 1));
  EXPECT_FALSE(batch_match_correct(truth, 3, 2, 0));
}

TEST(BatchMatchScoring, ThinsALongSweepToTheRequestedPoints) {
  std::vector<SequenceMatch> m(50);
  for (std::size_t q = 0; q < m.size(); ++q) {
    m[q].reference = 0;
    m[q].second_end = 1;
    m[q].uniqueness = static_cast<double>(q);
  }
  const auto t = exact_uniqueness_thresholds(m, 11);
  ASSERT_EQ(t.size(), 11u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 49.0);
}

TEST(BatchMatchScoring, LoadsACorrespondenceTableForTwoFolders) {
  test::TempDir dir;
  const auto saved =
      test::save_repeating_route(test::make_repeating_route(12, 3, 4), dir.path() / "route");
  std::vector<std::string> refs, queries;
  for (int f = 0; f < 12; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame%03d.png", f);
    refs.push_back(saved.reference + "/" + name);
    queries.push_back(saved.query + "/" + name);
  }
  const auto truth = load_batch_ground_truth(saved.ground_truth, refs, queries, 1);
  EXPECT_EQ(truth.positives(), 12u);
  EXPECT_TRUE(batch_match_correct(truth, 12, 5, 6));
  EXPECT_FALSE(batch_match_correct(truth, 12, 5, 7));
  // A folder the table does not name.
  std::vector<std::string> evening;
  for (const auto& q : queries)
    evening.push_back("/elsewhere/evening/" + fs::path(q).filename().string());
  EXPECT_THROW(load_batch_ground_truth(saved.ground_truth, refs, evening, 1),
               eval::GroundTruthError);
}

TEST(BatchDifferenceImage, AveragesBlocksOfALargeMatrix) {
  BatchDifferenceImage image(4, 4, 2);
  const std::vector<float> rows = {0, 1, 2,  3,  //
                                   4, 5, 6,  7,  //
                                   8, 9, 10, 11, 12, 13, 14, 15};
  image.add_rows(0, rows.data(), 2);
  image.add_rows(2, rows.data() + 8, 2);
  ASSERT_EQ(image.rows(), 2u);
  ASSERT_EQ(image.cols(), 2u);
  EXPECT_DOUBLE_EQ(image.cell(0, 0), (0 + 1 + 4 + 5) / 4.0);
  EXPECT_DOUBLE_EQ(image.cell(1, 1), (10 + 11 + 14 + 15) / 4.0);
  EXPECT_EQ(image.query_cell(3), 1u);
  test::TempDir dir;
  const std::string path = dir.str("m.png");
  image.write_png({{1, 2, BatchDifferenceImage::Dot::Kind::kTrue}}, "test", path);
  const cv::Mat back = cv::imread(path);
  EXPECT_FALSE(back.empty());
  EXPECT_GT(back.cols, 200);
}

TEST(BatchDifferenceImage, KeepsASmallMatrixWhole) {
  BatchDifferenceImage image(3, 5, 1024);
  EXPECT_EQ(image.rows(), 3u);
  EXPECT_EQ(image.cols(), 5u);
  EXPECT_EQ(image.reference_cell(4), 4u);
}

}  // namespace
}  // namespace ratslam::sequence_matching
