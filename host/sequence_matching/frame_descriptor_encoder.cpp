// The descriptor encoders of the front ends that sequence matching runs over.
#include "sequence_matching/frame_descriptor_encoder.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "frontends/gist_descriptor.hpp"
#include "frontends/gsom_view_cells.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "slam/view_template_matcher.hpp"

namespace ratslam::sequence_matching {
namespace {

// raw, hsi, ft: the front end's pre-processing, then OpenRatSLAM's template encoding.
class TemplateDescriptorEncoder final : public FrameDescriptorEncoder {
 public:
  TemplateDescriptorEncoder(const std::string& frontend, const SystemConfig& config)
      : preprocess_(frontends::make_preprocessor(frontend, config)),
        identity_(frontend == "raw"),
        encoder_(config.view) {
    layout_.bytes = true;
    layout_.sad_shape = sad_shape_of(config.view);
  }
  const DescriptorLayout& layout() const override { return layout_; }
  FrameDescriptor encode(const cv::Mat& image, ChannelOrder order) const override {
    FrameDescriptor d;
    if (identity_) {
      d.bytes = ViewTemplateMatcher::quantise(encoder_.encode(image, order).pixels);
    } else {
      d.bytes = ViewTemplateMatcher::quantise(
          encoder_.encode(preprocess_(to_bgr(image, order)), ChannelOrder::kBGR).pixels);
    }
    return d;
  }

 private:
  static cv::Mat to_bgr(const cv::Mat& image, ChannelOrder order) {
    cv::Mat bgr = image;
    if (order == ChannelOrder::kRGB && image.channels() == 3)
      cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
    else if (image.channels() == 4)
      cv::cvtColor(image, bgr,
                   order == ChannelOrder::kRGB ? cv::COLOR_RGBA2BGR : cv::COLOR_BGRA2BGR);
    return bgr;
  }

  frontends::Preprocessor preprocess_;
  bool identity_;
  ViewTemplateEncoder encoder_;
  DescriptorLayout layout_;
};

// gist: the GSOM's input, an L2-normalised Gist descriptor.
class GistDescriptorEncoder final : public FrameDescriptorEncoder {
 public:
  explicit GistDescriptorEncoder(const frontends::GistParams& params) : gist_(params) {
    layout_.bytes = false;
    layout_.dimension = gist_.dimension();
  }
  const DescriptorLayout& layout() const override { return layout_; }
  FrameDescriptor encode(const cv::Mat& image, ChannelOrder order) const override {
    FrameDescriptor d;
    d.values = gist_.compute(image, order);
    frontends::normalise_l2(d.values);
    return d;
  }

 private:
  frontends::GistDescriptor gist_;
  DescriptorLayout layout_;
};

}  // namespace

std::vector<std::string> sequence_frontend_names() { return {"raw", "hsi", "ft", "gist"}; }

std::unique_ptr<FrameDescriptorEncoder> make_frame_descriptor_encoder(const std::string& frontend,
                                                                      const SystemConfig& config) {
  if (frontend == "gist")
    return std::make_unique<GistDescriptorEncoder>(frontends::GsomParams{}.gist);
  if (frontend == "raw" || frontend == "hsi" || frontend == "ft")
    return std::make_unique<TemplateDescriptorEncoder>(frontend, config);
  throw std::invalid_argument("sequence matching: front end '" + frontend +
                              "' has no sequence descriptor (valid: raw, hsi, ft, gist)");
}

}  // namespace ratslam::sequence_matching
