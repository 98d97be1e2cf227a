// Straightforward reference computations of the HSI front end (Wu et al. 2022), written out
// with whole-plane OpenCV calls and double-precision pixel arithmetic, for tests that check
// the optimised code (fused passes, own box filter, FFTW) against them to float rounding.
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "frontends/hsi_params.hpp"

namespace ratslam::frontends::reference {

//! He et al.'s guided filter with six cv::boxFilter calls (BORDER_REFLECT).
inline cv::Mat guided_filter(const cv::Mat& guide, const cv::Mat& p, int radius, double eps) {
  const cv::Size window(2 * radius + 1, 2 * radius + 1);
  auto box = [&](const cv::Mat& m) {
    cv::Mat out;
    cv::boxFilter(m, out, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_REFLECT);
    return out;
  };
  const cv::Mat mean_i = box(guide), mean_p = box(p);
  const cv::Mat cov_ip = box(guide.mul(p)) - mean_i.mul(mean_p);
  const cv::Mat var_i = box(guide.mul(guide)) - mean_i.mul(mean_i);
  cv::Mat a;
  cv::divide(cov_ip, var_i + eps, a);
  const cv::Mat b = mean_p - a.mul(mean_i);
  return box(a).mul(guide) + box(b);
}

//! Eq. 5-12 on 255 I with a full complex cv::dft, eq. 9 evaluated per frequency, then the
//! mean -/+ stretch_sigmas sd stretch (or none) and the clamp to [0, 1].
inline cv::Mat homomorphic_filter(const cv::Mat& intensity, const HomomorphicParams& p) {
  cv::Mat z, spec;
  intensity.convertTo(z, CV_32F, 255.0, 1.0);
  cv::log(z, z);
  cv::dft(z, spec, cv::DFT_COMPLEX_OUTPUT);
  for (int v = 0; v < spec.rows; ++v)
    for (int u = 0; u < spec.cols; ++u) {
      const double dv = v <= spec.rows / 2 ? v : v - spec.rows;
      const double du = u <= spec.cols / 2 ? u : u - spec.cols;
      const double d2 = du * du + dv * dv;
      const double h = (p.r_high - p.r_low) * (1.0 - std::exp(-p.c * d2 / (p.d0 * p.d0))) + p.r_low;
      spec.at<cv::Vec2f>(v, u) *= static_cast<float>(h);
    }
  cv::idft(spec, z, cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  cv::exp(z, z);
  z = (z - 1.0) / 255.0;
  if (p.stretch) {
    cv::Scalar mean, sd;
    cv::meanStdDev(z, mean, sd);
    const double span = 2.0 * p.stretch_sigmas * sd[0];
    z = span > 0.0 ? (z - mean[0]) / span + 0.5 : cv::Mat(z.size(), CV_32F, cv::Scalar(0.5));
  }
  return cv::min(cv::max(z, 0.0), 1.0);
}

//! The whole stage on 8-bit BGR, to 8-bit BGR: I, S by eq. 3-4 and the inverse through the
//! per-pixel channel weights w_c = (c / I - 1) / S (H unchanged; w = (-1, -1, 2) for S = 0).
inline cv::Mat hsi_stage(const cv::Mat& bgr, const HsiPreprocessorParams& params) {
  cv::Mat i(bgr.size(), CV_32F), s(bgr.size(), CV_32F), w(bgr.size(), CV_64FC3);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b px = bgr.at<cv::Vec3b>(y, x);
      const double c[3] = {px[0] / 255.0, px[1] / 255.0, px[2] / 255.0};
      const double sum = c[0] + c[1] + c[2];
      const double sat = sum > 0.0 ? 1.0 - 3.0 * std::min({c[0], c[1], c[2]}) / sum : 0.0;
      i.at<float>(y, x) = static_cast<float>(sum / 3.0);
      s.at<float>(y, x) = static_cast<float>(sat);
      for (int k = 0; k < 3; ++k)
        w.at<cv::Vec3d>(y, x)[k] = sat > 1e-6 ? (3.0 * c[k] / sum - 1.0) / sat : (k == 2 ? 2 : -1);
    }
  const cv::Mat fi = params.use_homomorphic ? homomorphic_filter(i, params.homomorphic) : i;
  const cv::Mat fs =
      params.use_guided ? guided_filter(s, s, params.guided_radius, params.guided_eps) : s;
  cv::Mat out(bgr.size(), CV_8UC3);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const double iv = fi.at<float>(y, x), sv = fs.at<float>(y, x);
      for (int k = 0; k < 3; ++k)
        out.at<cv::Vec3b>(y, x)[k] =
            cv::saturate_cast<uchar>(255.0 * iv * (1.0 + sv * w.at<cv::Vec3d>(y, x)[k]));
    }
  return out;
}

}  // namespace ratslam::frontends::reference
