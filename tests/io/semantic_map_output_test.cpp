// The semantic experience map's outputs: objects in experience_map.json (with their map-frame
// placement) and on map.png.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/experience_map_io.hpp"
#include "io/plots.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Experience 0 at (1, 0) facing east, experience 1 at (11, 0); a chair 2 m to the left of
// experience 0 (so at (1, 2)) and a bearing-only person seen from experience 1.
ExperienceMap map_with_objects() {
  ExperienceMapParams p;
  p.exp_initial_em_deg = 0;
  p.exp_loops = 0;
  ExperienceMap map(p);
  map.on_odometry(1.0, 0.0, 1.0);
  map.apply({ExperienceActionType::kCreateNode, -1, 0, 0.0}, 0);
  map.on_odometry(10.0, 0.0, 1.0);
  map.apply({ExperienceActionType::kCreateNode, 0, 1, 0.0}, 1);
  MapObject chair;
  chair.experience_id = 0;
  chair.label = "chair";
  chair.score = 0.75;
  chair.frame = 3;
  chair.bearing_rad = kPi / 2;
  chair.has_range = true;
  chair.range_m = 2.0;
  chair.extent_m = 0.5;
  map.add_object(chair);
  MapObject person;
  person.experience_id = 1;
  person.label = "person";
  person.bearing_rad = -kPi / 4;
  map.add_object(person);
  return map;
}

TEST(SemanticMapJson, ObjectsCarryTheirPlacement) {
  const nlohmann::json j = experience_map_to_json(map_with_objects());
  ASSERT_EQ(j.at("objects").size(), 2u);
  const nlohmann::json& chair = j["objects"][0];
  EXPECT_EQ(chair["label"], "chair");
  EXPECT_EQ(chair["experience_id"], 0);
  EXPECT_EQ(chair["frame"], 3);
  EXPECT_DOUBLE_EQ(chair["score"].get<double>(), 0.75);
  EXPECT_TRUE(chair["has_range"].get<bool>());
  EXPECT_DOUBLE_EQ(chair["range"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(chair["extent"].get<double>(), 0.5);
  EXPECT_NEAR(chair["x"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(chair["y"].get<double>(), 2.0, 1e-12);
  const nlohmann::json& person = j["objects"][1];
  EXPECT_FALSE(person["has_range"].get<bool>());
  EXPECT_NEAR(person["x"].get<double>(), 11.0, 1e-12);  // the experience's position
  EXPECT_NEAR(person["th"].get<double>(), -kPi / 4, 1e-12);
  // A map without objects still has the (empty) array.
  EXPECT_TRUE(experience_map_to_json(ExperienceMap(ExperienceMapParams{})).at("objects").empty());
}

TEST(SemanticMapPng, ObjectsAreDrawnInTheirLabelColour) {
  test::TempDir dir;
  const ExperienceMap map = map_with_objects();
  write_experience_map_png(map.experiences(), map.links(), dir.str("plain.png"));
  write_experience_map_png(map.experiences(), map.links(), dir.str("objects.png"), 800,
                           plotted_objects(map));
  const cv::Mat plain = cv::imread(dir.str("plain.png"));
  const cv::Mat with = cv::imread(dir.str("objects.png"));
  ASSERT_FALSE(plain.empty());
  ASSERT_FALSE(with.empty());
  // The first label's colour (BGR 0,160,0) appears only with objects: the chair's square and
  // its legend entry.
  cv::Mat green_plain, green_with;
  cv::inRange(plain, cv::Scalar(0, 150, 0), cv::Scalar(20, 170, 20), green_plain);
  cv::inRange(with, cv::Scalar(0, 150, 0), cv::Scalar(20, 170, 20), green_with);
  EXPECT_EQ(cv::countNonZero(green_plain), 0);
  EXPECT_GT(cv::countNonZero(green_with), 30);
  EXPECT_EQ(plotted_objects(map).size(), 2u);
  EXPECT_EQ(plotted_objects(map)[1].label, "person");
}

}  // namespace
}  // namespace ratslam
