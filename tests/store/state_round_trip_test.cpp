// Each component's state() / restore(): a restored copy continues exactly as the original
// (compared bit for bit), and a malformed state is rejected naming the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "frontends/gsom_view_cells.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "frontends/semantic_view_cells.hpp"
#include "slam/experience_action_selector.hpp"
#include "slam/experience_map.hpp"
#include "slam/pose_cell_network.hpp"
#include "slam/system.hpp"
#include "slam/view_cells.hpp"
#include "slam/visual_odometry.hpp"
#include "store/store_test_support.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

using test::load_route;
using test::RouteFrame;
using test::TempDir;

// Boxes that depend on the place along a lap of the small route (frame % 40), as a detector
// sees the same objects at the same places: a door early in the lap, a tree later, a bin now
// and then (a rare label until it has been seen often enough).
class LapBoxes final : public detection::ObjectDetector {
 public:
  std::vector<detection::Detection> detect(const cv::Mat&, std::size_t frame) override {
    const std::size_t place = frame % 40;
    std::vector<detection::Detection> boxes;
    if (place < 15) boxes.push_back({"door", 30, 15, 10, 20, 0.9});
    if (place >= 10 && place < 30) boxes.push_back({"tree", 120, 45, 16, 20, 0.7});
    if (place % 9 == 0) boxes.push_back({"bin", 100, 20, 8, 8, 0.5});
    return boxes;
  }
  std::string name() const override { return "lap-boxes"; }
};

// Runs `split` frames on one system, restores its state into a fresh one and runs the rest on
// both the original and the copy: every frame and the final state must agree exactly.
void expect_restore_continues_exactly(const std::vector<RouteFrame>& frames, std::size_t split,
                                      const std::function<std::unique_ptr<ViewCells>()>& make_cells,
                                      const SystemConfig& config = preset_config("demo")) {
  RatSlamSystem original(config, make_cells());
  for (std::size_t i = 0; i < split; ++i)
    original.step(frames[i].image, ChannelOrder::kBGR, frames[i].motion);
  RatSlamSystem copy(config, make_cells());
  copy.restore(original.state());
  test::expect_same_states(copy.state(), original.state());
  for (std::size_t i = split; i < frames.size(); ++i) {
    const FrameResult a = original.step(frames[i].image, ChannelOrder::kBGR, frames[i].motion);
    const FrameResult b = copy.step(frames[i].image, ChannelOrder::kBGR, frames[i].motion);
    test::expect_same_frames(a, b);
  }
  test::expect_same_states(copy.state(), original.state());
}

class SystemRestore : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("ratslam_state");
    frames_ =
        new std::vector<RouteFrame>(load_route(test::small_route_params(), dir_->str("route")));
  }
  static void TearDownTestSuite() {
    delete frames_;
    delete dir_;
  }
  static TempDir* dir_;
  static std::vector<RouteFrame>* frames_;
};
TempDir* SystemRestore::dir_ = nullptr;
std::vector<RouteFrame>* SystemRestore::frames_ = nullptr;

TEST_F(SystemRestore, TemplateFrontEndContinuesExactly) {
  const SystemConfig config = preset_config("demo");
  // Split in the second lap, so the copy must reproduce recognitions and loop closures too.
  for (std::size_t split : {1u, 23u, 57u}) {
    SCOPED_TRACE("split " + std::to_string(split));
    expect_restore_continues_exactly(
        *frames_, split, [&] { return std::make_unique<TemplateViewCells>(config.view); });
  }
}

// The map back ends keep nothing the state lacks: Ceres rebuilds its problem from the restored
// graph and warm-starts from the restored poses; bounded relaxation keeps no counter.
TEST_F(SystemRestore, CeresMapSolverAndBoundedRelaxationContinueExactly) {
  SystemConfig ceres = preset_config("demo");
  ceres.experience_map.map_solver = "ceres";
  SystemConfig bounded = preset_config("demo");
  bounded.experience_map.exp_bounded_loops = 30;
  for (const SystemConfig& config : {ceres, bounded})
    for (std::size_t split : {23u, 57u}) {
      SCOPED_TRACE("split " + std::to_string(split) + ", " + config.experience_map.map_solver);
      expect_restore_continues_exactly(
          *frames_, split, [&] { return std::make_unique<TemplateViewCells>(config.view); },
          config);
    }
}

