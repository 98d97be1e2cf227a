// run_frame_loop: every sink sees every processed frame in order with the result of the mode's
// system call; skipped (resumed) frames reach only check_skipped; an image size change within a
// traversal is an error naming the image, across traversals it is allowed; localisation times
// add up the motions' dt.
#include "pipeline/frame_loop.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "config/ini_config.hpp"
#include "support/expect_error.hpp"

namespace ratslam {
namespace {

// Frames held in memory: (width, height, segment) each, random content from a fixed seed.
class MemoryFrames final : public FrameSource {
 public:
  struct Shape {
    int width, height;
    std::size_t segment;
  };
  explicit MemoryFrames(std::vector<Shape> shapes) : shapes_(std::move(shapes)) {}
  bool next(Frame& frame) override {
    if (next_ >= shapes_.size()) return false;
    const Shape& s = shapes_[next_];
    frame.image.create(s.height, s.width, CV_8UC3);
    cv::RNG rng(static_cast<std::uint64_t>(next_) + 1);
    rng.fill(frame.image, cv::RNG::UNIFORM, 0, 255);
    frame.index = next_;
    frame.name = "frame_" + std::to_string(next_) + ".png";
    frame.segment = s.segment;
    ++next_;
    return true;
  }
  long long size() const override { return static_cast<long long>(shapes_.size()); }

 private:
  std::vector<Shape> shapes_;
  std::size_t next_ = 0;
};

struct Seen {
  std::size_t index;
  bool mapped, localised;
  double time, dt;
};

class RecordingSink final : public FrameSink {
 public:
  void add(const FrameEvent& e) override {
    seen.push_back({e.frame.index, e.mapped != nullptr, e.localised != nullptr,
                    e.mapped ? e.mapped->time : e.localised->time, e.motion.dt});
    // The system the sink sees is the one after the frame.
    if (e.mapped) {
      EXPECT_EQ(e.system.frames(), e.mapped->frame + 1);
    }
  }
  std::vector<Seen> seen;
};

SystemConfig small_config() {
  return parse_ini_config(
      "[ratslam]\ntemplate_x_size=20\ntemplate_y_size=5\nvt_shift_match=2\nvt_step_match=1\n",
      "small");
}

// One odometry sample per frame, 0.5 s apart.
MotionSource half_second_motion(std::size_t frames) {
  std::vector<OdometrySample> samples;
  for (std::size_t i = 0; i < frames; ++i) samples.push_back({0.5 * i, 0.1, 0.0});
  return MotionSource(samples, "test odometry", static_cast<long long>(frames));
}

FrameLoopOptions quiet() {
  FrameLoopOptions o;
  o.progress = false;
  return o;
}

TEST(FrameLoop, EverySinkSeesEveryFrameInOrderWithTheStepResult) {
  const SystemConfig config = small_config();
  RatSlamSystem system(config);
  MemoryFrames source({{64, 48, 0}, {64, 48, 0}, {64, 48, 0}, {64, 48, 0}});
  MotionSource motion = half_second_motion(4);
  RecordingSink a, b;
  const FrameLoopResult r = run_frame_loop(source, motion, system, config, {&a, &b}, quiet());
  EXPECT_EQ(r.input_frames, 4u);
  EXPECT_EQ(r.processed_frames, 4u);
  ASSERT_EQ(a.seen.size(), 4u);
  ASSERT_EQ(b.seen.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(a.seen[i].index, i);
    EXPECT_TRUE(a.seen[i].mapped);
    EXPECT_FALSE(a.seen[i].localised);
    EXPECT_DOUBLE_EQ(a.seen[i].dt, i == 0 ? 0.0 : 0.5);
  }
  EXPECT_EQ(system.frames(), 4u);
}

TEST(FrameLoop, SkippedFramesReachOnlyTheCheck) {
  const SystemConfig config = small_config();
  RatSlamSystem system(config);
  MemoryFrames source({{64, 48, 0}, {64, 48, 0}, {64, 48, 0}});
  MotionSource motion = half_second_motion(3);
  RecordingSink sink;
  FrameLoopOptions o = quiet();
  o.skip = 2;
  o.last_size = cv::Size(64, 48);
  std::vector<std::string> checked;
  o.check_skipped = [&](const Frame& f) { checked.push_back(f.name); };
  const FrameLoopResult r = run_frame_loop(source, motion, system, config, {&sink}, o);
  EXPECT_EQ(r.input_frames, 3u);
  EXPECT_EQ(r.processed_frames, 1u);
  EXPECT_EQ(checked, (std::vector<std::string>{"frame_0.png", "frame_1.png"}));
  ASSERT_EQ(sink.seen.size(), 1u);
  EXPECT_EQ(sink.seen[0].index, 2u);
  EXPECT_EQ(system.frames(), 1u);
}

TEST(FrameLoop, ASizeChangeWithinATraversalNamesTheImage) {
  const SystemConfig config = small_config();
  RatSlamSystem system(config);
  MemoryFrames source({{64, 48, 0}, {64, 48, 0}, {80, 40, 0}});
  MotionSource motion = half_second_motion(3);
  RecordingSink sink;
  test::expect_error_mentioning<InputError>(
      [&] { run_frame_loop(source, motion, system, config, {&sink}, quiet()); },
      {"frame_2.png", "80x40", "64x48"});
  EXPECT_EQ(sink.seen.size(), 2u);
}

TEST(FrameLoop, ANewTraversalMayBringAnotherSize) {
  const SystemConfig config = small_config();
  RatSlamSystem system(config);
  MemoryFrames source({{64, 48, 0}, {64, 48, 0}, {80, 40, 1}, {80, 40, 1}});
  MotionSource motion = half_second_motion(4);
  RecordingSink sink;
  EXPECT_EQ(run_frame_loop(source, motion, system, config, {&sink}, quiet()).processed_frames, 4u);
}

TEST(FrameLoop, LocalisationLeavesTheMapAndAddsUpTheTime) {
  const SystemConfig config = small_config();
  RatSlamSystem system(config);
  {
    MemoryFrames mapping({{64, 48, 0}, {64, 48, 0}, {64, 48, 0}});
    MotionSource motion = half_second_motion(3);
    run_frame_loop(mapping, motion, system, config, {}, quiet());
  }
  const std::size_t cells = system.view_cells().size();
  const std::size_t experiences = system.experience_map().experiences().size();
  MemoryFrames source({{64, 48, 0}, {64, 48, 0}, {64, 48, 0}});
  MotionSource motion = half_second_motion(3);
  RecordingSink sink;
  FrameLoopOptions o = quiet();
  o.mode = FrameLoopMode::kLocalise;
  run_frame_loop(source, motion, system, config, {&sink}, o);
  ASSERT_EQ(sink.seen.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(sink.seen[i].localised);
    EXPECT_FALSE(sink.seen[i].mapped);
    EXPECT_DOUBLE_EQ(sink.seen[i].time, 0.5 * static_cast<double>(i));
  }
  EXPECT_EQ(system.view_cells().size(), cells);
  EXPECT_EQ(system.experience_map().experiences().size(), experiences);
}

}  // namespace
}  // namespace ratslam
