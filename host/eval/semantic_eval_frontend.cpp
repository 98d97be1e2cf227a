#include "eval/semantic_eval_frontend.hpp"

#include <opencv2/imgproc.hpp>
#include <utility>
#include <vector>

#include "slam/view_template_encoder.hpp"

namespace ratslam::eval {
namespace {

class SemanticFrontEnd final : public EvalFrontEnd {
 public:
  SemanticFrontEnd(const SystemConfig& config, detection::DetectorOptions detector,
                   const frontends::SemanticParams& params)
      : view_(config.view),
        params_((params.validate(), params)),
        detector_options_(std::move(detector)),
        detector_(detection::make_detector(detector_options_)),
        encoder_(config.view) {}

  std::string name() const override {
    return detector_options_.kind == "none" ? "semantic_nolabels" : "semantic";
  }

  void add_frame(const cv::Mat& image) override {
    cv::Mat bgr = image;
    if (image.channels() == 1) cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
    frames_.push_back({encoder_.encode(bgr, ChannelOrder::kBGR),
                       detector_->detect(bgr, frames_.size()), bgr.size()});
  }

  std::vector<ViewMatch> replay(double threshold, const std::vector<bool>* skip) const override {
    ViewTemplateParams view = view_;
    view.vt_match_threshold = threshold;
    frontends::SemanticViewCells cells(view, params_, nullptr);
    std::vector<ViewMatch> matches;
    matches.reserve(frames_.size());
    for (std::size_t k = 0; k < frames_.size(); ++k) {
      const Frame& f = frames_[k];
      matches.push_back(replay_skips(skip, k) ? ViewMatch{}
                                              : cells.process_template(f.templ, f.boxes, f.size));
    }
    return matches;
  }

  std::unique_ptr<ViewCells> make_view_cells(const SystemConfig& config,
                                             double threshold) const override {
    ViewTemplateParams view = config.view;
    view.vt_match_threshold = threshold;
    return std::make_unique<frontends::SemanticViewCells>(
        view, params_,
        std::shared_ptr<detection::ObjectDetector>(detection::make_detector(detector_options_)));
  }

  double configured_threshold() const override { return view_.vt_match_threshold; }

 private:
  struct Frame {
    ViewTemplate templ;
    std::vector<detection::Detection> boxes;
    cv::Size size;
  };
  ViewTemplateParams view_;
  frontends::SemanticParams params_;
  detection::DetectorOptions detector_options_;
  std::unique_ptr<detection::ObjectDetector> detector_;
  ViewTemplateEncoder encoder_;
  std::vector<Frame> frames_;
};

}  // namespace

std::unique_ptr<EvalFrontEnd> make_semantic_eval_frontend(
    const SystemConfig& config, const detection::DetectorOptions& detector,
    const frontends::SemanticParams& params) {
  return std::make_unique<SemanticFrontEnd>(config, detector, params);
}

}  // namespace ratslam::eval
