// OpenRatSlamExportSink: OpenRatSLAM's vt_id.dat, em_id.dat, pose.dat and map.dat
// (io/openratslam_export.hpp), frame by frame and with map snapshots every period.
#pragma once

#include <string>

#include "io/openratslam_export.hpp"
#include "pipeline/frame_sink.hpp"

namespace ratslam {

class OpenRatSlamExportSink final : public FrameSink {
 public:
  OpenRatSlamExportSink(const std::string& out_dir, double map_period_s)
      : exporter_(out_dir, map_period_s) {}
  void add(const FrameEvent& event) override {
    exporter_.add_frame(*event.mapped, event.system.experience_map());
  }
  void finish(const RatSlamSystem& system, const std::filesystem::path&) override {
    exporter_.commit(system.experience_map());
  }

 private:
  OpenRatSlamExporter exporter_;
};

}  // namespace ratslam
