// FramesCsvSink: frames.csv, one row per frame of the whole run (io/frames_csv.hpp), restored
// frames included. Its file marks a completed run, so it finishes last.
#pragma once

#include <string>

#include "io/frames_csv.hpp"
#include "pipeline/frame_sink.hpp"

namespace ratslam {

class FramesCsvSink final : public FrameSink {
 public:
  explicit FramesCsvSink(const std::string& path) : csv_(path) {}
  void add(const FrameEvent& event) override { csv_.write(*event.mapped); }
  void replay(const FrameResult& result) override { csv_.write(result); }
  void finish(const RatSlamSystem&, const std::filesystem::path&) override { csv_.commit(); }

 private:
  FramesCsvWriter csv_;
};

}  // namespace ratslam
