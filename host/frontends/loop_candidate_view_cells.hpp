// LoopCandidateViewCells: view cells for map-only data (the TUC set), where an external front end
// has already compared the images and hands over loop candidates `t1 t2 s` instead. Frame f (at
// time t_f, covering the interval (t_{f-1}, t_f]) is one step of the system; it makes a new view
// cell, unless a candidate with t1 in its interval and s >= threshold says it revisits the place
// of an earlier time t2: then it re-activates the view cell that was active at t2 (the frame whose
// interval holds t2). The pose cells and the experience map then decide about that match exactly
// as they decide about an image match: the view injects energy where it was learned, and the
// experience selector closes a loop only when the pose cells agree.
#pragma once

#include <cstddef>
#include <vector>

#include "io/tuc_dataset.hpp"
#include "slam/view_cells.hpp"

namespace ratslam::frontends {

struct LoopCandidateParams {
  //! Candidates with similarity >= this are taken as view matches, in [0, 1]; 1 takes only the
  //! perfect scores. Default chosen on TUC Lecture Hall (docs/results.md, "TUC SLAM").
  double threshold = 0.6;
  //! s, >= 0. 0: every frame without a match makes a new view cell (one place per odometry
  //! message). > 0: such a frame keeps the previous frame's cell while that cell is younger than
  //! this, as a camera's view stays until its next image (TUC's images came about every 2 s);
  //! places, and so experiences, are then that far apart instead of one per message. Default
  //! chosen on TUC Lecture Hall with the threshold.
  double view_period_s = 1.0;
  void validate() const;  //!< throws ParameterError
};

class LoopCandidateViewCells final : public ViewCells {
 public:
  //! frame_times: the time of each frame the system will step (s, strictly increasing, at least
  //! one); candidates: t1 non-decreasing as the reader gives them. Throws std::invalid_argument
  //! for frame times out of order, ParameterError for a bad threshold. Candidates whose t1 lies
  //! after the last frame, or whose t2 falls in t1's own frame, cannot act and are counted in
  //! unused_candidates().
  LoopCandidateViewCells(std::vector<double> frame_times,
                         const std::vector<TucLoopCandidate>& candidates,
                         const LoopCandidateParams& params);

  //! The next frame's match (the image is not looked at: map-only data has none). Throws
  //! std::out_of_range past the last frame time.
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override;
  std::size_t size() const override { return cell_frames_.size(); }
  //! As process, but a frame without a match reports id -1 and nothing is made.
  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override;

  //! kind "loop_candidates"; one record per cell: the frame that made it (8 bytes, little
  //! endian); front_end: the view cell of every frame processed so far (4 bytes each, -1 none).
  ViewCellsState state(std::size_t first = 0) const override;
  void restore(const ViewCellsState& state) override;

  //! Candidates taken (s >= threshold) that re-activate a view: at most one per frame (the most
  //! similar; the first in the file on a tie).
  std::size_t matched_frames() const { return matched_frames_; }
  std::size_t unused_candidates() const { return unused_; }
  //! For frame f, the earlier frame whose view it re-activates, or -1.
  const std::vector<long long>& match_of_frame() const { return match_of_frame_; }

 private:
  ViewMatch next(bool learn);

  std::vector<double> frame_times_;
  double view_period_s_ = 0.0;
  std::vector<long long> match_of_frame_;  //!< per frame: earlier frame it revisits, or -1
  std::vector<double> match_similarity_;   //!< per frame: that candidate's s
  std::vector<int> view_of_frame_;         //!< per processed frame: its view cell (-1: none)
  std::vector<std::size_t> cell_frames_;   //!< per view cell: the frame that made it
  std::size_t matched_frames_ = 0;
  std::size_t unused_ = 0;
};

}  // namespace ratslam::frontends
