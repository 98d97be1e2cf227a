#include "frontends/homomorphic_filter.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "frontends/hsi_reference.hpp"

namespace ratslam::frontends {
namespace {

TEST(HomomorphicGain, ResponseAtZeroAndInfinity) {
  HomomorphicParams p;  // R_l 0.5, R_h 2, c 1, D0 10
  EXPECT_DOUBLE_EQ(homomorphic_gain(p, 0.0), p.r_low);
  EXPECT_NEAR(homomorphic_gain(p, 1e4), p.r_high, 1e-12);
  // At D = D0 with c = 1: (R_h - R_l)(1 - 1/e) + R_l.
  EXPECT_NEAR(homomorphic_gain(p, 10.0), 1.5 * (1.0 - std::exp(-1.0)) + 0.5, 1e-12);
  p.r_low = 0.22;
  p.r_high = 4.7;
  p.c = 1.5;
  EXPECT_DOUBLE_EQ(homomorphic_gain(p, 0.0), 0.22);
  EXPECT_NEAR(homomorphic_gain(p, 1e4), 4.7, 1e-12);
}

TEST(HomomorphicFilter, TransferFunctionIsCentredOnZeroFrequency) {
  HomomorphicFilter f;
  const cv::Mat h = f.transfer_function(64, 80);
  EXPECT_FLOAT_EQ(h.at<float>(0, 0), 0.5f);
  EXPECT_FLOAT_EQ(h.at<float>(0, 1), h.at<float>(0, 79));  // wrap-around symmetry
  EXPECT_FLOAT_EQ(h.at<float>(1, 0), h.at<float>(63, 0));
  double lo = 0, hi = 0;
  cv::minMaxLoc(h, &lo, &hi);
  EXPECT_FLOAT_EQ(static_cast<float>(lo), 0.5f);
  EXPECT_NEAR(hi, 2.0, 1e-3);  // (32, 40): D = 51, exp(-26) ~ 0
}

TEST(HomomorphicFilter, ConstantImageIsScaledByRLowInTheLogDomain) {
  HomomorphicParams p;
  p.stretch = false;
  HomomorphicFilter f(p);
  cv::Mat i(32, 48, CV_32FC1, cv::Scalar(0.5));
  const cv::Mat out = f.apply(i);
  // Only the DC term: exp(R_l ln(1 + 127.5)) - 1, / 255.
  const double expected = (std::exp(0.5 * std::log(1.0 + 127.5)) - 1.0) / 255.0;
  double lo = 0, hi = 0;
  cv::minMaxLoc(out, &lo, &hi);
  EXPECT_NEAR(lo, expected, 1e-4);
  EXPECT_NEAR(hi, expected, 1e-4);
}

TEST(HomomorphicFilter, SuppressesIlluminationGradientAndIsDeterministic) {
  // Texture times a slow illumination ramp: after filtering, the left/right mean ratio shrinks.
  cv::Mat i(64, 128, CV_32FC1);
  for (int y = 0; y < i.rows; ++y)
    for (int x = 0; x < i.cols; ++x)
      i.at<float>(y, x) =
          static_cast<float>((0.1 + 0.8 * x / 127.0) * (((x / 4 + y / 4) % 2) ? 0.9 : 0.5));
  HomomorphicFilter f;
  const cv::Mat a = f.apply(i);
  const cv::Mat b = f.apply(i);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  auto ratio = [](const cv::Mat& m) {
    return cv::mean(m(cv::Rect(96, 0, 32, 64)))[0] / cv::mean(m(cv::Rect(0, 0, 32, 64)))[0];
  };
  EXPECT_LT(ratio(a), ratio(i));
  EXPECT_THROW(f.apply(cv::Mat(4, 4, CV_8UC1)), std::invalid_argument);
}

// FFTW and cv::dft paths give the same filtered image (to float rounding) at 640x360.
TEST(HomomorphicFilter, FftLibrariesAgree) {
  if (!fftw_available()) GTEST_SKIP() << "built without FFTW";
  cv::Mat i(360, 640, CV_32FC1);
  cv::randu(i, 0.0, 1.0);
  HomomorphicParams p;
  p.fft = FftLibrary::kOpenCv;
  const cv::Mat a = HomomorphicFilter(p).apply(i);
  p.fft = FftLibrary::kFftw;
  const cv::Mat b = HomomorphicFilter(p).apply(i);
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-4);
  EXPECT_GT(cv::norm(a, i, cv::NORM_INF), 0.1);  // and it is a real filtering
}

// The optimised filter (half-spectrum transforms, fused exp/statistics pass, either DFT
// library) against the whole-plane reference with a complex cv::dft, with and without the
// stretch, on an odd-sized and a 640x360 random plane.
TEST(HomomorphicFilter, EqualsTheReferenceComputation) {
  cv::RNG rng(21);
  for (const cv::Size size : {cv::Size(75, 41), cv::Size(640, 360)}) {
    cv::Mat i(size, CV_32FC1);
    rng.fill(i, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::GaussianBlur(i, i, cv::Size(7, 7), 0);  // some low frequencies to filter
    for (const bool stretch : {true, false}) {
      for (const FftLibrary library : {FftLibrary::kOpenCv, default_fft_library()}) {
        HomomorphicParams p;
        p.stretch = stretch;
        p.fft = library;
        const cv::Mat expected = reference::homomorphic_filter(i, p);
        EXPECT_LT(cv::norm(HomomorphicFilter(p).apply(i), expected, cv::NORM_INF), 1e-4)
            << size << (stretch ? " stretched" : " clamped only")
            << (library == FftLibrary::kFftw ? " fftw" : " cv::dft");
      }
    }
  }
}

}  // namespace
}  // namespace ratslam::frontends
