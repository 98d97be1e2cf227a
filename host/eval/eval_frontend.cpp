#include "eval/eval_frontend.hpp"

#include <stdexcept>

#include "slam/view_template_encoder.hpp"

namespace ratslam::eval {
namespace {

class RawFrontEnd final : public EvalFrontEnd {
 public:
  explicit RawFrontEnd(const SystemConfig& config) : params_(config.view), encoder_(config.view) {}

  std::string name() const override { return "raw"; }

  void add_frame(const cv::Mat& image) override {
    templates_.push_back(encoder_.encode(image, ChannelOrder::kBGR));
  }

  std::vector<ViewMatch> replay(double threshold) const override {
    ViewTemplateParams params = params_;
    params.vt_match_threshold = threshold;
    TemplateViewCells cells(params);
    std::vector<ViewMatch> matches;
    matches.reserve(templates_.size());
    for (const ViewTemplate& t : templates_) matches.push_back(cells.process_template(t));
    return matches;
  }

  std::unique_ptr<ViewCells> make_view_cells(const SystemConfig& config,
                                             double threshold) const override {
    ViewTemplateParams params = config.view;
    params.vt_match_threshold = threshold;
    return std::make_unique<TemplateViewCells>(params);
  }

  double configured_threshold() const override { return params_.vt_match_threshold; }

 private:
  ViewTemplateParams params_;
  ViewTemplateEncoder encoder_;
  std::vector<ViewTemplate> templates_;
};

}  // namespace

std::vector<std::string> eval_frontend_names() { return {"raw"}; }

std::unique_ptr<EvalFrontEnd> make_eval_frontend(const std::string& name,
                                                 const SystemConfig& config) {
  if (name == "raw") return std::make_unique<RawFrontEnd>(config);
  std::string valid;
  for (const auto& n : eval_frontend_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown front end '" + name + "' (valid: " + valid + ")");
}

}  // namespace ratslam::eval
