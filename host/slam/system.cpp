#include "slam/system.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace ratslam {

namespace {
std::shared_ptr<engine::ComputeBackend> or_cpu(std::shared_ptr<engine::ComputeBackend> backend) {
  return backend ? std::move(backend) : engine::create_backend(engine::BackendKind::kCpu);
}
}  // namespace

RatSlamSystem::RatSlamSystem(const SlamConfig& config,
                             std::shared_ptr<engine::ComputeBackend> backend)
    : RatSlamSystem(config, nullptr, or_cpu(std::move(backend))) {}

RatSlamSystem::RatSlamSystem(const SlamConfig& config, std::unique_ptr<ViewCells> view_cells,
                             std::shared_ptr<engine::ComputeBackend> backend)
    : config_((config.validate(), config)),
      backend_(or_cpu(std::move(backend))),
      view_cells_(view_cells ? std::move(view_cells)
                             : std::make_unique<TemplateViewCells>(config.view, backend_)),
      pose_cells_(config.pose_cells, backend_),
      selector_(config.pose_cells),
      map_(config.experience_map),
      anchor_kind_(config.pose_cells.anchor_kind()) {}

namespace {
void check_motion(const Motion& motion, std::size_t frame) {
  if (!std::isfinite(motion.vtrans) || !std::isfinite(motion.vrot) || !std::isfinite(motion.dt))
    throw std::invalid_argument("odometry of frame " + std::to_string(frame) + " is not finite");
  if (motion.dt < 0)
    throw std::invalid_argument("odometry of frame " + std::to_string(frame) +
                                " has a negative time step");
}
}  // namespace

FrameResult RatSlamSystem::step(const cv::Mat& image, ChannelOrder order, const Motion& motion) {
  check_motion(motion, frames_);

  FrameResult result;
  result.frame = frames_;
  time_ += motion.dt;
  result.time = time_;

  result.view = view_cells_->process(image, order);
  const int anchor = anchored_experience(result.view, map_.current_id());
  inject_view(result.view, anchor);

  // OpenRatSLAM runs the dynamics on every odometry message except the first.
  if (frames_ > 0) pose_cells_.on_odometry(motion.vtrans, motion.vrot, motion.dt);
  map_.on_odometry(motion.vtrans, motion.vrot, motion.dt);

  // The map vetoes a loop link it finds inconsistent (exp_loop_gate_m, _rad; off by default).
  LoopLinkGate gate;
  if (config_.experience_map.loop_gate_on())
    gate = [this](int id) { return map_.loop_link_consistent(id); };
  // Only a re-seated packet is placed by the anchor alone; an injection is evidence the
  // pose-cell rule weighs (the anchored experience is one of the view's).
  result.action =
      selector_.select(pose_cells_.best(), result.view.id, pose_cells_.view_delta_th_cells(), gate,
                       anchor_kind_ == ExperienceAnchorKind::kReseat ? anchor : -1);
  map_.apply(result.action, result.view.id);
  // The semantic map: what the front end saw is attached where the robot now is.
  if (map_.current_id() >= 0)
    for (MapObject object : view_cells_->last_frame_objects()) {
      object.experience_id = map_.current_id();
      object.frame = frames_;
      map_.add_object(object);
    }

  result.experience_id = map_.current_id();
  frame_experiences_.resize(frames_, -1);  // a restored state may have named fewer frames
  frame_experiences_.push_back(result.experience_id);
  remember_latest_made();
  result.pose_cells = pose_cells_.best();
  result.map_x = map_.robot_x();
  result.map_y = map_.robot_y();
  result.map_th = map_.robot_th();
  ++frames_;
  return result;
}

LocalisationResult RatSlamSystem::localise(const cv::Mat& image, ChannelOrder order,
                                           const Motion& motion, std::size_t frame) {
  check_motion(motion, frame);
  LocalisationResult result;
  result.frame = frame;
  result.view = view_cells_->recognise(image, order);
  const bool mapping_rule = config_.pose_cells.localises_by_mapping_rule();
  const int anchor =
      anchored_experience(result.view, mapping_rule ? localised_experience_ : map_.current_id());
  if (result.view.id >= 0) inject_view(result.view, anchor);
  pose_cells_.on_odometry(motion.vtrans, motion.vrot, motion.dt);
  result.pose_cells = pose_cells_.best();
  result.pose_cell_distance = std::numeric_limits<double>::infinity();
  const double view_delta_th = pose_cells_.view_delta_th_cells();
  if (anchor >= 0 && anchor_kind_ == ExperienceAnchorKind::kReseat) {
    // The matched frame names the place; the distance says how far the packet was.
    result.experience_id = anchor;
    result.pose_cell_distance = selector_.distance_to(result.pose_cells, anchor, view_delta_th);
  } else if (mapping_rule) {
    result.experience_id = selector_.localise_by_mapping_rule(
        result.pose_cells, result.view.id, view_delta_th, localised_experience_, localised_view_,
        &result.pose_cell_distance);
  } else if (result.view.id >= 0) {
    result.experience_id = selector_.nearest_experience(result.pose_cells, result.view.id,
                                                        view_delta_th, &result.pose_cell_distance);
  }
  // Mapping, an unrecognised view would be a new template and experience: no known place.
  localised_experience_ = result.experience_id;
  localised_view_ = result.view.id;
  if (result.experience_id >= 0) {
    const Experience& e = map_.experiences()[result.experience_id];
    result.map_x = e.x;
    result.map_y = e.y;
    result.map_th = e.th;
  }
  return result;
}

