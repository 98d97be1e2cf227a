#include "eval/gist_eval_frontend.hpp"

#include <string>
#include <vector>

#include "sequence_matching/distance_column_store.hpp"

namespace ratslam::eval {
namespace {

class GistEvalFrontEnd final : public EvalFrontEnd {
 public:
  explicit GistEvalFrontEnd(const frontends::GsomParams& params)
      : params_((params.validate(), params)),
        gist_(params.gist),
        distances_(gist_layout(gist_.dimension()),
                   engine::create_backend(engine::BackendKind::kCpu)) {}

  std::string name() const override { return "gist"; }

  void add_frame(const cv::Mat& image) override {
    std::vector<float> v = gist_.compute(image, ChannelOrder::kBGR);
    frontends::normalise_l2(v);
    distances_.append_values(v.data(), 1);
    descriptors_.push_back(std::move(v));
  }

  std::vector<ViewMatch> replay(double threshold, const std::vector<bool>* skip) const override {
    frontends::GsomParams p = params_;
    p.novelty_threshold = threshold;
    frontends::GsomViewCells cells(p);
    std::vector<ViewMatch> matches;
    matches.reserve(descriptors_.size());
    for (std::size_t k = 0; k < descriptors_.size(); ++k)
      matches.push_back(replay_skips(skip, k) ? ViewMatch{}
                                              : cells.process_descriptor(descriptors_[k]));
    return matches;
  }

  std::unique_ptr<ViewCells> make_view_cells(const SystemConfig& /*config*/,
                                             double threshold) const override {
    frontends::GsomParams p = params_;
    p.novelty_threshold = threshold;
    return std::make_unique<frontends::GsomViewCells>(p);
  }

  double configured_threshold() const override { return params_.novelty_threshold; }

  bool ranks() const override { return true; }
  // L2 distance between the unit descriptors (the GSOM's novelty measure is its square, against
  // neurons rather than frames), against every earlier frame.
  std::vector<float> last_frame_distances() const override {
    if (descriptors_.size() < 2) return {};
    std::vector<float> column(descriptors_.size());
    distances_.column({{}, descriptors_.back()}, column.data());
    column.pop_back();  // itself
    return column;
  }

 private:
  static sequence_matching::DescriptorLayout gist_layout(std::size_t dimension) {
    sequence_matching::DescriptorLayout layout;
    layout.bytes = false;
    layout.dimension = dimension;
    return layout;
  }

  frontends::GsomParams params_;
  frontends::GistDescriptor gist_;
  std::vector<std::vector<float>> descriptors_;
  mutable sequence_matching::DistanceColumnStore distances_;  // every frame's descriptor
};

}  // namespace

std::unique_ptr<EvalFrontEnd> make_gist_eval_frontend(const frontends::GsomParams& params) {
  return std::make_unique<GistEvalFrontEnd>(params);
}

}  // namespace ratslam::eval
