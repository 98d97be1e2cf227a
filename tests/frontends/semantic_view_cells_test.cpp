// Eq. 4, the coarse exclusion and the recent-template rule of the semantic view cells, on
// hand-made templates and label sets; equivalence with the raw SAD view cells when no frame has
// labels; and the objects a system run attaches to the map, from depth and from bearing.
#include "frontends/semantic_view_cells.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/parameter_check.hpp"
#include "config/ini_config.hpp"
#include "slam/system.hpp"

namespace ratslam::frontends {
namespace {

using detection::Detection;

ViewTemplateParams small_view(double threshold = 0.1) {
  ViewTemplateParams p;
  p.template_x_size = 8;
  p.template_y_size = 4;
  p.vt_shift_match = 0;
  p.vt_step_match = 1;
  p.vt_match_threshold = threshold;
  return p;
}

ViewTemplate flat(double value) {
  ViewTemplate t;
  t.pixels.assign(32, value);
  t.mean = value;
  return t;
}

const cv::Size kImage(100, 80);
Detection box(const char* label, double x, double y) { return {label, x, y, 10, 10, 1.0}; }
// person top-left, car bottom-right / top-right
const std::vector<Detection> kT0{box("person", 10, 10), box("car", 90, 70)};
const std::vector<Detection> kQuery{box("person", 10, 10), box("car", 90, 10)};

SemanticParams params_for_test() {
  SemanticParams p;
  p.recent_templates_excluded = 0;
  p.min_label_count = 1;
  return p;
}

// Stores T0 (0.50, labels kT0) and T1 (0.56, labels kQuery) as new templates.
void store_two(SemanticViewCells& cells) {
  ASSERT_TRUE(cells.process_template(flat(0.50), kT0, kImage).is_new);
  // 0.56 vs 0.50 on 8 bits: |143 - 128| / 255 = 0.0588 < 0.1, so T1 would match T0 by SAD alone;
  // the differing car quadrant (Vt_s = 2) keeps it new.
  const ViewMatch m = cells.process_template(flat(0.56), kQuery, kImage);
  ASSERT_TRUE(m.is_new);
  ASSERT_EQ(m.id, 1);
}

TEST(SemanticViewCells, Eq4SemanticAgreementOutweighsALowerSad) {
  SemanticViewCells cells(small_view(), params_for_test(), nullptr);
  store_two(cells);
  // Query 0.52 -> 133: SAD 5/255 to T0 (128), 10/255 to T1 (143). Label totals person 3, car 3:
  // weights 0.5, 0.5; Vt_s(q, T0) = 0 (lu) + 1 (ru) + 1 (rd) = 2, Vt_s(q, T1) = 0.
  const ViewMatch m = cells.process_template(flat(0.52), kQuery, kImage);
  EXPECT_FALSE(m.is_new);
  EXPECT_EQ(m.id, 1);
  // error = Vt_err / beta = (0.9 * 0 + 0.09 * 10/255) / 0.09
  EXPECT_NEAR(m.error, 10.0 / 255.0, 1e-12);
  EXPECT_NEAR(cells.last_semantic_errors()[0], 2.0, 1e-12);
  EXPECT_NEAR(cells.last_semantic_errors()[1], 0.0, 1e-12);
}

TEST(SemanticViewCells, AlphaZeroIsPureSad) {
  SemanticParams p = params_for_test();
  p.alpha = 0.0;
  p.coarse_threshold = 4.0;
  SemanticViewCells cells(small_view(), p, nullptr);
  ASSERT_TRUE(cells.process_template(flat(0.50), kT0, kImage).is_new);
  // Without the semantic term 0.56 matches T0 (SAD 15/255 = 0.0588 <= 0.1).
  const ViewMatch m = cells.process_template(flat(0.56), kQuery, kImage);
  EXPECT_FALSE(m.is_new);
  EXPECT_EQ(m.id, 0);
  EXPECT_NEAR(m.error, 15.0 / 255.0, 1e-12);
}

TEST(SemanticViewCells, CoarseMatchingExcludesSemanticallyDissimilarTemplates) {
  SemanticParams p = params_for_test();
  p.alpha = 0.0;  // the fused error alone would pick T0 (lower SAD)
  p.coarse_threshold = 0.5;
  SemanticViewCells cells(small_view(), p, nullptr);
  ASSERT_TRUE(cells.process_template(flat(0.50), kT0, kImage).is_new);
  ASSERT_TRUE(cells.process_template(flat(0.56), kQuery, kImage).is_new);  // T0 excluded
  const ViewMatch m = cells.process_template(flat(0.52), kQuery, kImage);
  EXPECT_EQ(m.id, 1);  // T0 (Vt_s = 2 > 0.5) is not a candidate
  EXPECT_FALSE(m.is_new);
}

TEST(SemanticViewCells, NeverMatchesTheMostRecentTemplates) {
  SemanticParams p = params_for_test();
  p.recent_templates_excluded = 1;
  SemanticViewCells cells(small_view(), p, nullptr);
  ASSERT_TRUE(cells.process_template(flat(0.50), {}, kImage).is_new);
  // An identical frame right after: T0 is the most recent, so not eligible.
  const ViewMatch second = cells.process_template(flat(0.50), {}, kImage);
  EXPECT_TRUE(second.is_new);
  EXPECT_EQ(second.id, 1);
  // Now T0 is old enough and T1 is the excluded one.
  const ViewMatch third = cells.process_template(flat(0.50), {}, kImage);
  EXPECT_FALSE(third.is_new);
  EXPECT_EQ(third.id, 0);
  EXPECT_DOUBLE_EQ(third.error, 0.0);
}

TEST(SemanticViewCells, WithoutLabelsDecidesExactlyAsTheRawSadViewCells) {
  ViewTemplateParams view = small_view(0.06);
  view.vt_shift_match = 2;
  view.template_x_size = 8;
  SemanticParams p;
  p.recent_templates_excluded = 0;
  SemanticViewCells semantic(view, p, nullptr);
  TemplateViewCells raw(view);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ViewTemplate> places;
  for (int i = 0; i < 6; ++i) {
    ViewTemplate t;
    for (int k = 0; k < 32; ++k) t.pixels.push_back(u(rng));
    places.push_back(t);
  }
  std::uniform_int_distribution<int> pick(0, 5);
  std::normal_distribution<double> noise(0.0, 0.03);
  int matched = 0;
  for (int f = 0; f < 60; ++f) {
    ViewTemplate t = places[pick(rng)];
    double sum = 0;
    for (double& v : t.pixels) sum += v = std::clamp(v + noise(rng), 0.0, 1.0);
    t.mean = sum / 32;
    const ViewMatch a = semantic.process_template(t, {}, kImage);
    const ViewMatch b = raw.process_template(t);
    ASSERT_EQ(a.id, b.id) << "frame " << f;
    ASSERT_EQ(a.is_new, b.is_new) << "frame " << f;
    if (!a.is_new) {
      ++matched;
      EXPECT_NEAR(a.error, b.error, 1e-12);
    }
  }
  EXPECT_GT(matched, 10);  // the sequence exercises matching, not only creation
}

TEST(SemanticParams, ValidateNamesTheField) {
  SemanticParams p;
  p.beta = 0;
  try {
    p.validate();
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("semantic_beta"), std::string::npos);
  }
  p = {};
  p.coarse_threshold = 5;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.placement.horizontal_fov_deg = 180;
  EXPECT_THROW(p.validate(), ParameterError);
}

// A detector that sees one box at a fixed place in every frame.
class OneBox final : public detection::ObjectDetector {
 public:
  std::vector<Detection> detect(const cv::Mat&, std::size_t) override {
    return {{"chair", 150, 50, 20, 20, 0.8}};
  }
  std::string name() const override { return "one-box"; }
};

// 200x100 frames, horizontal field of view 90 deg: f = 100 px, principal point x = 100.
// The chair box spans columns [140, 160); its depth is 2 m, the background 5 m.
class SemanticMap : public ::testing::Test {
 protected:
  SemanticParams params() const {
    SemanticParams p;
    p.placement.horizontal_fov_deg = 90.0;
    return p;
  }
  static cv::Mat depth_image() {
    cv::Mat d(100, 200, CV_16U, cv::Scalar(5000));
    d(cv::Rect(140, 40, 20, 20)).setTo(cv::Scalar(2000));
    return d;
  }
  static cv::Mat frame() { return cv::Mat(100, 200, CV_8UC3, cv::Scalar(90, 120, 150)); }
  static ViewTemplateParams view() {
    ViewTemplateParams v;
    v.template_x_size = 20;
    v.template_y_size = 10;
    v.vt_shift_match = 2;
    v.vt_match_threshold = 0.05;
    return v;
  }
};

TEST_F(SemanticMap, ObjectsFromDepthAreCentroidRangeAndExtent) {
  auto cells =
      std::make_unique<SemanticViewCells>(view(), params(), std::make_shared<OneBox>(), nullptr,
                                          [](std::size_t) { return depth_image(); });
  RatSlamSystem system(preset_config("demo"), std::move(cells));
  Motion still;
  system.step(frame(), ChannelOrder::kBGR, still);
  const ExperienceMap& map = system.experience_map();
  ASSERT_EQ(map.objects().size(), 1u);
  const MapObject& o = map.objects()[0];
  EXPECT_EQ(o.label, "chair");
  EXPECT_EQ(o.experience_id, 0);
  EXPECT_EQ(o.frame, 0u);
  EXPECT_DOUBLE_EQ(o.score, 0.8);
  ASSERT_TRUE(o.has_range);
  // Points x = (u + 0.5 - 100) * 2 / 100 for u = 140..159: centroid 1.0 m right, 2 m ahead.
  EXPECT_NEAR(o.range_m, std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(o.bearing_rad, std::atan2(-1.0, 2.0), 1e-9);
  EXPECT_NEAR(o.extent_m, (159.5 - 140.5) * 0.02, 1e-9);
  // In the map: 2 m ahead of and 1 m to the right of experience 0.
  const Experience& e = map.experiences().at(0);
  const MapObjectPlacement at = map.place(o);
  EXPECT_TRUE(at.has_range);
  EXPECT_NEAR(at.x, e.x + 2.0 * std::cos(e.th) + 1.0 * std::sin(e.th), 1e-9);
  EXPECT_NEAR(at.y, e.y + 2.0 * std::sin(e.th) - 1.0 * std::cos(e.th), 1e-9);
  // A second frame adds a second sighting.
  system.step(frame(), ChannelOrder::kBGR, still);
  EXPECT_EQ(map.objects().size(), 2u);
  EXPECT_EQ(map.objects()[1].frame, 1u);
}

TEST_F(SemanticMap, WithoutDepthObjectsAreBearings) {
  auto cells =
      std::make_unique<SemanticViewCells>(view(), params(), std::make_shared<OneBox>(), nullptr);
  RatSlamSystem system(preset_config("demo"), std::move(cells));
  system.step(frame(), ChannelOrder::kBGR, Motion{});
  const ExperienceMap& map = system.experience_map();
  ASSERT_EQ(map.objects().size(), 1u);
  const MapObject& o = map.objects()[0];
  EXPECT_FALSE(o.has_range);
  EXPECT_DOUBLE_EQ(o.range_m, 0.0);
  EXPECT_NEAR(o.bearing_rad, std::atan((100.0 - 150.0) / 100.0), 1e-12);  // atan(-0.5)
  const Experience& e = map.experiences().at(0);
  const MapObjectPlacement at = map.place(o);
  EXPECT_FALSE(at.has_range);
  EXPECT_NEAR(at.x, e.x, 1e-12);  // a ray from the experience
  EXPECT_NEAR(at.th, wrap_pi(e.th + std::atan(-0.5)), 1e-12);
}

TEST_F(SemanticMap, BoxWithoutValidDepthFallsBackToABearing) {
  const Detection chair{"chair", 150, 50, 20, 20, 0.8};
  const MapObject o = place_from_depth(
      chair, cv::Size(200, 100), cv::Mat(100, 200, CV_16U, cv::Scalar(0)), params().placement);
  EXPECT_FALSE(o.has_range);
  EXPECT_NEAR(o.bearing_rad, std::atan(-0.5), 1e-12);
  // A half-resolution depth image: the box is scaled to it; same centroid direction.
  cv::Mat half(50, 100, CV_32F, cv::Scalar(5.0f));
  half(cv::Rect(70, 20, 10, 10)).setTo(cv::Scalar(2.0f));
  const MapObject h = place_from_depth(chair, cv::Size(200, 100), half, params().placement);
  ASSERT_TRUE(h.has_range);
  EXPECT_NEAR(h.bearing_rad, std::atan2(-1.0, 2.0), 1e-9);
}

// Localise: recognise() matches every stored template (the recent-template rule does not
// apply to a saved map) and never learns.
TEST_F(SemanticMap, RecogniseMatchesWithoutLearning) {
  SemanticParams p = params();
  p.recent_templates_excluded = 5;
  SemanticViewCells cells(view(), p, std::make_shared<OneBox>(), nullptr);
  const ViewMatch first = cells.process(frame(), ChannelOrder::kBGR);
  ASSERT_TRUE(first.is_new);
  // process() would not match the only (most recent) template; recognise() does.
  const ViewMatch seen = cells.recognise(frame(), ChannelOrder::kBGR);
  EXPECT_EQ(seen.id, 0);
  EXPECT_FALSE(seen.is_new);
  EXPECT_EQ(cells.size(), 1u);
  const cv::Mat other(100, 200, CV_8UC3, cv::Scalar(250, 250, 250));  // grey 250 vs 125
  const ViewMatch unseen = cells.recognise(other, ChannelOrder::kBGR);
  EXPECT_EQ(unseen.id, -1);
  EXPECT_FALSE(unseen.is_new);
  EXPECT_EQ(cells.size(), 1u);
  // recognise learned nothing: the state still holds one template (learned from one frame).
  const ViewCellsState state = cells.state();
  EXPECT_EQ(state.records.size(), 1u);
  EXPECT_EQ(state.front_end.at(0), 1u);
}

}  // namespace
}  // namespace ratslam::frontends
