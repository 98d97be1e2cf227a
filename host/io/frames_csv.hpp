// FramesCsvWriter: streams one row per processed frame to DIR/frames.csv (written under a
// temporary name; renamed into place by commit() when the run completes).
#pragma once

#include <string>

#include "io/atomic_file.hpp"
#include "slam/system.hpp"

namespace ratslam {

class FramesCsvWriter {
 public:
  //! Columns: frame,time,template_id,template_new,match_error,experience_id,pc_x,pc_y,pc_th,
  //! map_x,map_y,map_th,action. match_error is `inf` when no template was compared; action is
  //! the ExperienceActionType number (0 none, 1 create node, 2 create edge, 3 set node).
  explicit FramesCsvWriter(const std::string& path);
  void write(const FrameResult& result);
  void commit() { file_.commit(); }

 private:
  AtomicFile file_;
};

}  // namespace ratslam
