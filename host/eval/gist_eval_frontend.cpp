#include "eval/gist_eval_frontend.hpp"

#include <string>
#include <vector>

namespace ratslam::eval {
namespace {

class GistEvalFrontEnd final : public EvalFrontEnd {
 public:
  explicit GistEvalFrontEnd(const frontends::GsomParams& params)
      : params_(params), gist_(params.gist) {
    params_.validate();
  }

  std::string name() const override { return "gist"; }

  void add_frame(const cv::Mat& image) override {
    std::vector<float> v = gist_.compute(image, ChannelOrder::kBGR);
    frontends::normalise_l2(v);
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

 private:
  frontends::GsomParams params_;
  frontends::GistDescriptor gist_;
  std::vector<std::vector<float>> descriptors_;
};

}  // namespace

std::unique_ptr<EvalFrontEnd> make_gist_eval_frontend(const frontends::GsomParams& params) {
  return std::make_unique<GistEvalFrontEnd>(params);
}

}  // namespace ratslam::eval
