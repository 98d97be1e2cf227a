#include "frontends/preprocessed_view_cells.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

#include "frontends/ft_saliency.hpp"
#include "frontends/hsi_preprocessor.hpp"
#include "slam/view_template_encoder.hpp"

namespace ratslam::frontends {

Preprocessor make_preprocessor(const std::string& name, const SystemConfig& config) {
  if (name == "hsi") {
    auto stage = std::make_shared<HsiPreprocessor>(config.hsi);
    return [stage](const cv::Mat& bgr) { return stage->apply(bgr); };
  }
  if (name == "ft") return [](const cv::Mat& bgr) { return ft_saliency(bgr); };
  if (name == "raw") return [](const cv::Mat& bgr) { return bgr; };
  throw std::invalid_argument("unknown preprocessor '" + name + "' (valid: raw, hsi, ft)");
}

PreprocessedViewCells::PreprocessedViewCells(Preprocessor preprocess,
                                             const ViewTemplateParams& params,
                                             std::shared_ptr<engine::ComputeBackend> backend)
    : preprocess_(std::move(preprocess)), cells_(params, std::move(backend)) {}

cv::Mat PreprocessedViewCells::preprocessed(const cv::Mat& image, ChannelOrder order) const {
  cv::Mat bgr = image;
  if (order == ChannelOrder::kRGB && image.channels() == 3)
    cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  else if (image.channels() == 4)
    cv::cvtColor(image, bgr, order == ChannelOrder::kRGB ? cv::COLOR_RGBA2BGR : cv::COLOR_BGRA2BGR);
  return preprocess_(bgr);
}

ViewMatch PreprocessedViewCells::process(const cv::Mat& image, ChannelOrder order) {
  return cells_.process(preprocessed(image, order), ChannelOrder::kBGR);
}

ViewMatch PreprocessedViewCells::recognise(const cv::Mat& image, ChannelOrder order) {
  return cells_.recognise(preprocessed(image, order), ChannelOrder::kBGR);
}

namespace {

class PreprocessedFrontEnd final : public eval::EvalFrontEnd {
 public:
  PreprocessedFrontEnd(std::string name, const SystemConfig& config)
      : name_(std::move(name)),
        preprocess_(make_preprocessor(name_, config)),
        params_(config.view),
        encoder_(config.view) {}

  std::string name() const override { return name_; }

  void add_frame(const cv::Mat& image) override {
    templates_.push_back(encoder_.encode(preprocess_(image), ChannelOrder::kBGR));
  }

  std::vector<ViewMatch> replay(double threshold, const std::vector<bool>* skip) const override {
    ViewTemplateParams params = params_;
    params.vt_match_threshold = threshold;
    TemplateViewCells cells(params);
    std::vector<ViewMatch> matches;
    matches.reserve(templates_.size());
    for (std::size_t k = 0; k < templates_.size(); ++k)
      matches.push_back(eval::replay_skips(skip, k) ? ViewMatch{}
                                                    : cells.process_template(templates_[k]));
    return matches;
  }

  std::unique_ptr<ViewCells> make_view_cells(const SystemConfig& config,
                                             double threshold) const override {
    ViewTemplateParams params = config.view;
    params.vt_match_threshold = threshold;
    return std::make_unique<PreprocessedViewCells>(make_preprocessor(name_, config), params);
  }

  double configured_threshold() const override { return params_.vt_match_threshold; }

 private:
  std::string name_;
  Preprocessor preprocess_;
  ViewTemplateParams params_;
  ViewTemplateEncoder encoder_;
  std::vector<ViewTemplate> templates_;
};

}  // namespace

std::unique_ptr<eval::EvalFrontEnd> make_preprocessed_eval_frontend(const std::string& name,
                                                                    const SystemConfig& config) {
  return std::make_unique<PreprocessedFrontEnd>(name, config);
}

}  // namespace ratslam::frontends
