#include "frontends/hsi_preprocessor.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "frontends/bgr_input.hpp"
#include "frontends/guided_filter.hpp"

namespace ratslam::frontends {
namespace {

// One pixel in the integer units of the 8-bit data: sum = b + g + r = 765 I (eq. 4) and
// chroma = sum - 3 min(b, g, r) = sum S (eq. 3), both exact. The inverse's channel weights
// follow from these without rounding (see run()).
struct PixelSums {
  int v[3];    // b, g, r
  int sum;     // 765 I
  int chroma;  // 765 I S
};

inline PixelSums pixel_sums(const uchar* bgr) {
  PixelSums p{{bgr[0], bgr[1], bgr[2]}, 0, 0};
  p.sum = p.v[0] + p.v[1] + p.v[2];
  p.chroma = p.sum - 3 * std::min(p.v[0], std::min(p.v[1], p.v[2]));
  return p;
}

// 1 / n for n = 0..765 (0 for n = 0): a multiply instead of a division per pixel.
const std::array<float, 766> kReciprocal = [] {
  std::array<float, 766> r{};
  for (int n = 1; n < 766; ++n) r[n] = 1.0f / static_cast<float>(n);
  return r;
}();

inline float saturation_of(const PixelSums& p) {  // eq. 3; 0 for black (chroma = sum = 0)
  return static_cast<float>(p.chroma) * kReciprocal[p.sum];
}

constexpr float kIntensityPerSum = 1.0f / 765.0f;

// Grey as cv::cvtColor(COLOR_BGR2GRAY) computes it for 8-bit data (OpenCV 4): BT.601 weights
// in 15-bit fixed point (3735, 19235, 9798 for b, g, r; they sum to 2^15), rounded.
// hsi_preprocessor_test checks the match on all 2^24 colours.
inline uchar grey_of(const uchar* bgr) {
  return static_cast<uchar>((bgr[0] * 3735 + bgr[1] * 19235 + bgr[2] * 9798 + (1 << 14)) >> 15);
}

// body(y) for every row y, rows split over the TBB worker threads.
template <typename Body>
void for_each_row(int rows, const Body& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& range) {
    for (int y = range.begin(); y < range.end(); ++y) body(y);
  });
}

// One row of pass 2 (see run()): the input pixels, the filtered I (after `map`) and S
// planes' rows (null: unfiltered) to 8-bit BGR, or to its grey if kGrey. A function of plain
// arguments, so that the compiler keeps them in registers across the byte stores.
template <bool kGrey>
void compose_row(const uchar* in, const float* pi, const float* ps,
                 HomomorphicFilter::OutputMap intensity_map, int cols, uchar* po) {
  for (int x = 0; x < cols; ++x) {
    const PixelSums p = pixel_sums(in + 3 * x);
    const float i = pi ? intensity_map(pi[x]) : static_cast<float>(p.sum) * kIntensityPerSum;
    const float s = ps ? ps[x] : saturation_of(p);
    const float is = 255.0f * i * s;  // the output in 8-bit units: 255 i + is w_c
    uchar c[3];
    if (p.chroma > 0) {
      const float per_unit = is * kReciprocal[p.chroma];
      for (int k = 0; k < 3; ++k)
        c[k] = cv::saturate_cast<uchar>(255.0f * i +
                                        per_unit * static_cast<float>(3 * p.v[k] - p.sum));
    } else {
      c[0] = cv::saturate_cast<uchar>(255.0f * i - is);
      c[1] = c[0];
      c[2] = cv::saturate_cast<uchar>(255.0f * i + 2.0f * is);
    }
    if (kGrey) {
      po[x] = grey_of(c);
    } else {
      po[3 * x] = c[0];
      po[3 * x + 1] = c[1];
      po[3 * x + 2] = c[2];
    }
  }
}

}  // namespace