TEST_F(SystemRestore, TheRouteClosesLoopsSoTheTestSeesThem) {
  RatSlamSystem system(preset_config("demo"));
  std::size_t recognised = 0, closures = 0;
  for (const RouteFrame& f : *frames_) {
    const FrameResult r = system.step(f.image, ChannelOrder::kBGR, f.motion);
    recognised += !r.view.is_new;
    closures += r.action.type == ExperienceActionType::kCreateEdge;
  }
  EXPECT_GT(recognised, 10u);
  EXPECT_GT(closures, 0u);
}

TEST_F(SystemRestore, HsiFrontEndContinuesExactly) {
  const SystemConfig config = preset_config("demo");
  expect_restore_continues_exactly(*frames_, 50, [&] {
    return std::make_unique<frontends::PreprocessedViewCells>(
        frontends::hsi_preprocessor(config.hsi), config.view);
  });
}

TEST_F(SystemRestore, GsomFrontEndContinuesExactly) {
  // Gist is the slow part: 25 frames (a new neuron, then adaptations) are enough here.
  const std::vector<RouteFrame> first(frames_->begin(), frames_->begin() + 25);
  expect_restore_continues_exactly(first, 15,
                                   [] { return std::make_unique<frontends::GsomViewCells>(); });
}

TEST_F(SystemRestore, SemanticFrontEndContinuesExactly) {
  const SystemConfig config = preset_config("demo");
  auto make_cells = [&] {
    return std::make_unique<frontends::SemanticViewCells>(config.view, frontends::SemanticParams{},
                                                          std::make_shared<LapBoxes>());
  };
  // The route must exercise what is restored: recognitions (semantic and SAD), objects.
  RatSlamSystem whole(config, make_cells());
  std::size_t recognised = 0;
  for (const RouteFrame& f : *frames_)
    recognised += !whole.step(f.image, ChannelOrder::kBGR, f.motion).view.is_new;
  EXPECT_GT(recognised, 10u);
  EXPECT_GT(whole.experience_map().objects().size(), 40u);
  // Split in the first lap (labels still rare) and in the second (loop closures).
  for (std::size_t split : {12u, 57u}) {
    SCOPED_TRACE("split " + std::to_string(split));
    expect_restore_continues_exactly(*frames_, split, make_cells);
  }
}

TEST_F(SystemRestore, PartsThatDisagreeAreRejected) {
  const SystemConfig config = preset_config("demo");
  RatSlamSystem system(config);
  for (std::size_t i = 0; i < 30; ++i)
    system.step((*frames_)[i].image, ChannelOrder::kBGR, (*frames_)[i].motion);
  SystemState state = system.state();
  ASSERT_GT(state.view_cells.records.size(), 1u);
  ASSERT_GT(state.map.experiences.size(), 1u);

  SystemState fewer_views = state;
  fewer_views.view_cells.records.pop_back();
  RatSlamSystem fresh(config);
  EXPECT_ERROR_MENTIONING(std::invalid_argument, fresh.restore(fewer_views), "pose-cell records");

  SystemState fewer_selector = state;
  fewer_selector.selector.experiences.pop_back();
  EXPECT_ERROR_MENTIONING(std::invalid_argument, fresh.restore(fewer_selector), "selector records");

  SystemState bad_view = state;
  bad_view.map.experiences[1].view_id = 9999;
  EXPECT_ERROR_MENTIONING(std::invalid_argument, fresh.restore(bad_view), {"experience 1", "9999"});

  SystemState wrong_kind = state;
  wrong_kind.view_cells.kind = "gsom";
  EXPECT_ERROR_MENTIONING(std::invalid_argument, fresh.restore(wrong_kind), "gsom");
}

TEST(PoseCellState, RestoredNetworkContinuesExactly) {
  PoseCellParams params;
  PoseCellNetwork a(params);
  for (int i = 0; i < 15; ++i) {
    a.on_view(i, true, 0.0);
    a.on_odometry(0.4, 0.05, 0.1 * (i + 1));
  }
  a.on_view(2, false, 0.0);  // an older view: injects and raises its decay
  PoseCellNetwork b(params);
  b.restore(a.state());
  for (int i = 0; i < 5; ++i) {
    a.on_view(3, false, 0.1);
    b.on_view(3, false, 0.1);
    a.on_odometry(0.3, -0.02, 0.1);
    b.on_odometry(0.3, -0.02, 0.1);
  }
  EXPECT_EQ(a.activity(), b.activity());
  EXPECT_EQ(a.best().x, b.best().x);
  EXPECT_EQ(a.best().th, b.best().th);
  EXPECT_EQ(a.view_delta_th_cells(), b.view_delta_th_cells());
}

