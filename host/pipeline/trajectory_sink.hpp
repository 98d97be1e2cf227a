// TrajectorySink: the run's metric accuracy against ground truth (`--trajectory-gt`): records
// the trajectories frame by frame (pipeline/trajectory_recorder.hpp), and at the end computes
// their ATE and writes trajectory.csv. The map plot draws the aligned ground truth from it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "eval/trajectory_error.hpp"
#include "io/plots.hpp"
#include "pipeline/frame_sink.hpp"
#include "pipeline/trajectory_recorder.hpp"

namespace ratslam {

class TrajectorySink final : public FrameSink {
 public:
  //! Reads the ground truth now, so that a bad file stops the run before anything is written.
  //! time_origin: the input's clock at frame 0 (MotionSource::start_time).
  TrajectorySink(const std::string& ground_truth, const eval::TrajectoryErrorParams& params,
                 double time_origin);
  void add(const FrameEvent& event) override;
  void finish(const RatSlamSystem& system, const std::filesystem::path& out) override;

  //! After finish: the three errors.
  const std::optional<TrajectoryAccuracy>& accuracy() const { return accuracy_; }
  //! After finish: the ground truth at each compared time, moved into the final map's frame.
  std::vector<PlottedPoint> truth_in_map() const;

 private:
  std::string ground_truth_name_;
  eval::TrajectoryErrorParams params_;
  std::vector<eval::TimedPosition> truth_;
  TrajectoryRecorder recorder_;
  std::optional<TrajectoryAccuracy> accuracy_;
};

}  // namespace ratslam
