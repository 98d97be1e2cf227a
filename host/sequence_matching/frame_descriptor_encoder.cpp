// The descriptor encoders of the front ends that sequence matching runs over.
#include "sequence_matching/frame_descriptor_encoder.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "frontends/gist_descriptor.hpp"
#include "slam/view_template_matcher.hpp"

namespace ratslam::sequence_matching {
namespace {

// raw, hsi, ft: the front end's pre-processing, then OpenRatSLAM's template encoding.
class TemplateDescriptorEncoder final : public FrameDescriptorEncoder {
 public:
  TemplateDescriptorEncoder(frontends::Preprocessor preprocess, const ViewTemplateParams& view)
      : preprocess_(std::move(preprocess)), identity_(!preprocess_), encoder_(view) {
    layout_.bytes = true;
    layout_.sad_shape = sad_shape_of(view);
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

// raw+gist, ...: every part's descriptor, bytes and floats each back to back in part order.
class FusedDescriptorEncoder final : public FrameDescriptorEncoder {
 public:
  FusedDescriptorEncoder(std::vector<std::unique_ptr<FrameDescriptorEncoder>> parts,
                         std::vector<double> weights)
      : parts_(std::move(parts)) {
    if (parts_.size() < 2)
      throw std::invalid_argument("a fused descriptor needs at least two front ends");
    for (const auto& p : parts_) {
      if (p->layout().fused())
        throw std::invalid_argument("a fused descriptor's part is itself fused");
      layout_.parts.push_back(p->layout());
    }
    if (!weights.empty()) {
      if (weights.size() != parts_.size())
        throw std::invalid_argument("a fused descriptor of " + std::to_string(parts_.size()) +
                                    " parts was given " + std::to_string(weights.size()) +
                                    " weights");
      double sum = 0.0;
      for (double w : weights) {
        if (!std::isfinite(w) || w < 0.0)
          throw std::invalid_argument("a fused descriptor's weight " + std::to_string(w) +
                                      " is not a finite number >= 0");
        sum += w;
      }
      if (sum <= 0.0) throw std::invalid_argument("a fused descriptor's weights are all 0");
      layout_.part_weights = std::move(weights);
    }
  }
  const DescriptorLayout& layout() const override { return layout_; }
  FrameDescriptor encode(const cv::Mat& image, ChannelOrder order) const override {
    FrameDescriptor d;
    d.bytes.reserve(layout_.byte_size());
    d.values.reserve(layout_.value_size());
    for (const auto& p : parts_) {
      const FrameDescriptor part = p->encode(image, order);
      d.bytes.insert(d.bytes.end(), part.bytes.begin(), part.bytes.end());
      d.values.insert(d.values.end(), part.values.begin(), part.values.end());
    }
    return d;
  }

 private:
  std::vector<std::unique_ptr<FrameDescriptorEncoder>> parts_;
  DescriptorLayout layout_;
};

}  // namespace

std::unique_ptr<FrameDescriptorEncoder> make_fused_descriptor_encoder(
    std::vector<std::unique_ptr<FrameDescriptorEncoder>> parts, std::vector<double> weights) {
  return std::make_unique<FusedDescriptorEncoder>(std::move(parts), std::move(weights));
}

std::unique_ptr<FrameDescriptorEncoder> make_template_descriptor_encoder(
    frontends::Preprocessor preprocess, const ViewTemplateParams& view) {
  return std::make_unique<TemplateDescriptorEncoder>(std::move(preprocess), view);
}

std::unique_ptr<FrameDescriptorEncoder> make_gist_descriptor_encoder(
    const frontends::GistParams& params) {
  return std::make_unique<GistDescriptorEncoder>(params);
}

}  // namespace ratslam::sequence_matching
