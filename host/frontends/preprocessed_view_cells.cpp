#include "frontends/preprocessed_view_cells.hpp"

#include <opencv2/imgproc.hpp>
#include <utility>

#include "frontends/ft_saliency.hpp"
#include "frontends/hsi_preprocessor.hpp"

namespace ratslam::frontends {

Preprocessor hsi_preprocessor(const HsiPreprocessorParams& hsi) {
  auto stage = std::make_shared<HsiPreprocessor>(hsi);
  return [stage](const cv::Mat& bgr) { return stage->apply(bgr); };
}

Preprocessor ft_preprocessor() {
  return [](const cv::Mat& bgr) { return ft_saliency(bgr); };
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

ViewMatch PreprocessedViewCells::process_among(const cv::Mat& image, ChannelOrder order,
                                               const std::vector<int>& candidates) {
  return cells_.process_among(preprocessed(image, order), ChannelOrder::kBGR, candidates);
}

ViewMatch PreprocessedViewCells::recognise(const cv::Mat& image, ChannelOrder order) {
  return cells_.recognise(preprocessed(image, order), ChannelOrder::kBGR);
}

ViewMatch PreprocessedViewCells::recognise_among(const cv::Mat& image, ChannelOrder order,
                                                 const std::vector<int>& candidates) {
  return cells_.recognise_among(preprocessed(image, order), ChannelOrder::kBGR, candidates);
}

}  // namespace ratslam::frontends
