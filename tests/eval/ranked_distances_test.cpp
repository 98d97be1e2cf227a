// The distances the evaluation front ends rank earlier frames by (Recall@N's ranked lists):
// hand-computed for the raw front end, and the sequence front end's scores telling apart the
// places whose single frames are identical.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "eval/recall_at_n.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/repeating_route.hpp"

namespace ratslam::eval {
namespace {

SystemConfig small_templates() {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 0;
  c.view.vt_step_match = 1;
  c.view.vt_match_threshold = 0.05;
  return c;
}

cv::Mat grey(int level) { return cv::Mat(32, 64, CV_8UC1, cv::Scalar(level)); }

TEST(RankedDistances, RawIsTheMeanAbsoluteDifferenceOfTheStoredTemplates) {
  auto raw = make_eval_frontend("raw", small_templates());
  ASSERT_TRUE(raw->ranks());
  raw->add_frame(grey(100));
  EXPECT_TRUE(raw->last_frame_distances().empty());  // nothing earlier
  raw->add_frame(grey(200));
  raw->add_frame(grey(100));
  const std::vector<float> d = raw->last_frame_distances();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_FLOAT_EQ(d[0], 0.0f);             // the same image
  EXPECT_FLOAT_EQ(d[1], 100.0f / 255.0f);  // every pixel 100 grey levels apart
}

TEST(RankedDistances, GistRanksTheSameImageFirst) {
  auto gist = make_eval_frontend("gist", small_templates());
  ASSERT_TRUE(gist->ranks());
  cv::Mat a(64, 64, CV_8UC1), b(64, 64, CV_8UC1);
  cv::randu(a, 0, 256);
  cv::randu(b, 0, 256);
  for (const cv::Mat& m : {a, b, a}) gist->add_frame(m);
  const std::vector<float> d = gist->last_frame_distances();
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0], 0.0f, 1e-5f);
  EXPECT_GT(d[1], 0.01f);
}

// References then queries of a route whose single frames have many identical twins: ranked by
// one frame's distance the true place is a coin toss among the twins (ties go to the earliest);
// ranked by sequence score it comes first almost everywhere.
TEST(RankedDistances, SequenceScoresRankWhereSingleFramesCannot) {
  const test::RepeatingRoute route = test::make_repeating_route(60, 4, 6);
  SystemConfig c = small_templates();
  c.sequence.length = 8;
  c.sequence.enhancement_radius = 5;
  c.sequence.uniqueness_radius = 5;
  c.sequence.exclude_recent = 30;
  std::vector<std::size_t> segments;
  std::vector<long long> places;
  for (std::size_t lap = 0; lap < 2; ++lap)
    for (long long p = 0; p < 60; ++p) {
      segments.push_back(lap);
      places.push_back(p);
    }
  const LoopGroundTruth truth = LoopGroundTruth::traversals(segments, places, 0);
  auto raw = make_eval_frontend("raw", c);
  auto sequence = make_sequence_eval_frontend("raw", c);
  ASSERT_TRUE(sequence->ranks());
  RecallAtNCounter raw_ranks({1}), sequence_ranks({1});
  std::size_t f = 0;
  for (const auto* lap : {&route.references, &route.queries})
    for (const cv::Mat& image : *lap) {
      raw->add_frame(image);
      sequence->add_frame(image);
      const std::vector<float> scores = sequence->last_frame_distances();
      ASSERT_EQ(scores.size(), f);
      // Ends within exclude_recent of the frame are never searched.
      for (std::size_t j = f > 30 ? f - 30 : 0; j < f; ++j)
        ASSERT_TRUE(std::isinf(scores[j])) << "frame " << f << " end " << j;
      if (truth.has_true_place(f)) {
        raw_ranks.add(first_correct_rank(raw->last_frame_distances(), f, truth));
        const std::size_t rank = first_correct_rank(scores, f, truth);
        sequence_ranks.add(rank);
        // Past the first L - 1 queries (whose true line would reach back before the query lap),
        // the true place ranks first.
        if (f >= 60 + 7) {
          EXPECT_EQ(rank, 0u) << "query " << f - 60;
        }
      }
      ++f;
    }
  EXPECT_EQ(sequence_ranks.result()[0].queries, 60u);
  EXPECT_LT(raw_ranks.result()[0].recall(), 0.25);
  EXPECT_GE(sequence_ranks.result()[0].hits, 60u - 7u);
}

}  // namespace
}  // namespace ratslam::eval
