// sensor_msgs Image and CompressedImage payloads turned into the 8-bit grey or BGR cv::Mat every
// frame source delivers; shared by the ROS 1 and ROS 2 bag readers (the messages have the same
// fields in both).
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace ratslam {

//! The fields of a sensor_msgs Image that say how its bytes are laid out.
struct RawImageLayout {
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string encoding;
  std::uint32_t step = 0;  //!< bytes per row, >= width x bytes per pixel
};

//! Encodings decode_raw_image accepts.
inline constexpr const char* kSupportedRawEncodings = "mono8, bgr8, rgb8";

//! Copies the rows (a row may be padded to `step`) into a grey (mono8) or BGR (bgr8, rgb8)
//! image. Throws InputError starting with `what` for another encoding, an empty image, a step
//! shorter than a row, or a byte count other than step x height.
cv::Mat decode_raw_image(const RawImageLayout& layout, const std::uint8_t* data, std::size_t bytes,
                         const std::string& what);

//! Decodes JPEG, PNG, ... with cv::imdecode as read_image does (grey stays one channel, colour
//! comes out BGR, always 8-bit). Throws InputError starting with `what` and naming `format`
//! for no data or bytes OpenCV cannot decode.
cv::Mat decode_compressed_image(const std::uint8_t* data, std::size_t bytes,
                                const std::string& format, const std::string& what);

}  // namespace ratslam
