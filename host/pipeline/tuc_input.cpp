#include "pipeline/tuc_input.hpp"

#include <spdlog/spdlog.h>

#include <memory>
#include <sstream>

#include "io/frame_source.hpp"

namespace ratslam {
namespace {

// One frame per time, without an image: the view cells of map-only data do not look at it.
class BlankFrames final : public FrameSource {
 public:
  explicit BlankFrames(std::vector<double> times) : times_(std::move(times)) {}
  bool next(Frame& frame) override {
    if (next_ >= times_.size()) return false;
    std::ostringstream name;
    name.precision(17);
    name << "t=" << times_[next_];
    frame.image = cv::Mat();
    frame.index = next_++;
    frame.name = name.str();
    frame.segment = 0;
    return true;
  }
  long long size() const override { return static_cast<long long>(times_.size()); }

 private:
  std::vector<double> times_;
  std::size_t next_ = 0;
};

}  // namespace

void use_tuc_dataset(const TucDataset& data, const std::string& source_name,
                     const frontends::LoopCandidateParams& loops, SequenceInput& input,
                     RunOptions& options) {
  loops.validate();
  if (data.odometry.size() < 2)
    throw InputError(source_name + ": needs at least two odom2 lines, has " +
                     std::to_string(data.odometry.size()));
  std::vector<double> times;
  input.odometry_samples.clear();
  for (const TucOdometry& o : data.odometry) {
    times.push_back(o.time);
    input.odometry_samples.push_back({o.time, o.vx, o.omega});
  }
  input.odometry_samples_source = source_name;
  input.frame_source = [times] { return std::make_unique<BlankFrames>(times); };
  const std::vector<TucLoopCandidate> candidates = data.loops;
  options.make_view_cells = [times, candidates, loops, source_name](const SystemConfig&) {
    auto cells = std::make_unique<frontends::LoopCandidateViewCells>(times, candidates, loops);
    spdlog::info(
        "{}: {} loop candidates, {} frames re-activate an earlier view (similarity >= {}); {} "
        "candidates outside the odometry's frames unused",
        source_name, candidates.size(), cells->matched_frames(), loops.threshold,
        cells->unused_candidates());
    return cells;
  };
  options.front_end = "tuc_loops";
  std::ostringstream settings;
  settings << "loop_threshold = " << loops.threshold << "\nview_period_s = " << loops.view_period_s
           << "\n";
  options.front_end_settings = settings.str();
}

}  // namespace ratslam
