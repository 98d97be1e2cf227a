// Shared by the map-store tests: a small generated demo route, a frame source that fails part
// way (an interrupted run), and exact comparisons of system states and maps.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/ini_config.hpp"
#include "io/frame_source.hpp"
#include "pipeline/motion_source.hpp"
#include "pipeline/sequence_runner.hpp"
#include "slam/system.hpp"
#include "synth/demo_route.hpp"

namespace ratslam::test {

//! Two laps of 40 frames at 160x60: enough for recognitions and loop closures, fast to run.
inline DemoRouteParams small_route_params() {
  DemoRouteParams p;
  p.laps = 2;
  p.frames_per_lap = 40;
  p.image_width = 160;
  p.image_height = 60;
  return p;
}

struct RouteFrame {
  cv::Mat image;
  Motion motion;
};

//! Generates a route into `folder` and reads every frame with its CSV motion, in memory.
inline std::vector<RouteFrame> load_route(const DemoRouteParams& params,
                                          const std::string& folder) {
  const DemoRoute route = generate_demo_route(params, folder);
  std::unique_ptr<FrameSource> source = open_image_folders({route.image_dir});
  MotionSource motion(preset_config("demo"), route.odometry_csv, source->size());
  std::vector<RouteFrame> frames;
  Frame f;
  while (source->next(f)) frames.push_back({f.image.clone(), motion.next(f.index, f.image)});
  return frames;
}

//! The frames of `inner`, failing with std::runtime_error when frame `fail_at` is asked for (as
//! a run stopped there would).
class FailingFrameSource final : public FrameSource {
 public:
  FailingFrameSource(std::unique_ptr<FrameSource> inner, std::size_t fail_at)
      : inner_(std::move(inner)), fail_at_(fail_at) {}
  bool next(Frame& frame) override {
    if (given_ == fail_at_) throw std::runtime_error("simulated crash");
    ++given_;
    return inner_->next(frame);
  }
  long long size() const override { return inner_->size(); }

 private:
  std::unique_ptr<FrameSource> inner_;
  std::size_t fail_at_;
  std::size_t given_ = 0;
};

inline void expect_same_experience_maps(const ExperienceMapState& a, const ExperienceMapState& b) {
  ASSERT_EQ(a.experiences.size(), b.experiences.size());
  for (std::size_t i = 0; i < a.experiences.size(); ++i) {
    SCOPED_TRACE("experience " + std::to_string(i));
    EXPECT_EQ(a.experiences[i].id, b.experiences[i].id);
    EXPECT_EQ(a.experiences[i].x, b.experiences[i].x);
    EXPECT_EQ(a.experiences[i].y, b.experiences[i].y);
    EXPECT_EQ(a.experiences[i].th, b.experiences[i].th);
    EXPECT_EQ(a.experiences[i].view_id, b.experiences[i].view_id);
    EXPECT_EQ(a.experiences[i].time, b.experiences[i].time);
  }
  ASSERT_EQ(a.links.size(), b.links.size());
  for (std::size_t i = 0; i < a.links.size(); ++i) {
    SCOPED_TRACE("link " + std::to_string(i));
    EXPECT_EQ(a.links[i].from, b.links[i].from);
    EXPECT_EQ(a.links[i].to, b.links[i].to);
    EXPECT_EQ(a.links[i].d, b.links[i].d);
    EXPECT_EQ(a.links[i].heading_rad, b.links[i].heading_rad);
    EXPECT_EQ(a.links[i].facing_rad, b.links[i].facing_rad);
    EXPECT_EQ(a.links[i].dt, b.links[i].dt);
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].experience_id, b.objects[i].experience_id);
    EXPECT_EQ(a.objects[i].label, b.objects[i].label);
    EXPECT_EQ(a.objects[i].bearing_rad, b.objects[i].bearing_rad);
    EXPECT_EQ(a.objects[i].range_m, b.objects[i].range_m);
  }
  EXPECT_EQ(a.current, b.current);
  EXPECT_EQ(a.accum_dx, b.accum_dx);
  EXPECT_EQ(a.accum_dy, b.accum_dy);
  EXPECT_EQ(a.accum_dt, b.accum_dt);
  EXPECT_EQ(a.facing, b.facing);
  EXPECT_EQ(a.time, b.time);
}

