// LocalisationCsvSink: localisation.csv, one row per frame of `ratslam localise`:
// frame,time,template_id,match_error,experience_id,pose_cell_distance,pc_x,pc_y,pc_th,map_x,
// map_y,map_th (-1 / inf where nothing was recognised).
#pragma once

#include <string>

#include "io/atomic_file.hpp"
#include "pipeline/frame_sink.hpp"

namespace ratslam {

class LocalisationCsvSink final : public FrameSink {
 public:
  explicit LocalisationCsvSink(const std::string& path);
  void add(const FrameEvent& event) override;
  void finish(const RatSlamSystem&, const std::filesystem::path&) override { csv_.commit(); }

 private:
  AtomicFile csv_;
};

}  // namespace ratslam
