#include "frontends/hsi_preprocessor.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "frontends/guided_filter.hpp"
#include "frontends/hsi_colour.hpp"

namespace ratslam::frontends {

HsiPreprocessor::HsiPreprocessor(const HsiPreprocessorParams& params)
    : params_((params.validate(), params)), homomorphic_(params.homomorphic) {}

cv::Mat HsiPreprocessor::apply_colour(const cv::Mat& image) {
  cv::Mat bgr;
  if (image.type() == CV_8UC1)
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  else if (image.type() == CV_8UC3)
    bgr = image;
  else
    throw std::invalid_argument("HsiPreprocessor: need a CV_8UC1 or CV_8UC3 image");
  // H is left unchanged, and for a fixed H each channel of the inverse (hsi_to_rgb) is
  // c = I (1 + S w_c(H)): w = -1 for the minimum channel, cos H / cos(60 deg - H) for the
  // leading one and 1 minus that for the third. So w_c = (c / I - 1) / S from the input pixel
  // gives the exact inverse without evaluating eq. 1-2 (for S = 0, H = 0 by the hsi_colour
  // convention: w = (-1, -1, 2) for (b, g, r)).
  // One fused pass each way, into buffers kept between frames: fresh full-frame temporaries
  // cost more in page faults than the arithmetic.
  intensity_.create(bgr.size(), CV_32FC1);
  saturation_.create(bgr.size(), CV_32FC1);
  weights_.create(bgr.size(), CV_32FC3);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
    float* pi = intensity_.ptr<float>(y);
    float* ps = saturation_.ptr<float>(y);
    cv::Vec3f* pw = weights_.ptr<cv::Vec3f>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const float c[3] = {in[x][0] / 255.0f, in[x][1] / 255.0f, in[x][2] / 255.0f};
      const float sum = c[0] + c[1] + c[2];
      const float lowest = std::min(c[0], std::min(c[1], c[2]));
      const float s = sum > 0.0f ? 1.0f - 3.0f * lowest / sum : 0.0f;  // eq. 3
      const float i = sum / 3.0f;                                      // eq. 4
      pi[x] = i;
      ps[x] = s;
      if (s > 1e-6f) {
        for (int k = 0; k < 3; ++k) pw[x][k] = (c[k] / i - 1.0f) / s;
      } else {
        pw[x] = cv::Vec3f(-1.0f, -1.0f, 2.0f);
      }
    }
  }
  const cv::Mat intensity = params_.use_homomorphic ? homomorphic_.apply(intensity_) : intensity_;
  const cv::Mat saturation =
      params_.use_guided
          ? guided_filter(saturation_, saturation_, params_.guided_radius, params_.guided_eps)
          : saturation_;
  cv::Mat merged(bgr.size(), CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y) {
    const float* pi = intensity.ptr<float>(y);
    const float* ps = saturation.ptr<float>(y);
    const cv::Vec3f* pw = weights_.ptr<cv::Vec3f>(y);
    cv::Vec3b* out = merged.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const float is = pi[x] * ps[x];
      for (int k = 0; k < 3; ++k)
        out[x][k] = cv::saturate_cast<uchar>(255.0f * (pi[x] + is * pw[x][k]));
    }
  }
  return merged;
}

cv::Mat HsiPreprocessor::apply(const cv::Mat& image) {
  cv::Mat grey;
  cv::cvtColor(apply_colour(image), grey, cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace ratslam::frontends
