// Front ends under evaluation. A front end sees every frame once (add_frame) and can then replay
// its view cells' matching decisions at any match threshold, exactly as a run with
// vt_match_threshold = t would make them: template creation depends on the threshold, so each
// threshold replays the whole sequence from an empty template store. Encoding does not depend on
// the threshold, so it happens once. Each front end's own is made by its entry in
// registry/frontend_registry.cpp (by name: eval::make_eval_frontend there).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "slam/view_cells.hpp"
#include "slam/view_match.hpp"

namespace ratslam::eval {

class EvalFrontEnd {
 public:
  virtual ~EvalFrontEnd() = default;
  //! The front end's name as given to --frontend.
  virtual std::string name() const = 0;
  //! Takes the next frame of the stream (8-bit BGR or grey, as the frame source gives it).
  virtual void add_frame(const cv::Mat& image) = 0;
  //! The frames added from now on are another traversal (the next folder), as the full run's
  //! frame loop tells the system (RatSlamSystem::begin_traversal); only sequence front ends act.
  virtual void begin_traversal() {}
  //! One decision per frame added so far, made by fresh view cells at `threshold`.
  std::vector<ViewMatch> replay(double threshold) const { return replay(threshold, nullptr); }
  //! The same, but frames k with (*skip)[k] never reach the view cells (a sequence match decided
  //! them: SequenceEvalFrontEnd) and get a default ViewMatch; skip null or of size frames.
  virtual std::vector<ViewMatch> replay(double threshold, const std::vector<bool>* skip) const = 0;
  //! What the full run's view cells at `threshold` hand to the pose cells and the map: replay's
  //! decisions, except that sequence view cells hand on only the matches as unique as the map's
  //! thresholds ask ([sequence] map_uniqueness_threshold*) and leave the others to the front end.
  virtual std::vector<ViewMatch> replay_handed_over(double threshold) const {
    return replay(threshold);
  }
  //! View cells for a full RatSLAM run at `threshold` (same decisions as replay).
  virtual std::unique_ptr<ViewCells> make_view_cells(const SystemConfig& config,
                                                     double threshold) const = 0;
  //! The threshold the configuration itself uses.
  virtual double configured_threshold() const = 0;

  //! Whether the front end ranks earlier frames (last_frame_distances), for Recall@N.
  virtual bool ranks() const { return false; }
  //! The newest added frame's distance to every earlier frame (size: frames added - 1; lower is
  //! more alike; +infinity: not ranked), in the units the front end decides by: Recall@N's ranked
  //! list (eval/recall_at_n.hpp). Empty when the front end does not rank.
  virtual std::vector<float> last_frame_distances() const { return {}; }
};

//! Whether replay's frame k is skipped (skip may be null).
inline bool replay_skips(const std::vector<bool>* skip, std::size_t k) {
  return skip && (*skip)[k];
}

}  // namespace ratslam::eval
