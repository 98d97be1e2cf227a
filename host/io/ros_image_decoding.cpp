#include "io/ros_image_decoding.hpp"

#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "io/frame_source.hpp"

namespace ratslam {

cv::Mat decode_raw_image(const RawImageLayout& layout, const std::uint8_t* data, std::size_t bytes,
                         const std::string& what) {
  int channels = 0;
  if (layout.encoding == "mono8") {
    channels = 1;
  } else if (layout.encoding == "bgr8" || layout.encoding == "rgb8") {
    channels = 3;
  } else {
    throw InputError(what + ": raw image encoding '" + layout.encoding +
                     "' is not supported (supported: " + kSupportedRawEncodings + ")");
  }
  if (layout.width == 0 || layout.height == 0)
    throw InputError(what + ": raw image is " + std::to_string(layout.width) + "x" +
                     std::to_string(layout.height));
  // cv::Mat sizes are ints: a larger image is not a camera frame.
  constexpr std::uint32_t kMaxSide = std::numeric_limits<int>::max() / 4;
  if (layout.width > kMaxSide || layout.height > kMaxSide)
    throw InputError(what + ": raw image of " + std::to_string(layout.width) + "x" +
                     std::to_string(layout.height) + " pixels is too large");
  const std::size_t row_bytes = static_cast<std::size_t>(layout.width) * channels;
  if (layout.step < row_bytes)
    throw InputError(what + ": raw image step " + std::to_string(layout.step) + " is less than " +
                     std::to_string(layout.width) + " pixels x " + std::to_string(channels) +
                     " bytes");
  const std::size_t expected = static_cast<std::size_t>(layout.step) * layout.height;
  if (bytes != expected)
    throw InputError(what + ": raw image holds " + std::to_string(bytes) +
                     " bytes, expected step " + std::to_string(layout.step) + " x height " +
                     std::to_string(layout.height) + " = " + std::to_string(expected));
  const cv::Mat view(static_cast<int>(layout.height), static_cast<int>(layout.width),
                     channels == 1 ? CV_8UC1 : CV_8UC3, const_cast<std::uint8_t*>(data),
                     layout.step);
  cv::Mat image;
  if (layout.encoding == "rgb8")
    cv::cvtColor(view, image, cv::COLOR_RGB2BGR);
  else
    image = view.clone();
  return image;
}

cv::Mat decode_compressed_image(const std::uint8_t* data, std::size_t bytes,
                                const std::string& format, const std::string& what) {
  if (bytes == 0) throw InputError(what + ": compressed image holds no data");
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InputError(what + ": compressed image of " + std::to_string(bytes) +
                     " bytes is too large");
  cv::Mat image;
  try {
    image =
        cv::imdecode(cv::Mat(1, static_cast<int>(bytes), CV_8UC1, const_cast<std::uint8_t*>(data)),
                     cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    throw InputError(what + ": cannot decode compressed image (format '" + format +
                     "'): " + e.what());
  }
  if (image.empty())
    throw InputError(what + ": cannot decode compressed image (format '" + format + "')");
  return image;
}

}  // namespace ratslam
