#include "live_view/live_view_sink.hpp"

#include <stdexcept>
#include <utility>

#include "common/parameter_check.hpp"

namespace ratslam::live_view {

void LiveViewSinkParams::validate() const {
  check_range("min_interval_s", min_interval_s, 0.0, 3600.0);
}

LiveViewScene scene_of(const FrameEvent& event) {
  LiveViewScene scene;
  const ViewCells& cells = event.system.view_cells();
  scene.frame = event.frame.image;
  scene.frame_index = event.frame.index;
  const ViewMatch& view = event.mapped ? event.mapped->view : event.localised->view;
  scene.view_id = view.id;
  scene.view_is_new = view.is_new;
  // A frame's own template is the one it created when it made a new view cell.
  scene.matched_template = cells.template_image(view.id);
  scene.current_template = view.is_new
                               ? scene.matched_template
                               : cells.frame_template_image(event.frame.image, ChannelOrder::kBGR);
  const PoseCellNetwork& pose_cells = event.system.pose_cells();
  scene.activity = pose_cells.activity();
  scene.dim_xy = pose_cells.params().pc_dim_xy;
  scene.dim_th = pose_cells.params().pc_dim_th;
  const ExperienceMap& map = event.system.experience_map();
  scene.experiences = map.experiences();
  scene.links = map.links();
  if (event.mapped) {
    scene.current_experience = event.mapped->experience_id;
    scene.robot_x = event.mapped->map_x;
    scene.robot_y = event.mapped->map_y;
    scene.robot_th = event.mapped->map_th;
  } else {
    scene.current_experience = event.localised->experience_id;
    scene.robot_x = event.localised->map_x;
    scene.robot_y = event.localised->map_y;
    scene.robot_th = event.localised->map_th;
    scene.robot_known = event.localised->experience_id >= 0;  // else map_x, map_y mean nothing
  }
  return scene;
}

LiveViewSink::LiveViewSink(std::unique_ptr<LiveViewDisplay> display, LiveViewSinkParams params)
    : display_(std::move(display)), params_(params) {
  if (!display_) throw std::invalid_argument("LiveViewSink: no display");
  params_.validate();
}

void LiveViewSink::add(const FrameEvent& event) {
  const auto now = std::chrono::steady_clock::now();
  if (pictures_ > 0 && std::chrono::duration<double>(now - last_).count() < params_.min_interval_s)
    return;
  if (!display_->is_open()) return;
  display_->show(render_live_view(scene_of(event)));
  ++pictures_;
  last_ = now;
}

}  // namespace ratslam::live_view
