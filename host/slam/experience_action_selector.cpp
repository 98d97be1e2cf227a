#include "slam/experience_action_selector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "slam/angle_constants.hpp"

namespace ratslam {
namespace {

// Shortest distance between two coordinates on a ring of n cells.
double ring_distance(double a, double b, double n) {
  const double d = std::fmod(std::abs(a - b), n);
  return std::min(d, n - d);
}

}  // namespace

ExperienceActionSelector::ExperienceActionSelector(const PoseCellParams& params) : params_(params) {
  params_.validate();
}

PoseCellPose ExperienceActionSelector::heading_corrected(const PoseCellPose& best,
                                                         double view_delta_th_cells) const {
  PoseCellPose corrected = best;
  const double nth = params_.pc_dim_th;
  corrected.th = best.th - view_delta_th_cells;
  corrected.th -= nth * std::floor(corrected.th / nth);
  return corrected;
}

double ExperienceActionSelector::distance(const PoseCellPose& a, const PoseCellPose& b) const {
  const double n = params_.pc_dim_xy, nth = params_.pc_dim_th;
  const double dx = ring_distance(a.x, b.x, n);
  const double dy = ring_distance(a.y, b.y, n);
  const double dth = ring_distance(a.th, b.th, nth);
  return std::sqrt(dx * dx + dy * dy + dth * dth);
}

std::pair<int, double> ExperienceActionSelector::nearest_of_view(const PoseCellPose& corrected,
                                                                 int view_id, int excluded) const {
  int nearest = -1;
  double nearest_delta = std::numeric_limits<double>::infinity();
  for (int id : experiences_of_view_[view_id]) {
    if (id == excluded) continue;
    const double d = distance(corrected, experiences_[id].pose);
    if (d < nearest_delta) {
      nearest_delta = d;
      nearest = id;
    }
  }
  return {nearest, nearest_delta};
}

int ExperienceActionSelector::nearest_experience(const PoseCellPose& best, int view_id,
                                                 double view_delta_th_cells,
                                                 double* distance_out) const {
  if (view_id < 0 || static_cast<std::size_t>(view_id) >= experiences_of_view_.size()) return -1;
  const auto [nearest, nearest_delta] =
      nearest_of_view(heading_corrected(best, view_delta_th_cells), view_id, -1);
  if (distance_out) *distance_out = nearest_delta;
  return nearest;
}

int ExperienceActionSelector::localise_by_mapping_rule(const PoseCellPose& best, int view_id,
                                                       double view_delta_th_cells, int current,
                                                       int previous_view,
                                                       double* distance_out) const {
  if (distance_out) *distance_out = std::numeric_limits<double>::infinity();
  if (view_id < 0 || static_cast<std::size_t>(view_id) >= experiences_of_view_.size()) return -1;
  const PoseCellPose corrected = heading_corrected(best, view_delta_th_cells);
  const double threshold = params_.exp_delta_pc_threshold;
  const bool known = current >= 0 && static_cast<std::size_t>(current) < experiences_.size();
  if (known) {  // select()'s stay
    const double d = distance(corrected, experiences_[current].pose);
    if (!(d > threshold || view_id != previous_view)) {
      if (distance_out) *distance_out = d;
      return current;
    }
  }
  // select()'s nearest other, strictly within the threshold.
  const auto [nearest, nearest_delta] = nearest_of_view(corrected, view_id, known ? current : -1);
  if (nearest < 0 || !(nearest_delta < threshold)) return -1;
  if (distance_out) *distance_out = nearest_delta;
  return nearest;
}

double ExperienceActionSelector::distance_to(const PoseCellPose& best, int id,
                                             double view_delta_th_cells) const {
  const Record& r = experiences_.at(id);
  const PoseCellPose corrected = heading_corrected(best, view_delta_th_cells);
  return distance(corrected, r.pose);
}

ExperienceSelectorState ExperienceActionSelector::state() const {
  return {experiences_, current_, previous_view_};
}

void ExperienceActionSelector::restore(const ExperienceSelectorState& state) {
  std::vector<std::vector<int>> of_view;
  for (std::size_t id = 0; id < state.experiences.size(); ++id) {
    const Record& r = state.experiences[id];
    if (r.view_id < 0 || !std::isfinite(r.pose.x) || !std::isfinite(r.pose.y) ||
        !std::isfinite(r.pose.th))
      throw std::invalid_argument("selector state: experience " + std::to_string(id) +
                                  " has a negative view id or a non-finite pose");
    if (static_cast<std::size_t>(r.view_id) >= of_view.size()) of_view.resize(r.view_id + 1);
    of_view[r.view_id].push_back(static_cast<int>(id));  // ids ascending, as select() adds them
  }
  if (state.current < -1 || state.current >= static_cast<int>(state.experiences.size()))
    throw std::invalid_argument("selector state: current experience " +
                                std::to_string(state.current) + " does not exist");
  if (state.previous_view < -1)
    throw std::invalid_argument("selector state: previous view " +
                                std::to_string(state.previous_view) + " is not a view cell");
  // select() sizes the per-view lists up to every view it has seen, not only those with an
  // experience; the size never changes a decision, so the smallest one that fits is enough.
  if (state.previous_view >= 0 && static_cast<std::size_t>(state.previous_view) >= of_view.size())
    of_view.resize(static_cast<std::size_t>(state.previous_view) + 1);
  experiences_ = state.experiences;
  experiences_of_view_ = std::move(of_view);
  current_ = state.current;
  previous_view_ = state.previous_view;
}

// long: OpenRatSLAM's one decision read top to bottom (no view, no experience, stay, the
// nearest other experience through the gate, else a new one).
ExperienceAction ExperienceActionSelector::select(const PoseCellPose& best, int view_id,
                                                  double view_delta_th_cells,
                                                  const LoopLinkGate& gate, int anchor) {
  if (!std::isfinite(best.x) || !std::isfinite(best.y) || !std::isfinite(best.th) ||
      !std::isfinite(view_delta_th_cells))
    throw std::invalid_argument("ExperienceActionSelector::select: pose is not finite");

  ExperienceAction action;
  action.src_id = current_;
  if (view_id < 0) return action;  // no view cell yet: nothing to anchor an experience to

  const bool view_changed = view_id != previous_view_;
  previous_view_ = view_id;
  action.relative_rad = view_delta_th_cells * kTwoPi / params_.pc_dim_th;
  if (static_cast<std::size_t>(view_id) >= experiences_of_view_.size())
    experiences_of_view_.resize(static_cast<std::size_t>(view_id) + 1);

  auto create_node = [&]() {
    const int id = static_cast<int>(experiences_.size());
    experiences_.push_back({best, view_id});
    experiences_of_view_[view_id].push_back(id);
    current_ = id;
    action.type = ExperienceActionType::kCreateNode;
    action.dest_id = id;
    return action;
  };

  if (experiences_.empty()) return create_node();

  const PoseCellPose corrected = heading_corrected(best, view_delta_th_cells);

  // A place named by the matched frame: no pose-cell distance is asked (the packet may be far,
  // or the view cell may name many places); only the gate can refuse a link to it.
  if (anchor >= 0 && static_cast<std::size_t>(anchor) < experiences_.size()) {
    if (anchor == current_) return action;  // kNone: still there
    if (current_ < 0 || !gate || gate(anchor)) {
      action.type =
          current_ >= 0 ? ExperienceActionType::kCreateEdge : ExperienceActionType::kSetNode;
      current_ = anchor;
      action.dest_id = anchor;
      return action;
    }
  }

  const std::vector<int>& candidates = experiences_of_view_[view_id];
  if (candidates.empty()) return create_node();

  const double threshold = params_.exp_delta_pc_threshold;
  if (current_ >= 0) {
    const double delta_pc = distance(corrected, experiences_[current_].pose);
    if (!(delta_pc > threshold || view_changed)) return action;  // kNone
  }

  // Nearest other experience of this view; the current one is excluded (we are leaving it).
  auto [nearest, nearest_delta] = nearest_of_view(corrected, view_id, current_);
  // Detached there is no link to gate: a recognised place only switches (below).
  if (gate && current_ >= 0 && nearest >= 0 && nearest_delta < threshold && !gate(nearest)) {
    // Rejected: the next nearest within the threshold, in the same order, until one passes.
    std::vector<std::pair<double, int>> within;
    for (int id : candidates) {
      if (id == current_ || id == nearest) continue;
      const double d = distance(corrected, experiences_[id].pose);
      if (d < threshold) within.emplace_back(d, id);
    }
    std::stable_sort(within.begin(), within.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    nearest = -1;
    for (const auto& [d, id] : within)
      if (gate(id)) {
        nearest = id;
        nearest_delta = d;
        break;
      }
  }
  if (nearest >= 0 && nearest_delta < threshold) {
    // Detached (detach()), there is no experience to link from: only switch.
    action.type =
        current_ >= 0 ? ExperienceActionType::kCreateEdge : ExperienceActionType::kSetNode;
    current_ = nearest;
    action.dest_id = nearest;
    return action;
  }
  return create_node();
}

void ExperienceActionSelector::detach() {
  current_ = -1;
  previous_view_ = -1;
}

}  // namespace ratslam
