// ExperienceMapSink: the final experience map as experience_map.json, experiences.csv and
// links.csv (io/experience_map_io.hpp).
#pragma once

#include "io/experience_map_io.hpp"
#include "pipeline/frame_sink.hpp"

namespace ratslam {

class ExperienceMapSink final : public FrameSink {
 public:
  void add(const FrameEvent&) override {}
  void finish(const RatSlamSystem& system, const std::filesystem::path& out) override {
    const ExperienceMap& map = system.experience_map();
    write_experience_map_json(map, (out / "experience_map.json").string());
    write_experience_map_csv(map, (out / "experiences.csv").string(), (out / "links.csv").string());
  }
};

}  // namespace ratslam
