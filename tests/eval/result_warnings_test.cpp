// The warnings `eval` gives about a best-F1 point that says little (eval/result_warnings.hpp).
#include "eval/result_warnings.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using ratslam::eval::PrPoint;
using ratslam::eval::PrSummary;
using ratslam::eval::result_warnings;
using ratslam::eval::template_collapse_warning;

PrPoint point(double threshold, std::size_t true_matches, std::size_t positives,
              std::size_t view_cells) {
  PrPoint p;
  p.threshold = threshold;
  p.counts.true_matches = true_matches;
  p.counts.positives = positives;
  p.counts.view_cells = view_cells;
  return p;
}

PrSummary best_at(std::size_t index) {
  PrSummary s;
  s.best_index = index;
  return s;
}

TEST(ResultWarnings, CollapsedStoreIsNamedWithItsCounts) {
  // The README's old example: 4 view cells for 400 frames at the best threshold.
  const std::vector<PrPoint> curve{point(0.05, 50, 200, 300), point(0.3, 12, 200, 4)};
  const auto w = result_warnings(curve, best_at(1), 400);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("collapsed to 4 view cells for 400 frames"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("0.3"), std::string::npos) << w[0];
  // 20 view cells of 400 is exactly the 5 % limit: no longer collapsed.
  EXPECT_TRUE(result_warnings({point(0.3, 12, 200, 20)}, best_at(0), 400).empty());
  EXPECT_EQ(result_warnings({point(0.3, 12, 200, 19)}, best_at(0), 400).size(), 1u);
}

TEST(ResultWarnings, RecallOnAHandfulOfFramesIsNamed) {
  const auto w = result_warnings({point(0.1, 3, 200, 150)}, best_at(0), 400);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("rests on 3 true matches of 200"), std::string::npos) << w[0];
  EXPECT_NE(result_warnings({point(0.1, 1, 200, 150)}, best_at(0), 400)[0].find("1 true match of"),
            std::string::npos);
  EXPECT_TRUE(result_warnings({point(0.1, 10, 200, 150)}, best_at(0), 400).empty());
  // Both at once.
  EXPECT_EQ(result_warnings({point(0.1, 2, 200, 3)}, best_at(0), 400).size(), 2u);
}

TEST(ResultWarnings, NothingToJudgeGivesNoWarning) {
  EXPECT_TRUE(result_warnings({}, best_at(0), 400).empty());
  EXPECT_TRUE(result_warnings({point(0.1, 0, 0, 0)}, best_at(3), 400).empty());  // bad index
  EXPECT_TRUE(result_warnings({point(0.1, 0, 0, 0)}, best_at(0), 0).empty());
}

// `ratslam run`'s form: the case (4 templates for 111 frames) warns, 6 of 111 does not.
TEST(ResultWarnings, RunTemplateCollapse) {
  const std::string w = template_collapse_warning(4, 111);
  EXPECT_NE(w.find("4 templates for 111 frames"), std::string::npos) << w;
  EXPECT_NE(template_collapse_warning(1, 40).find("1 template for"), std::string::npos);
  EXPECT_TRUE(template_collapse_warning(6, 111).empty());  // 5.4 % >= 5 %
  EXPECT_TRUE(template_collapse_warning(1, 19).empty());   // too short to judge
}

}  // namespace
