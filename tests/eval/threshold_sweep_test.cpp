#include "eval/threshold_sweep.hpp"

#include <gtest/gtest.h>

#include "support/expect_error.hpp"

namespace ratslam::eval {
namespace {

TEST(ParseThresholds, RangeIncludesBothEnds) {
  const auto t = parse_thresholds("0:1:5");
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[1], 0.25);
  EXPECT_DOUBLE_EQ(t[4], 1.0);
  EXPECT_EQ(parse_thresholds("0.1:0.2:1"), std::vector<double>{0.1});
}

TEST(ParseThresholds, ExplicitList) {
  EXPECT_EQ(parse_thresholds("0.05, 0.1,0.2"), (std::vector<double>{0.05, 0.1, 0.2}));
}

TEST(ParseThresholds, MalformedSpecsNameTheProblem) {
  EXPECT_ERROR_MENTIONING(std::invalid_argument, parse_thresholds("0:1"), "a:b:n");
  EXPECT_ERROR_MENTIONING(std::invalid_argument, parse_thresholds("0:1:0"), "n must be");
  EXPECT_ERROR_MENTIONING(std::invalid_argument, parse_thresholds("0:1:2.5"), "n must be");
  EXPECT_ERROR_MENTIONING(std::invalid_argument, parse_thresholds("1:0:3"), "must not exceed");
  EXPECT_ERROR_MENTIONING(std::invalid_argument, parse_thresholds("0:x:3"), "'x'");
  EXPECT_ERROR_MENTIONING(std::invalid_argument, parse_thresholds("0.1,-1"), "'-1'");
}

}  // namespace
}  // namespace ratslam::eval