int RatSlamSystem::anchored_experience(const ViewMatch& view, int current) const {
  if (anchor_kind_ == ExperienceAnchorKind::kTemplate || !view.sequence || view.frame < 0 ||
      static_cast<std::size_t>(view.frame) >= frame_experiences_.size())
    return -1;
  // The experience made nearest the matched frame (the last made at or before it, or the next
  // one made after it, whichever was made closer): the place that frame was learned at. (The
  // experience the robot was on there may be an older one a loop of that traversal, true or
  // false, had switched to, and would carry that loop's place instead.)
  const auto j = static_cast<std::size_t>(view.frame);
  const int before = latest_made_[j];
  const int after = before + 1;
  const int target = static_cast<std::size_t>(after) < made_at_.size() &&
                             (before < 0 || made_at_[after] - j < j - made_at_[before])
                         ? after
                         : before;
  if (target < 0 || view.sequence_uniqueness >= config_.pose_cells.exp_anchor_uniqueness)
    return target;
  // Less unique than a jump needs: still taken where it continues the place the robot is at
  // (a revisit already joined), never as a jump to somewhere else.
  if (current < 0 || static_cast<std::size_t>(current) >= made_at_.size()) return -1;
  const auto a = static_cast<long long>(made_at_[target]);
  const auto b = static_cast<long long>(made_at_[current]);
  return std::abs(a - b) <= config_.pose_cells.exp_anchor_window ? target : -1;
}

void RatSlamSystem::remember_latest_made() {
  // Experience ids are given in creation order, so the latest made is the largest seen so far.
  const std::size_t f = latest_made_.size();
  const int before = f > 0 ? latest_made_[f - 1] : -1;
  latest_made_.push_back(std::max(before, frame_experiences_[f]));
  if (latest_made_.back() > before) made_at_.push_back(f);  // ids come one at a time
}

void RatSlamSystem::inject_view(const ViewMatch& view, int anchor) {
  pose_cells_.on_view(view.id, view.is_new, view.relative_rad, anchor < 0);
  if (anchor >= 0) pose_cells_.anchor(selector_.experience_pose(anchor), anchor_kind_);
}

void RatSlamSystem::begin_session() {
  selector_.detach();
  map_.detach();
  begin_traversal();
}

void RatSlamSystem::begin_traversal() { view_cells_->begin_traversal(); }

SystemState RatSlamSystem::state() const {
  SystemState state;
  state.frames = frames_;
  state.time = time_;
  state.view_cells = view_cells_->state();
  state.pose_cells = pose_cells_.state();
  state.selector = selector_.state();
  state.map = map_.state();
  state.frame_experiences = frame_experiences_;
  return state;
}

void RatSlamSystem::restore(const SystemState& state) {
  // The parts must describe one run: as many pose-cell view records as view cells, one selector
  // record per experience with the same view, and every view id a stored view cell.
  const std::size_t views = state.view_cells.records.size();
  if (state.pose_cells.views.size() != views)
    throw std::invalid_argument("saved state has " + std::to_string(views) +
                                " view cells but pose-cell records for " +
                                std::to_string(state.pose_cells.views.size()));
  if (state.selector.experiences.size() != state.map.experiences.size())
    throw std::invalid_argument("saved state has " + std::to_string(state.map.experiences.size()) +
                                " experiences but selector records for " +
                                std::to_string(state.selector.experiences.size()));
  for (std::size_t i = 0; i < state.map.experiences.size(); ++i) {
    const int view = state.map.experiences[i].view_id;
    if (view != state.selector.experiences[i].view_id || view < 0 ||
        static_cast<std::size_t>(view) >= views)
      throw std::invalid_argument("saved experience " + std::to_string(i) + " has view cell " +
                                  std::to_string(view) + ", which the saved view cells lack");
  }
  if (state.selector.current != state.map.current)
    throw std::invalid_argument("saved selector and map disagree on the current experience");
  if (!std::isfinite(state.time) || state.time < 0)
    throw std::invalid_argument("saved time is not a finite, non-negative number");
  if (state.frame_experiences.size() > state.frames)
    throw std::invalid_argument("saved state names the experiences of " +
                                std::to_string(state.frame_experiences.size()) +
                                " frames but has " + std::to_string(state.frames));
  for (std::size_t f = 0; f < state.frame_experiences.size(); ++f) {
    const int id = state.frame_experiences[f];
    if (id < -1 || id >= static_cast<int>(state.map.experiences.size()))
      throw std::invalid_argument("saved frame " + std::to_string(f) + " is on experience " +
                                  std::to_string(id) + ", which the saved map lacks");
  }
  view_cells_->restore(state.view_cells);
  pose_cells_.restore(state.pose_cells);
  selector_.restore(state.selector);
  map_.restore(state.map);
  frame_experiences_ = state.frame_experiences;
  latest_made_.clear();
  made_at_.clear();
  while (latest_made_.size() < frame_experiences_.size()) remember_latest_made();
  frames_ = state.frames;
  time_ = state.time;
}

}  // namespace ratslam
