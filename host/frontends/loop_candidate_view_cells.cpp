#include "frontends/loop_candidate_view_cells.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/parameter_check.hpp"

namespace ratslam::frontends {

void LoopCandidateParams::validate() const {
  check_range("loop_threshold", threshold, 0.0, 1.0);
  check_range("view_period_s", view_period_s, 0.0, 1e9);
}

LoopCandidateViewCells::LoopCandidateViewCells(std::vector<double> frame_times,
                                               const std::vector<TucLoopCandidate>& candidates,
                                               const LoopCandidateParams& params)
    : frame_times_(std::move(frame_times)), view_period_s_(params.view_period_s) {
  params.validate();
  if (frame_times_.empty()) throw std::invalid_argument("loop-candidate view cells need frames");
  for (std::size_t f = 1; f < frame_times_.size(); ++f)
    if (!(frame_times_[f] > frame_times_[f - 1]))
      throw std::invalid_argument("frame " + std::to_string(f) + "'s time does not increase");
  match_of_frame_.assign(frame_times_.size(), -1);
  match_similarity_.assign(frame_times_.size(), -1.0);
  // Frame f covers (t_{f-1}, t_f] (frame 0 everything up to t_0): the first frame at or after a
  // time is the one that time falls in.
  auto frame_at = [&](double t) {
    return static_cast<std::size_t>(std::lower_bound(frame_times_.begin(), frame_times_.end(), t) -
                                    frame_times_.begin());
  };
  for (const TucLoopCandidate& c : candidates) {
    if (!(c.similarity >= params.threshold)) continue;
    const std::size_t f = frame_at(c.t1);
    const std::size_t earlier = frame_at(c.t2);
    if (f >= frame_times_.size() || earlier >= f) {
      ++unused_;  // after the last frame, or no earlier frame to return to
      continue;
    }
    if (c.similarity > match_similarity_[f]) {
      match_similarity_[f] = c.similarity;
      match_of_frame_[f] = static_cast<long long>(earlier);
    }
  }
  for (long long m : match_of_frame_) matched_frames_ += m >= 0 ? 1 : 0;
}

ViewMatch LoopCandidateViewCells::next(bool learn) {
  const std::size_t f = view_of_frame_.size();
  if (f >= frame_times_.size())
    throw std::out_of_range("loop-candidate view cells: frame " + std::to_string(f) +
                            " is past the last frame time");
  ViewMatch match;
  const long long earlier = match_of_frame_[f];
  if (earlier >= 0 && view_of_frame_[static_cast<std::size_t>(earlier)] >= 0) {
    match.id = view_of_frame_[static_cast<std::size_t>(earlier)];
    match.error = 1.0 - match_similarity_[f];  // a distance, as the image front ends report
  } else if (!view_of_frame_.empty() && view_of_frame_.back() >= 0 &&
             frame_times_[f] - frame_times_[cell_frames_[view_of_frame_.back()]] < view_period_s_) {
    match.id = view_of_frame_.back();  // still the same view: no new place yet
    match.error = 0.0;
  } else if (learn) {
    match.id = static_cast<int>(cell_frames_.size());
    match.is_new = true;
    cell_frames_.push_back(f);
  }
  view_of_frame_.push_back(match.id);
  return match;
}

ViewMatch LoopCandidateViewCells::process(const cv::Mat&, ChannelOrder) { return next(true); }

ViewMatch LoopCandidateViewCells::recognise(const cv::Mat&, ChannelOrder) { return next(false); }

namespace {
void put(std::vector<std::uint8_t>& out, unsigned long long value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}
unsigned long long get(const std::vector<std::uint8_t>& in, std::size_t at, int bytes) {
  unsigned long long value = 0;
  for (int i = 0; i < bytes; ++i) value |= static_cast<unsigned long long>(in[at + i]) << (8 * i);
  return value;
}
}  // namespace

ViewCellsState LoopCandidateViewCells::state(std::size_t first) const {
  ViewCellsState s;
  s.kind = "loop_candidates";
  s.first = first;
  for (std::size_t i = first; i < cell_frames_.size(); ++i) {
    s.records.emplace_back();
    put(s.records.back(), cell_frames_[i], 8);
  }
  for (int view : view_of_frame_) put(s.front_end, static_cast<std::uint32_t>(view), 4);
  return s;
}

void LoopCandidateViewCells::restore(const ViewCellsState& state) {
  cell_frames_.clear();
  view_of_frame_.clear();
  if (state.kind != "loop_candidates")
    throw std::invalid_argument("saved view cells are '" + state.kind +
                                "', not loop-candidate view cells");
  if (state.first != 0 || state.front_end.size() % 4 != 0 ||
      state.front_end.size() / 4 > frame_times_.size())
    throw std::invalid_argument("saved loop-candidate view cells do not fit this input");
  std::vector<std::size_t> cells;
  for (const auto& record : state.records) {
    if (record.size() != 8) throw std::invalid_argument("saved view cell record is not 8 bytes");
    cells.push_back(static_cast<std::size_t>(get(record, 0, 8)));
  }
  std::vector<int> views;
  for (std::size_t at = 0; at < state.front_end.size(); at += 4) {
    const int view = static_cast<int>(static_cast<std::uint32_t>(get(state.front_end, at, 4)));
    if (view < -1 || view >= static_cast<int>(cells.size()))
      throw std::invalid_argument("saved frame view " + std::to_string(view) + " is not a cell");
    views.push_back(view);
  }
  cell_frames_ = std::move(cells);
  view_of_frame_ = std::move(views);
}

}  // namespace ratslam::frontends
