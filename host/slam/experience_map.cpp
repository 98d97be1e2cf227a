#include "slam/experience_map.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "slam/angle_constants.hpp"

namespace ratslam {

double wrap_pi(double angle) {
  // Angles already in range come back bit-identical (no add/subtract round trip).
  if (angle > -kPi && angle <= kPi) return angle;
  if (!std::isfinite(angle)) return angle;  // NaN/inf propagate rather than loop or mislead
  double r = std::fmod(angle, kTwoPi);      // exact, in (-2pi, 2pi)
  if (r > kPi) {
    r -= kTwoPi;
  } else if (r <= -kPi) {
    r += kTwoPi;
  }
  return r;
}

double angle_difference(double from, double to) { return wrap_pi(to - from); }

ExperienceMap::ExperienceMap(const ExperienceMapParams& params) : params_(params) {
  params_.validate();
  solver_ = PoseGraphSolverHandle(make_pose_graph_solver(params_));
  facing_ = wrap_pi(params_.exp_initial_em_deg * kPi / 180.0);
}

void ExperienceMap::on_odometry(double vtrans, double vrot, double dt) {
  // As OpenRatSLAM: turn first, then move along the updated facing.
  facing_ = wrap_pi(facing_ + vrot * dt);
  const double step = vtrans * dt;
  accum_dx_ += step * std::cos(facing_);
  accum_dy_ += step * std::sin(facing_);
  accum_dt_ += dt;
  time_ += dt;
}

bool ExperienceMap::link_exists(int a, int b) const {
  // Both directions, each scanning its own experience's outgoing links (OpenRatSLAM scanned
  // `from`'s count but indexed the current experience's list: defect 1).
  for (int index : links_from_[a])
    if (links_[index].to == b) return true;
  for (int index : links_from_[b])
    if (links_[index].to == a) return true;
  return false;
}

void ExperienceMap::add_link(int from, int to, double rel_rad) {
  // A self-link carries no information and would make relaxation move a node against itself.
  if (from == to || link_exists(from, to)) return;
  // As OpenRatSLAM, the link is the dead reckoning accumulated since leaving `from` (which is
  // always the current experience), not the stored map positions: on a loop closure that
  // odometry is the evidence, the difference of the two stored poses is the drift to remove.
  const Experience& f = experiences_[from];
  ExperienceLink link;
  link.from = from;
  link.to = to;
  link.d = std::hypot(accum_dx_, accum_dy_);
  link.heading_rad = angle_difference(f.th, std::atan2(accum_dy_, accum_dx_));
  link.facing_rad = angle_difference(f.th, wrap_pi(facing_ + rel_rad));
  link.dt = accum_dt_;  // time since leaving `from` (OpenRatSLAM: since start, defect 3)
  links_from_[from].push_back(static_cast<int>(links_.size()));
  links_.push_back(link);
  travelled_ += link.d;
}

void ExperienceMap::detach() {
  current_ = -1;
  accum_dx_ = accum_dy_ = 0.0;
  accum_dt_ = 0.0;
  facing_ = wrap_pi(params_.exp_initial_em_deg * kPi / 180.0);
}

void ExperienceMap::switch_to(int dest, double rel_rad) {
  // Switching to the experience we are at keeps the dead reckoning, as OpenRatSLAM does.
  if (dest == current_) return;
  current_ = dest;
  accum_dx_ = accum_dy_ = 0.0;
  accum_dt_ = 0.0;
  facing_ = wrap_pi(experiences_[dest].th + rel_rad);
}

// long: one switch over the three actions, then the correction that follows any of them.
bool ExperienceMap::apply(const ExperienceAction& action, int view_id) {
  if (action.type == ExperienceActionType::kNone) return false;

  const int size = static_cast<int>(experiences_.size());
  const std::size_t links_before = links_.size();
  // The selector numbers experiences exactly as this map does; a mismatch means the two have
  // diverged, which would silently corrupt the map.
  if (current_ >= 0 && action.src_id >= 0 && action.src_id != current_)
    throw std::invalid_argument("experience action src_id " + std::to_string(action.src_id) +
                                " is not the current experience " + std::to_string(current_));

  switch (action.type) {
    case ExperienceActionType::kCreateNode: {
      if (action.dest_id >= 0 && action.dest_id != size)
        throw std::invalid_argument("experience action creates id " +
                                    std::to_string(action.dest_id) + ", expected " +
                                    std::to_string(size));
      Experience e;
      e.id = size;
      // The first experience sits at the origin plus whatever was driven before it
      // (OpenRatSLAM read a zero-initialised slot to the same effect: defect 2).
      const double base_x = current_ >= 0 ? experiences_[current_].x : 0.0;
      const double base_y = current_ >= 0 ? experiences_[current_].y : 0.0;
      e.x = base_x + accum_dx_;
      e.y = base_y + accum_dy_;
      e.th = wrap_pi(facing_);
      e.view_id = view_id;
      e.time = time_;
      experiences_.push_back(e);
      links_from_.emplace_back();
      if (current_ >= 0) add_link(current_, e.id, 0.0);
      travelled_at_.push_back(travelled_);  // after its creating link
      // Always a real switch (e.id is never current), the first node included: OpenRatSLAM
      // skipped the reset there because its current id already was 0, so the offset driven
      // before the first node was counted again in the second.
      switch_to(e.id, 0.0);
      break;
    }
    case ExperienceActionType::kCreateEdge:
    case ExperienceActionType::kSetNode: {
      if (action.dest_id < 0 || action.dest_id >= size)
        throw std::invalid_argument("experience action switches to unknown experience " +
                                    std::to_string(action.dest_id));
      // Detached (a new session before its first recognised place): no link to make.
      if (action.type == ExperienceActionType::kCreateEdge && current_ >= 0)
        add_link(current_, action.dest_id, action.relative_rad);
      switch_to(action.dest_id, action.relative_rad);
      break;
    }
    default:
      throw std::invalid_argument("unknown experience action type " +
                                  std::to_string(static_cast<int>(action.type)));
  }

  // A kCreateEdge link is the only kind that can disagree with the poses (a new experience is
  // placed exactly where its link says), so the bounded forms correct only after one.
  const bool loop_link_added =
      action.type == ExperienceActionType::kCreateEdge && links_.size() > links_before;
  if (solver_) {
    if (loop_link_added)
      count(params_.map_local_size > 0
                ? (*solver_).solve_local(experiences_, links_, links_.size() - 1)
                : (*solver_).solve(experiences_, links_));
  } else if (params_.exp_bounded_loops == 0) {
    for (int i = 0; i < params_.exp_loops; ++i) relax_once();
  } else if (loop_link_added) {
    for (int i = 0; i < params_.exp_bounded_loops; ++i) relax_once();
  }
  return true;
}

void ExperienceMap::relax_once() {
  const double c = params_.exp_correction;
  // In place, experiences in id order and each one's links in insertion order (Gauss-Seidel
  // as OpenRatSLAM), so results match the reference pass for pass.
  for (std::size_t id = 0; id < experiences_.size(); ++id) {
    for (int index : links_from_[id]) {
      const ExperienceLink& link = links_[index];
      Experience& from = experiences_[link.from];
      Experience& to = experiences_[link.to];
      // Where `from` says `to` should be; move both by equal and opposite amounts.
      const double px = from.x + link.d * std::cos(from.th + link.heading_rad);
      const double py = from.y + link.d * std::sin(from.th + link.heading_rad);
      const double ex = (to.x - px) * c;
      const double ey = (to.y - py) * c;
      from.x += ex;
      from.y += ey;
      to.x -= ex;
      to.y -= ey;
      const double delta = angle_difference(from.th + link.facing_rad, to.th);
      from.th = wrap_pi(from.th + delta * c);
      to.th = wrap_pi(to.th - delta * c);
    }
  }
}

void ExperienceMap::solve_whole() {
  if (solver_) count((*solver_).solve(experiences_, links_));
}

void ExperienceMap::finish_run() {
  if (params_.map_local_size > 0 && params_.map_final_solve == 1) solve_whole();
}

void ExperienceMap::count(const PoseGraphSolveReport& report) {
  if (!report.ran) return;
  ++(report.local ? solve_counts_.local : solve_counts_.whole);
  if (report.converged) return;
  ++(report.usable ? solve_counts_.not_converged : solve_counts_.failed);
  // Each one is logged up to a limit, so that a run whose every solve hits the cap still has a
  // readable log; the counts (summary.json map_solves) hold them all.
  constexpr std::size_t kLogged = 10;
  const std::size_t early = solve_counts_.not_converged + solve_counts_.failed;
  if (early > kLogged) return;
  spdlog::warn(
      "experience map: {} solve {} ({} experiences free, {} held) at {} experiences {} after {} "
      "iterations (cost {:.6g} -> {:.6g}): {}{}",
      report.local ? "local" : "whole-graph", solve_counts_.local + solve_counts_.whole,
      report.moved, report.fixed, experiences_.size(),
      report.usable ? "did not converge" : "failed", report.iterations, report.initial_cost,
      report.final_cost, report.termination,
      report.usable ? "; its result is kept (the best iterate)" : "; the map keeps its poses");
  if (early == kLogged)
    spdlog::warn("experience map: further solves that stop early are only counted");
}

ExperienceMapState ExperienceMap::state() const {
  return {experiences_, links_,    objects_, current_, accum_dx_,
          accum_dy_,    accum_dt_, facing_,  time_};
}

void ExperienceMap::restore(const ExperienceMapState& state) {
  const int size = static_cast<int>(state.experiences.size());
  auto finite = [](double v) { return std::isfinite(v); };
  for (int id = 0; id < size; ++id) {
    const Experience& e = state.experiences[id];
    if (e.id != id)
      throw std::invalid_argument("experience map state: experience " + std::to_string(id) +
                                  " has id " + std::to_string(e.id));
    if (!finite(e.x) || !finite(e.y) || !finite(e.th) || !finite(e.time))
      throw std::invalid_argument("experience map state: experience " + std::to_string(id) +
                                  " has a non-finite pose or time");
  }
  std::vector<std::vector<int>> links_from(state.experiences.size());
  std::vector<double> travelled_at(state.experiences.size(), 0.0);
  double travelled = 0.0;
  int newest = 0;  // as the pose-graph solver reads the links: one to a newer experience made it
  for (std::size_t i = 0; i < state.links.size(); ++i) {
    const ExperienceLink& l = state.links[i];
    if (l.from < 0 || l.from >= size || l.to < 0 || l.to >= size)
      throw std::invalid_argument("experience map state: link " + std::to_string(i) +
                                  " joins unknown experiences " + std::to_string(l.from) + " -> " +
                                  std::to_string(l.to));
    if (!finite(l.d) || !finite(l.heading_rad) || !finite(l.facing_rad) || !finite(l.dt))
      throw std::invalid_argument("experience map state: link " + std::to_string(i) +
                                  " holds a non-finite value");
    links_from[l.from].push_back(static_cast<int>(i));  // creation order, as add_link
    const double before = travelled;
    travelled += l.d;
    if (const int top = std::max(l.from, l.to); top > newest) {
      // Experiences newest+1 .. top-1 were made without a link (a new session starts
      // detached: map_session) and existed before this link; `top` too unless the link made it.
      for (int k = newest + 1; k < top; ++k) travelled_at[k] = before;
      travelled_at[top] = l.to == top ? travelled : before;
      newest = top;
    }
  }
  for (int k = newest + 1; k < size; ++k) travelled_at[k] = travelled;  // unlinked, made last
  for (const MapObject& o : state.objects)
    if (o.experience_id < 0 || o.experience_id >= size)
      throw std::invalid_argument("experience map state: object '" + o.label +
                                  "' names unknown experience " + std::to_string(o.experience_id));
  if (state.current < -1 || state.current >= size)
    throw std::invalid_argument("experience map state: current experience " +
                                std::to_string(state.current) + " does not exist");
  if (!finite(state.accum_dx) || !finite(state.accum_dy) || !finite(state.accum_dt) ||
      !finite(state.facing) || !finite(state.time))
    throw std::invalid_argument("experience map state: dead reckoning is not finite");
  experiences_ = state.experiences;
  links_ = state.links;
  objects_ = state.objects;
  links_from_ = std::move(links_from);
  travelled_at_ = std::move(travelled_at);
  travelled_ = travelled;
  current_ = state.current;
  accum_dx_ = state.accum_dx;
  accum_dy_ = state.accum_dy;
  accum_dt_ = state.accum_dt;
  facing_ = state.facing;
  time_ = state.time;
  solver_.forget();  // its cache described the old graph
}

double ExperienceMap::robot_x() const {
  return (current_ >= 0 ? experiences_[current_].x : 0.0) + accum_dx_;
}

double ExperienceMap::robot_y() const {
  return (current_ >= 0 ? experiences_[current_].y : 0.0) + accum_dy_;
}

double ExperienceMap::robot_th() const { return facing_; }

double ExperienceMap::travelled_since(int id) const {
  return travelled_ - travelled_at_.at(static_cast<std::size_t>(id)) +
         std::hypot(accum_dx_, accum_dy_);
}

bool ExperienceMap::loop_link_consistent(int dest) const {
  const Experience& e = experiences_.at(static_cast<std::size_t>(dest));
  const double travelled = travelled_since(dest);
  if (params_.exp_loop_gate_rad > 0.0 &&
      std::abs(angle_difference(e.th, robot_th())) >
          params_.exp_loop_gate_rad + params_.exp_loop_gate_rad_per_m * travelled)
    return false;
  return params_.exp_loop_gate_m <= 0.0 ||
         std::hypot(robot_x() - e.x, robot_y() - e.y) <=
             params_.exp_loop_gate_m + params_.exp_loop_gate_fraction * travelled;
}

void ExperienceMap::add_object(const MapObject& object) {
  if (object.experience_id < 0 || object.experience_id >= static_cast<int>(experiences_.size()))
    throw std::invalid_argument("map object '" + object.label + "' names unknown experience " +
                                std::to_string(object.experience_id));
  if (!std::isfinite(object.bearing_rad) || !std::isfinite(object.range_m) ||
      !std::isfinite(object.extent_m) || object.range_m < 0 || object.extent_m < 0)
    throw std::invalid_argument("map object '" + object.label +
                                "' has a non-finite or negative bearing, range or extent");
  objects_.push_back(object);
}

MapObjectPlacement ExperienceMap::place(const MapObject& object) const {
  const Experience& e = experiences_.at(static_cast<std::size_t>(object.experience_id));
  MapObjectPlacement p;
  p.th = wrap_pi(e.th + object.bearing_rad);
  p.has_range = object.has_range;
  p.x = e.x + (object.has_range ? object.range_m * std::cos(p.th) : 0.0);
  p.y = e.y + (object.has_range ? object.range_m * std::sin(p.th) : 0.0);
  return p;
}

}  // namespace ratslam
