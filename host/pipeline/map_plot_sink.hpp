// MapPlotSink: map.png (experiences, links, placed objects, and the aligned ground truth when
// the run has one) and templates.png (which template each frame matched, restored frames
// included) (io/plots.hpp).
#pragma once

#include <vector>

#include "io/plots.hpp"
#include "pipeline/frame_sink.hpp"
#include "pipeline/trajectory_sink.hpp"

namespace ratslam {

class MapPlotSink final : public FrameSink {
 public:
  //! trajectory: the run's TrajectorySink, finished before this one; null: no ground truth.
  explicit MapPlotSink(const TrajectorySink* trajectory = nullptr) : trajectory_(trajectory) {}
  void add(const FrameEvent& event) override { replay(*event.mapped); }
  void replay(const FrameResult& result) override {
    template_points_.push_back({result.frame, result.view.id, result.view.is_new});
  }
  void finish(const RatSlamSystem& system, const std::filesystem::path& out) override {
    const ExperienceMap& map = system.experience_map();
    write_experience_map_png(
        map.experiences(), map.links(), (out / "map.png").string(), 800, plotted_objects(map),
        trajectory_ ? trajectory_->truth_in_map() : std::vector<PlottedPoint>{});
    write_template_plot_png(template_points_, (out / "templates.png").string());
  }

 private:
  const TrajectorySink* trajectory_;
  std::vector<TemplatePoint> template_points_;
};

}  // namespace ratslam