TEST(PoseCellState, MalformedStateIsRejectedAndLeavesTheNetwork) {
  PoseCellNetwork net{PoseCellParams{}};
  const std::vector<double> before = net.activity();
  PoseCellState small = net.state();
  small.activity.resize(10);
  EXPECT_ERROR_MENTIONING(std::invalid_argument, net.restore(small), {"10 cells"});
  PoseCellState nan = net.state();
  nan.activity[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_ERROR_MENTIONING(std::invalid_argument, net.restore(nan), "non-finite");
  PoseCellState current = net.state();
  current.current_view = 3;
  EXPECT_ERROR_MENTIONING(std::invalid_argument, net.restore(current), "current view 3");
  EXPECT_EQ(net.activity(), before);
}

TEST(SelectorState, RestoredSelectorDecidesExactlyAsTheOriginal) {
  PoseCellParams params;
  ExperienceActionSelector a(params);
  const int views[] = {0, 1, 2, 0, 3, 1, 1, 4, 2};
  for (int i = 0; i < 9; ++i) a.select({1.0 + i, 2.0, 3.0}, views[i], 0.0);
  ExperienceActionSelector b(params);
  b.restore(a.state());
  EXPECT_EQ(b.current_experience(), a.current_experience());
  EXPECT_EQ(b.size(), a.size());
  const PoseCellPose probes[] = {{1.0, 2.0, 3.0}, {2.2, 2.0, 3.0}, {7.0, 2.0, 3.0}, {20, 20, 20}};
  const int probe_views[] = {0, 1, 2, 5};
  for (int i = 0; i < 4; ++i) {
    const ExperienceAction x = a.select(probes[i], probe_views[i], 0.0);
    const ExperienceAction y = b.select(probes[i], probe_views[i], 0.0);
    EXPECT_EQ(x.type, y.type);
    EXPECT_EQ(x.dest_id, y.dest_id);
  }
  double d = 0.0;
  EXPECT_EQ(a.nearest_experience({1.0, 2.0, 3.0}, 0, 0.0, &d), 0);  // experience 0, view 0
  EXPECT_EQ(d, 0.0);
  EXPECT_EQ(a.nearest_experience({1.0, 2.0, 3.0}, 99, 0.0, nullptr), -1);
}

TEST(SelectorState, MalformedStateIsRejected) {
  ExperienceActionSelector s{PoseCellParams{}};
  ExperienceSelectorState state;
  state.experiences.push_back({{1, 2, 3}, -1});
  EXPECT_ERROR_MENTIONING(std::invalid_argument, s.restore(state), "experience 0");
  state.experiences[0].view_id = 0;
  state.current = 4;
  EXPECT_ERROR_MENTIONING(std::invalid_argument, s.restore(state), "current experience 4");
}

TEST(ExperienceMapState, RestoredMapRelaxesAndLinksExactlyAsTheOriginal) {
  ExperienceMapParams params;
  ExperienceMap a(params);
  for (int i = 0; i < 6; ++i) {
    a.on_odometry(1.0, 0.3, 1.0);
    a.apply({ExperienceActionType::kCreateNode, a.current_id(), -1, 0.0}, i);
  }
  a.on_odometry(0.5, 0.1, 1.0);
  a.add_object({2, "chair", 0.9, 7, 0.3, true, 2.0, 0.5});
  ExperienceMap b(params);
  b.restore(a.state());
  // A loop closure back to experience 0 relaxes every node; both must move identically.
  const ExperienceAction close{ExperienceActionType::kCreateEdge, a.current_id(), 0, 0.2};
  a.apply(close, 0);
  b.apply(close, 0);
  test::expect_same_experience_maps(a.state(), b.state());
  EXPECT_EQ(a.robot_x(), b.robot_x());
}

TEST(ExperienceMapState, MalformedStateIsRejectedAndLeavesTheMap) {
  ExperienceMap map{ExperienceMapParams{}};
  map.apply({ExperienceActionType::kCreateNode, -1, -1, 0.0}, 0);
  ExperienceMapState state = map.state();
  state.links.push_back({0, 5, 1.0, 0.0, 0.0, 1.0});
  EXPECT_ERROR_MENTIONING(std::invalid_argument, map.restore(state), {"link 0", "0 -> 5"});
  state = map.state();
  state.experiences[0].id = 3;
  EXPECT_ERROR_MENTIONING(std::invalid_argument, map.restore(state), "has id 3");
  state = map.state();
  state.objects.push_back({4, "cup", 0.5, 0, 0.0, false, 0.0, 0.0});
  EXPECT_ERROR_MENTIONING(std::invalid_argument, map.restore(state), {"cup", "4"});
  EXPECT_EQ(map.experiences().size(), 1u);
  EXPECT_TRUE(map.objects().empty());
}

TEST(VisualOdometryState, RestoredOdometryGivesTheSameNextMotion) {
  VisualOdometryParams params;
  std::mt19937 rng(3);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 4; ++i) {
    cv::Mat m(60, 160, CV_8UC3);
    cv::randu(m, 0, 255);
    images.push_back(m);
  }
  VisualOdometry a(params);
  a.process(images[0]);
  a.process(images[1]);
  VisualOdometry b(params);
  b.restore(a.state());
  for (int i = 2; i < 4; ++i) {
    const Motion x = a.process(images[i]);
    const Motion y = b.process(images[i]);
    EXPECT_EQ(x.vtrans, y.vtrans);
    EXPECT_EQ(x.vrot, y.vrot);
    EXPECT_EQ(x.dt, y.dt);
  }
  VisualOdometryState bad = a.state();
  bad.previous_rot.pop_back();
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad), "profile");
  // A fresh state restores a fresh odometry: the next frame is a first frame again.
  VisualOdometry c(params);
  c.process(images[0]);
  c.restore(VisualOdometryState{});
  EXPECT_EQ(c.process(images[1]).dt, 0.0);
}

