// FrameDescriptorEncoder: one frame -> the descriptor its front end would match (--frontend raw,
// hsi, ft: the pre-processing and OpenRatSLAM template encoding, quantised to 8 bits as the
// template store holds it; gist: the L2-normalised Gist descriptor the GSOM compares).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sequence_matching/frame_descriptor.hpp"
#include "slam/system_config.hpp"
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

//! The encoder of front end `frontend` ("raw", "hsi", "ft", "gist") with `config`'s parameters.
//! Throws std::invalid_argument naming the front ends that have one for any other name.
std::unique_ptr<FrameDescriptorEncoder> make_frame_descriptor_encoder(const std::string& frontend,
                                                                      const SystemConfig& config);
//! The front ends make_frame_descriptor_encoder accepts.
std::vector<std::string> sequence_frontend_names();

}  // namespace ratslam::sequence_matching
