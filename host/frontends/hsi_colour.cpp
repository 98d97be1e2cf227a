#include "frontends/hsi_colour.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "slam/angle_constants.hpp"

namespace ratslam::frontends {
namespace {

constexpr double kThird = kTwoPi / 3.0;  // 120 degrees

// The sector formula of the inverse: the colour that is neither the minimum nor the leading one.
double lead(double i, double s, double h) {
  return i * (1.0 + s * std::cos(h) / std::cos(kPi / 3.0 - h));
}

}  // namespace

Hsi rgb_to_hsi(double r, double g, double b) {
  Hsi out;
  const double sum = r + g + b;
  out.i = sum / 3.0;                                                // eq. 4
  out.s = sum > 0.0 ? 1.0 - 3.0 * std::min({r, g, b}) / sum : 0.0;  // eq. 3
  const double num = 0.5 * ((r - g) + (r - b));
  const double den = std::sqrt((r - g) * (r - g) + (r - b) * (g - b));
  if (den > 0.0) {
    const double theta = std::acos(std::clamp(num / den, -1.0, 1.0));  // eq. 2
    out.h = b <= g ? theta : kTwoPi - theta;                           // eq. 1
    if (out.h >= kTwoPi) out.h -= kTwoPi;
  }
  return out;
}

void hsi_to_rgb(const Hsi& hsi, double& r, double& g, double& b) {
  double h = std::fmod(hsi.h, kTwoPi);
  if (h < 0.0) h += kTwoPi;
  const double s = hsi.s;
  const double i = hsi.i;
  if (h < kThird) {  // RG sector: blue is the minimum
    b = i * (1.0 - s);
    r = lead(i, s, h);
    g = 3.0 * i - (r + b);
  } else if (h < 2.0 * kThird) {  // GB sector: red is the minimum
    h -= kThird;
    r = i * (1.0 - s);
    g = lead(i, s, h);
    b = 3.0 * i - (r + g);
  } else {  // BR sector: green is the minimum
    h -= 2.0 * kThird;
    g = i * (1.0 - s);
    b = lead(i, s, h);
    r = 3.0 * i - (g + b);
  }
}

HsiImage bgr_to_hsi(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument("bgr_to_hsi: need a non-empty CV_8UC3 image");
  HsiImage out{cv::Mat(bgr.size(), CV_32FC1), cv::Mat(bgr.size(), CV_32FC1),
               cv::Mat(bgr.size(), CV_32FC1)};
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    float* h = out.h.ptr<float>(y);
    float* s = out.s.ptr<float>(y);
    float* i = out.i.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const Hsi p = rgb_to_hsi(row[x][2] / 255.0, row[x][1] / 255.0, row[x][0] / 255.0);
      h[x] = static_cast<float>(p.h);
      s[x] = static_cast<float>(p.s);
      i[x] = static_cast<float>(p.i);
    }
  }
  return out;
}

cv::Mat hsi_to_bgr(const HsiImage& hsi) {
  const cv::Size size = hsi.i.size();
  if (hsi.h.type() != CV_32FC1 || hsi.s.type() != CV_32FC1 || hsi.i.type() != CV_32FC1 ||
      hsi.h.size() != size || hsi.s.size() != size)
    throw std::invalid_argument("hsi_to_bgr: need three CV_32FC1 planes of one size");
  cv::Mat out(size, CV_8UC3);
  auto to8 = [](double v) { return cv::saturate_cast<uchar>(std::lround(255.0 * v)); };
  for (int y = 0; y < size.height; ++y) {
    const float* h = hsi.h.ptr<float>(y);
    const float* s = hsi.s.ptr<float>(y);
    const float* i = hsi.i.ptr<float>(y);
    cv::Vec3b* row = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < size.width; ++x) {
      double r = 0.0, g = 0.0, b = 0.0;
      hsi_to_rgb({h[x], s[x], i[x]}, r, g, b);
      row[x] = cv::Vec3b(to8(b), to8(g), to8(r));
    }
  }
  return out;
}

}  // namespace ratslam::frontends