TEST(ViewCellsState, TemplatesRestoreToTheSameMatches) {
  ViewTemplateParams params;
  params.template_x_size = 20;
  params.template_y_size = 5;
  params.vt_shift_match = 2;
  TemplateViewCells a(params);
  std::vector<cv::Mat> images;
  for (int i = 0; i < 6; ++i) {
    cv::Mat m(50, 100, CV_8UC1);
    cv::randu(m, 0, 255);
    images.push_back(m);
    a.process(m, ChannelOrder::kBGR);
  }
  TemplateViewCells b(params);
  b.restore(a.state());
  EXPECT_EQ(b.size(), a.size());
  EXPECT_EQ(b.state().records, a.state().records);
  EXPECT_EQ(a.state(4).records.size(), 2u);
  for (const cv::Mat& m : images) {
    const ViewMatch x = a.recognise(m, ChannelOrder::kBGR);
    const ViewMatch y = b.recognise(m, ChannelOrder::kBGR);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.error, y.error);
    EXPECT_FALSE(x.is_new);
  }
  // recognise never learns: an unseen image is not recognised and adds nothing.
  cv::Mat unseen(50, 100, CV_8UC1);
  cv::randu(unseen, 0, 255);
  EXPECT_EQ(b.recognise(unseen, ChannelOrder::kBGR).id, -1);
  EXPECT_EQ(b.size(), a.size());

  ViewCellsState bad = a.state();
  bad.records[2].pop_back();
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad), {"99 bytes", "100"});
  EXPECT_EQ(b.size(), 0u);  // a failed restore holds no cells
}