//! Every field of two system states, exactly.
inline void expect_same_states(const SystemState& a, const SystemState& b) {
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.view_cells.kind, b.view_cells.kind);
  EXPECT_EQ(a.view_cells.first, b.view_cells.first);
  EXPECT_EQ(a.view_cells.records, b.view_cells.records);
  EXPECT_EQ(a.view_cells.annotations, b.view_cells.annotations);
  EXPECT_EQ(a.view_cells.front_end, b.view_cells.front_end);
  EXPECT_EQ(a.view_cells.frames.first, b.view_cells.frames.first);
  EXPECT_EQ(a.view_cells.frames.descriptor_bytes, b.view_cells.frames.descriptor_bytes);
  EXPECT_EQ(a.view_cells.frames.descriptors, b.view_cells.frames.descriptors);
  EXPECT_EQ(a.view_cells.frames.templates, b.view_cells.frames.templates);
  EXPECT_EQ(a.pose_cells.activity, b.pose_cells.activity);
  ASSERT_EQ(a.pose_cells.views.size(), b.pose_cells.views.size());
  for (std::size_t i = 0; i < a.pose_cells.views.size(); ++i) {
    EXPECT_EQ(a.pose_cells.views[i].x, b.pose_cells.views[i].x);
    EXPECT_EQ(a.pose_cells.views[i].y, b.pose_cells.views[i].y);
    EXPECT_EQ(a.pose_cells.views[i].th, b.pose_cells.views[i].th);
    EXPECT_EQ(a.pose_cells.views[i].decay, b.pose_cells.views[i].decay);
  }
  EXPECT_EQ(a.pose_cells.current_view, b.pose_cells.current_view);
  EXPECT_EQ(a.pose_cells.view_delta_th_cells, b.pose_cells.view_delta_th_cells);
  EXPECT_EQ(a.pose_cells.best.x, b.pose_cells.best.x);
  EXPECT_EQ(a.pose_cells.best.y, b.pose_cells.best.y);
  EXPECT_EQ(a.pose_cells.best.th, b.pose_cells.best.th);
  ASSERT_EQ(a.selector.experiences.size(), b.selector.experiences.size());
  for (std::size_t i = 0; i < a.selector.experiences.size(); ++i) {
    EXPECT_EQ(a.selector.experiences[i].pose.x, b.selector.experiences[i].pose.x);
    EXPECT_EQ(a.selector.experiences[i].pose.y, b.selector.experiences[i].pose.y);
    EXPECT_EQ(a.selector.experiences[i].pose.th, b.selector.experiences[i].pose.th);
    EXPECT_EQ(a.selector.experiences[i].view_id, b.selector.experiences[i].view_id);
  }
  EXPECT_EQ(a.selector.current, b.selector.current);
  EXPECT_EQ(a.selector.previous_view, b.selector.previous_view);
  expect_same_experience_maps(a.map, b.map);
}

inline void expect_same_frames(const FrameResult& a, const FrameResult& b) {
  SCOPED_TRACE("frame " + std::to_string(a.frame));
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.view.id, b.view.id);
  EXPECT_EQ(a.view.is_new, b.view.is_new);
  EXPECT_EQ(a.view.error, b.view.error);
  EXPECT_EQ(a.view.relative_rad, b.view.relative_rad);
  EXPECT_EQ(a.action.type, b.action.type);
  EXPECT_EQ(a.action.src_id, b.action.src_id);
  EXPECT_EQ(a.action.dest_id, b.action.dest_id);
  EXPECT_EQ(a.experience_id, b.experience_id);
  EXPECT_EQ(a.pose_cells.x, b.pose_cells.x);
  EXPECT_EQ(a.pose_cells.y, b.pose_cells.y);
  EXPECT_EQ(a.pose_cells.th, b.pose_cells.th);
  EXPECT_EQ(a.map_x, b.map_x);
  EXPECT_EQ(a.map_y, b.map_y);
  EXPECT_EQ(a.map_th, b.map_th);
}

}  // namespace ratslam::test
