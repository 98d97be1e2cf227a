// LiveViewSink without a window: what it hands its display for the frames of the demo route.
#include "live_view/live_view_sink.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "common/parameter_check.hpp"
#include "config/ini_config.hpp"
#include "io/frame_source.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam::live_view {
namespace {

// Keeps every picture; `open` says whether the user has closed it.
class RecordingDisplay final : public LiveViewDisplay {
 public:
  explicit RecordingDisplay(std::vector<cv::Mat>& pictures, bool open = true)
      : pictures_(pictures), open_(open) {}
  void show(const cv::Mat& picture) override { pictures_.push_back(picture.clone()); }
  bool is_open() const override { return open_; }

 private:
  std::vector<cv::Mat>& pictures_;
  bool open_;
};

// The first `frames` frames of the demo route (one short lap), read once for all tests.
const std::vector<cv::Mat>& demo_frames() {
  static const std::vector<cv::Mat> frames = [] {
    test::TempDir dir("live_view_sink");
    DemoRouteParams p;
    p.laps = 1;
    p.frames_per_lap = 12;
    const DemoRoute route = generate_demo_route(p, dir.str());
    std::vector<cv::Mat> images;
    for (const std::string& path : list_image_folder(route.image_dir))
      images.push_back(read_image(path));
    return images;
  }();
  return frames;
}

// Steps the system over `images` and hands each frame to the sink; returns the last scene.
LiveViewScene run(RatSlamSystem& system, LiveViewSink& sink, const std::vector<cv::Mat>& images) {
  LiveViewScene last;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const Frame frame{images[i], i, "frame", 0};
    const Motion motion{1.0, 0.1, i == 0 ? 0.0 : 0.1};
    const FrameResult result = system.step(frame.image, ChannelOrder::kBGR, motion);
    const FrameEvent event{frame, motion, system, &result, nullptr};
    sink.add(event);
    last = scene_of(event);
  }
  return last;
}

TEST(LiveViewSink, ShowsEveryFrameWithoutAnInterval) {
  std::vector<cv::Mat> pictures;
  LiveViewSink sink(std::make_unique<RecordingDisplay>(pictures), {0.0});
  RatSlamSystem system(preset_config("demo"));
  const LiveViewScene last = run(system, sink, demo_frames());
  ASSERT_EQ(pictures.size(), demo_frames().size());
  EXPECT_EQ(sink.pictures(), pictures.size());
  EXPECT_EQ(cv::norm(pictures.back(), render_live_view(last), cv::NORM_INF), 0.0);
  // The scene is the system after the last frame.
  EXPECT_EQ(last.frame_index, demo_frames().size() - 1);
  EXPECT_EQ(last.experiences.size(), system.experience_map().experiences().size());
  EXPECT_EQ(last.links.size(), system.experience_map().links().size());
  EXPECT_EQ(last.current_experience, system.experience_map().current_id());
  EXPECT_EQ(last.activity, system.pose_cells().activity());
  EXPECT_EQ(last.dim_xy, system.config().pose_cells.pc_dim_xy);
  EXPECT_EQ(last.dim_th, system.config().pose_cells.pc_dim_th);
  EXPECT_EQ(cv::norm(last.frame, demo_frames().back(), cv::NORM_INF), 0.0);
}

TEST(LiveViewSink, SceneHoldsTheFramesTemplateAndTheMatchedOne) {
  std::vector<cv::Mat> pictures;
  LiveViewSink sink(std::make_unique<RecordingDisplay>(pictures), {0.0});
  RatSlamSystem system(preset_config("demo"));
  // The same frame twice: the first makes view cell 0, the second matches it.
  const std::vector<cv::Mat> twice = {demo_frames()[0], demo_frames()[0]};
  const LiveViewScene first = run(system, sink, {twice[0]});
  EXPECT_EQ(first.view_id, 0);
  EXPECT_TRUE(first.view_is_new);
  const ViewCellsState cells = system.view_cells().state();
  ASSERT_EQ(cells.records.size(), 1u);
  const cv::Mat record(system.config().view.template_y_size, system.config().view.template_x_size,
                       CV_8UC1, const_cast<std::uint8_t*>(cells.records[0].data()));
  EXPECT_EQ(cv::norm(first.matched_template, record, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(first.current_template, record, cv::NORM_INF), 0.0);

  const LiveViewScene second = run(system, sink, {twice[1]});
  EXPECT_EQ(second.view_id, 0);
  EXPECT_FALSE(second.view_is_new);
  EXPECT_EQ(cv::norm(second.matched_template, record, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(second.current_template, record, cv::NORM_INF), 0.0);  // same image
  EXPECT_EQ(system.view_cells().size(), 1u);  // the view encoded it without learning
}

TEST(LiveViewSink, DrawsAtMostOncePerInterval) {
  std::vector<cv::Mat> pictures;
  LiveViewSink sink(std::make_unique<RecordingDisplay>(pictures), {3600.0});
  RatSlamSystem system(preset_config("demo"));
  run(system, sink, demo_frames());
  EXPECT_EQ(pictures.size(), 1u);  // the first frame only
}

TEST(LiveViewSink, StopsDrawingOnceTheWindowIsClosed) {
  std::vector<cv::Mat> pictures;
  LiveViewSink sink(std::make_unique<RecordingDisplay>(pictures, false), {0.0});
  RatSlamSystem system(preset_config("demo"));
  run(system, sink, demo_frames());
  EXPECT_TRUE(pictures.empty());
  EXPECT_EQ(system.frames(), demo_frames().size());  // the run went on
}

TEST(LiveViewSink, RejectsABadIntervalAndNoDisplay) {
  std::vector<cv::Mat> pictures;
  EXPECT_THROW(LiveViewSink(std::make_unique<RecordingDisplay>(pictures), {-1.0}), ParameterError);
  EXPECT_THROW(LiveViewSink(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace ratslam::live_view