TEST(ViewCellsState, GsomNeuronsRestoreExactly) {
  frontends::GsomParams params;
  frontends::GsomViewCells a(params);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto descriptor = [&]() {
    std::vector<float> v(params.gist.dimension());
    for (float& x : v) x = u(rng);
    frontends::normalise_l2(v);
    return v;
  };
  std::vector<std::vector<float>> inputs;
  for (int i = 0; i < 12; ++i) inputs.push_back(descriptor());
  for (int i = 0; i < 12; ++i) a.process_descriptor(inputs[i % 7]);  // repeats adapt winners
  frontends::GsomViewCells b(params);
  b.restore(a.state());
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(b.weights(i), a.weights(i));
    EXPECT_EQ(b.neighbours(i), a.neighbours(i));
    EXPECT_EQ(b.activation_count(i), a.activation_count(i));
    EXPECT_EQ(b.grown_near(i), a.grown_near(i));
  }
  for (int i = 0; i < 5; ++i) {
    const std::vector<float> v = descriptor();
    const ViewMatch x = a.process_descriptor(v);
    const ViewMatch y = b.process_descriptor(v);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.is_new, y.is_new);
  }
  ViewCellsState bad = a.state();
  bad.records[0].resize(bad.records[0].size() - 4);
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad), {"neuron 0", "weight bytes"});
  bad = a.state();
  bad.records[1].resize(10);
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad), "truncated");
}

TEST(ViewCellsState, SemanticTemplatesLabelsAndTotalsRestoreExactly) {
  ViewTemplateParams params;
  params.template_x_size = 20;
  params.template_y_size = 5;
  params.vt_shift_match = 2;
  frontends::SemanticParams semantic;
  semantic.recent_templates_excluded = 2;
  semantic.min_label_count = 2;
  auto detector = std::make_shared<LapBoxes>();
  std::vector<cv::Mat> images;
  for (int i = 0; i < 8; ++i) {
    cv::Mat m(50, 100, CV_8UC3);
    cv::randu(m, 0, 255);
    images.push_back(m);
  }
  frontends::SemanticViewCells a(params, semantic, detector);
  std::size_t seen_again = 0;
  for (int i = 0; i < 14; ++i) seen_again += !a.process(images[i % 8], ChannelOrder::kBGR).is_new;
  ASSERT_GT(seen_again, 0u);  // some repeats were recognised, so decisions used the labels
  ASSERT_EQ(a.vocabulary().size(), 3u);

  frontends::SemanticViewCells b(params, semantic, detector);
  b.restore(a.state());
  ASSERT_EQ(b.size(), a.size());
  EXPECT_EQ(b.state().records, a.state().records);
  EXPECT_EQ(b.state().annotations, a.state().annotations);
  EXPECT_EQ(b.state().front_end, a.state().front_end);
  EXPECT_EQ(b.vocabulary().names(), a.vocabulary().names());
  for (std::size_t t = 0; t < a.size(); ++t)
    EXPECT_EQ(b.descriptor(static_cast<int>(t)).counts, a.descriptor(static_cast<int>(t)).counts);
  const ViewCellsState tail = a.state(a.size() - 2);
  EXPECT_EQ(tail.records.size(), 2u);
  EXPECT_EQ(tail.annotations.size(), 2u);
  EXPECT_EQ(tail.front_end, a.state().front_end);  // always whole

  // Both continue exactly alike: the detector's frame numbers, the recent-template exclusion,
  // the label weights from the totals and the SAD scan all came back.
  for (int i = 0; i < 10; ++i) {
    const cv::Mat& m = images[(3 * i) % 8];
    const ViewMatch x = a.process(m, ChannelOrder::kBGR);
    const ViewMatch y = b.process(m, ChannelOrder::kBGR);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.is_new, y.is_new);
    EXPECT_EQ(x.error, y.error);
    EXPECT_EQ(x.relative_rad, y.relative_rad);
    EXPECT_EQ(a.last_semantic_errors(), b.last_semantic_errors());
  }
  EXPECT_EQ(b.state().front_end, a.state().front_end);
  EXPECT_EQ(b.state().annotations, a.state().annotations);

  const ViewCellsState good = a.state();
  ViewCellsState bad = good;
  bad.kind = "templates";
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad), "templates");
  EXPECT_EQ(b.size(), 0u);  // a failed restore holds no templates
  bad = good;
  bad.records[2].pop_back();
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad), {"template 2", "99 bytes"});
  bad = good;
  bad.annotations.pop_back();
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad), "label descriptors for");
  bad = good;
  bad.annotations[1].pop_back();
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad),
                          {"label descriptor of template 1", "truncated"});
  bad = good;
  bad.front_end.resize(12);
  EXPECT_ERROR_MENTIONING(std::invalid_argument, b.restore(bad), "front-end record");
  EXPECT_EQ(b.size(), 0u);
  b.restore(good);
  EXPECT_EQ(b.size(), a.size());
}

}  // namespace
}  // namespace ratslam
