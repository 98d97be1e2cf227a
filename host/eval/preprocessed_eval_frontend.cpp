#include "eval/preprocessed_eval_frontend.hpp"

#include <utility>

#include "frontends/preprocessed_view_cells.hpp"
#include "slam/view_template_encoder.hpp"

namespace ratslam::eval {

namespace {

class PreprocessedFrontEnd final : public EvalFrontEnd {
 public:
  PreprocessedFrontEnd(std::string name, PreprocessorMaker make_preprocessor,
                       const SystemConfig& config)
      : name_(std::move(name)),
        make_preprocessor_(std::move(make_preprocessor)),
        preprocess_(make_preprocessor_(config)),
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
      matches.push_back(replay_skips(skip, k) ? ViewMatch{}
                                              : cells.process_template(templates_[k]));
    return matches;
  }

  std::unique_ptr<ViewCells> make_view_cells(const SystemConfig& config,
                                             double threshold) const override {
    ViewTemplateParams params = config.view;
    params.vt_match_threshold = threshold;
    return std::make_unique<frontends::PreprocessedViewCells>(make_preprocessor_(config), params);
  }

  double configured_threshold() const override { return params_.vt_match_threshold; }

 private:
  std::string name_;
  PreprocessorMaker make_preprocessor_;
  frontends::Preprocessor preprocess_;
  ViewTemplateParams params_;
  ViewTemplateEncoder encoder_;
  std::vector<ViewTemplate> templates_;
};

}  // namespace

std::unique_ptr<EvalFrontEnd> make_preprocessed_eval_frontend(const std::string& name,
                                                              PreprocessorMaker make_preprocessor,
                                                              const SystemConfig& config) {
  return std::make_unique<PreprocessedFrontEnd>(name, std::move(make_preprocessor), config);
}

}  // namespace ratslam::eval