HsiPreprocessor::HsiPreprocessor(const HsiPreprocessorParams& params)
    : params_((params.validate(), params)), homomorphic_(params.homomorphic) {
  // I = sum / 765 for the 766 channel sums b + g + r of 8-bit data.
  std::array<float, 766> intensity{};
  for (int sum = 0; sum < 766; ++sum) intensity[sum] = static_cast<float>(sum) * kIntensityPerSum;
  HomomorphicFilter::log_intensity(intensity.data(), log_of_sum_.data(), 766);
}

cv::Mat HsiPreprocessor::apply_colour(const cv::Mat& image) {
  cv::Mat out;
  run(image, CV_8UC3, out);
  return out;
}

cv::Mat HsiPreprocessor::apply(const cv::Mat& image) {
  cv::Mat grey;
  run(image, CV_8UC1, grey);
  return grey;
}

void HsiPreprocessor::run(const cv::Mat& image, int out_type, cv::Mat& out) {
  const cv::Mat bgr = grey_or_bgr_as_bgr(image, "HsiPreprocessor");
  const int rows = bgr.rows, cols = bgr.cols;
  const bool homomorphic = params_.use_homomorphic, guided = params_.use_guided;

  // Pass 1: S, and ln(1 + 255 I) for the homomorphic filter from a table over the 766 possible
  // channel sums. Buffers are kept between frames: fresh full-frame temporaries cost more in
  // page faults than the arithmetic.
  // (Pass 2 recomputes the pixel's own I and S, so a plane is only made for a filter.)
  if (guided) saturation_.create(bgr.size(), CV_32FC1);
  if (homomorphic) log_intensity_.create(bgr.size(), CV_32FC1);
  if (guided || homomorphic) {
    for_each_row(rows, [&](int y) {
      const uchar* in = bgr.ptr<uchar>(y);
      float* ps = guided ? saturation_.ptr<float>(y) : nullptr;
      float* pz = homomorphic ? log_intensity_.ptr<float>(y) : nullptr;
      for (int x = 0; x < cols; ++x) {
        const PixelSums p = pixel_sums(in + 3 * x);
        if (ps) ps[x] = saturation_of(p);
        if (pz) pz[x] = log_of_sum_[p.sum];
      }
    });
  }

  // The two filters are independent (I and S): run them side by side.
  HomomorphicFilter::OutputMap intensity_map;
  tbb::parallel_invoke(
      [&] {
        if (homomorphic) intensity_map = homomorphic_.filter_log(log_intensity_, filtered_i_);
      },
      [&] {
        if (guided)
          guided_filter(saturation_, saturation_, params_.guided_radius, params_.guided_eps,
                        filtered_s_);
      });

  // Pass 2: H is left unchanged, and for a fixed H each channel of the inverse (hsi_to_rgb) is
  // c = I (1 + S w_c(H)): w = -1 for the minimum channel, cos H / cos(60 deg - H) for the
  // leading one and 1 minus that for the third. So w_c = (c / I - 1) / S from the input pixel,
  // = (3 v_c - sum) / chroma in integer units, gives the exact inverse without evaluating
  // eq. 1-2 (for S = 0, H = 0 by the hsi_colour convention: w = (-1, -1, 2) for (b, g, r)).
  // The grey output is taken from the rounded 8-bit BGR pixel, as cvtColor would take it from
  // apply_colour's image.
  const bool to_grey = out_type == CV_8UC1;
  out.create(bgr.size(), out_type);
  for_each_row(rows, [&](int y) {
    const uchar* in = bgr.ptr<uchar>(y);
    const float* pi = homomorphic ? filtered_i_.ptr<float>(y) : nullptr;
    const float* ps = guided ? filtered_s_.ptr<float>(y) : nullptr;
    uchar* po = out.ptr<uchar>(y);
    if (to_grey)
      compose_row<true>(in, pi, ps, intensity_map, cols, po);
    else
      compose_row<false>(in, pi, ps, intensity_map, cols, po);
  });
}

}  // namespace ratslam::frontends
