// FrameDescriptorEncoder: one frame -> the descriptor its front end would match (--frontend raw,
// hsi, ft: the pre-processing and OpenRatSLAM template encoding, quantised to 8 bits as the
// template store holds it; gist: the L2-normalised Gist descriptor the GSOM compares; raw+gist:
// both, fused).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "frontends/gist_descriptor.hpp"
#include "frontends/preprocessed_view_cells.hpp"
#include "sequence_matching/frame_descriptor.hpp"
#include "slam/view_template_encoder.hpp"

namespace ratslam::sequence_matching {

class FrameDescriptorEncoder {
 public:
  virtual ~FrameDescriptorEncoder() = default;
  virtual const DescriptorLayout& layout() const = 0;
  //! 8-bit grey or colour (channels in `order`). Throws std::invalid_argument as the front end's
  //! encoder does (empty image, image smaller than the crop).
  virtual FrameDescriptor encode(const cv::Mat& image, ChannelOrder order) const = 0;
};

//! The template front ends' (raw, hsi, ft, ...): `preprocess` (empty: none, the raw front end),
//! then OpenRatSLAM's template encoding with `view`, quantised to 8 bits.
std::unique_ptr<FrameDescriptorEncoder> make_template_descriptor_encoder(
    frontends::Preprocessor preprocess, const ViewTemplateParams& view);
//! The gist front end's: the L2-normalised Gist descriptor with `params`.
std::unique_ptr<FrameDescriptorEncoder> make_gist_descriptor_encoder(
    const frontends::GistParams& params);
//! A fused descriptor (--frontend raw+gist): every part's, in order (DescriptorLayout::parts;
//! DistanceColumnStore says how their distances combine), each part's distance weighted by
//! `weights` (empty: all 1; else one per part, finite, >= 0, not all 0). Throws
//! std::invalid_argument for fewer than two parts, a fused part or such weights.
std::unique_ptr<FrameDescriptorEncoder> make_fused_descriptor_encoder(
    std::vector<std::unique_ptr<FrameDescriptorEncoder>> parts, std::vector<double> weights = {});
//! (Which front end has which: registry/frontend_registry.hpp.)

}  // namespace ratslam::sequence_matching
