#include "eval/preprocessed_eval_frontend.hpp"

#include <utility>

#include "frontends/preprocessed_view_cells.hpp"
#include "sequence_matching/distance_column_store.hpp"
#include "slam/view_template_encoder.hpp"
#include "slam/view_template_matcher.hpp"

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
        encoder_(config.view),
        distances_(template_layout(config.view),
                   engine::create_backend(engine::BackendKind::kCpu)) {}

  std::string name() const override { return name_; }

  void add_frame(const cv::Mat& image) override {
    templates_.push_back(encoder_.encode(preprocess_(image), ChannelOrder::kBGR));
    distances_.append_bytes(ViewTemplateMatcher::quantise(templates_.back().pixels).data(), 1);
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

  bool ranks() const override { return true; }
  // The template matcher's own distance (mean |difference| per pixel, best over the shifts, on
  // the 8-bit templates it stores), against every earlier frame's template, not only the kept
  // templates: computed here, only when asked, so a sequence front end over this one pays nothing.
  std::vector<float> last_frame_distances() const override {
    if (templates_.size() < 2) return {};
    std::vector<float> column(templates_.size());
    distances_.column({ViewTemplateMatcher::quantise(templates_.back().pixels), {}}, column.data());
    column.pop_back();  // itself
    return column;
  }

 private:
  static sequence_matching::DescriptorLayout template_layout(const ViewTemplateParams& view) {
    sequence_matching::DescriptorLayout layout;
    layout.bytes = true;
    layout.sad_shape = sad_shape_of(view);
    return layout;
  }

  std::string name_;
  PreprocessorMaker make_preprocessor_;
  frontends::Preprocessor preprocess_;
  ViewTemplateParams params_;
  ViewTemplateEncoder encoder_;
  std::vector<ViewTemplate> templates_;
  mutable sequence_matching::DistanceColumnStore distances_;  // every frame's template
};

}  // namespace

std::unique_ptr<EvalFrontEnd> make_preprocessed_eval_frontend(const std::string& name,
                                                              PreprocessorMaker make_preprocessor,
                                                              const SystemConfig& config) {
  return std::make_unique<PreprocessedFrontEnd>(name, std::move(make_preprocessor), config);
}

}  // namespace ratslam::eval
