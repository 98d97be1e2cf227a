#include "frontends/real_even_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

namespace ratslam::frontends {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<FftLibrary> libraries() {
  if (fftw_available()) return {FftLibrary::kOpenCv, FftLibrary::kFftw};
  return {FftLibrary::kOpenCv};
}

// An even transfer function: depends on the wrapped distance from the zero frequency only.
cv::Mat even_lowpass(int rows, int cols, double d0) {
  cv::Mat h(rows, cols, CV_32F);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      const double dv = v <= rows / 2 ? v : v - rows, du = u <= cols / 2 ? u : u - cols;
      h.at<float>(v, u) = static_cast<float>(0.3 + std::exp(-(du * du + dv * dv) / (d0 * d0)));
    }
  return h;
}

// real(IDFT(DFT(x) .* h)) by the definition, in double.
cv::Mat filter_by_definition(const cv::Mat& x, const cv::Mat& h) {
  const int rows = x.rows, cols = x.cols;
  std::vector<std::complex<double>> spec(static_cast<std::size_t>(rows) * cols);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      std::complex<double> acc = 0.0;
      for (int y = 0; y < rows; ++y)
        for (int xx = 0; xx < cols; ++xx)
          acc += static_cast<double>(x.at<float>(y, xx)) *
                 std::polar(1.0, -2 * kPi *
                                     (static_cast<double>(u) * xx / cols +
                                      static_cast<double>(v) * y / rows));
      spec[static_cast<std::size_t>(v) * cols + u] = acc * static_cast<double>(h.at<float>(v, u));
    }
  cv::Mat out(rows, cols, CV_32F);
  for (int y = 0; y < rows; ++y)
    for (int xx = 0; xx < cols; ++xx) {
      std::complex<double> acc = 0.0;
      for (int v = 0; v < rows; ++v)
        for (int u = 0; u < cols; ++u)
          acc += spec[static_cast<std::size_t>(v) * cols + u] *
                 std::polar(1.0, 2 * kPi *
                                     (static_cast<double>(u) * xx / cols +
                                      static_cast<double>(v) * y / rows));
      out.at<float>(y, xx) = static_cast<float>(acc.real() / (rows * cols));
    }
  return out;
}

TEST(RealEvenFilter, MatchesTheDefinitionOnOddAndEvenGrids) {
  for (const cv::Size size : {cv::Size(8, 6), cv::Size(7, 5), cv::Size(9, 4)}) {
    cv::Mat x(size, CV_32F);
    cv::randu(x, -1.0, 1.0);
    const cv::Mat h = even_lowpass(size.height, size.width, 2.0);
    const cv::Mat want = filter_by_definition(x, h);
    for (FftLibrary library : libraries()) {
      SCOPED_TRACE(std::to_string(size.width) + "x" + std::to_string(size.height) +
                   (library == FftLibrary::kFftw ? " fftw" : " opencv"));
      const RealEvenFilter filter(h, library);
      const cv::Mat got = filter.apply(x);
      ASSERT_EQ(got.size(), size);
      EXPECT_LT(cv::norm(got, want, cv::NORM_INF), 1e-5);
      EXPECT_GT(cv::norm(got, x, cv::NORM_INF), 1e-2);  // the filter did change x
    }
  }
}

TEST(RealEvenFilter, UnitTransferFunctionIsTheIdentity) {
  cv::Mat x(36, 64, CV_32F);
  cv::randu(x, 0.0, 5.0);
  for (FftLibrary library : libraries()) {
    const RealEvenFilter filter(cv::Mat::ones(x.size(), CV_32F), library);
    EXPECT_LT(cv::norm(filter.apply(x), x, cv::NORM_INF), 1e-5);
  }
}

TEST(RealEvenFilter, ViewsOfLargerImagesAreFilteredLikeCopies) {
  cv::Mat big(40, 70, CV_32F);
  cv::randu(big, 0.0, 1.0);
  const cv::Mat view = big(cv::Rect(3, 1, 64, 36));  // not continuous, not aligned
  const cv::Mat h = even_lowpass(36, 64, 5.0);
  for (FftLibrary library : libraries()) {
    const RealEvenFilter filter(h, library);
    EXPECT_EQ(cv::norm(filter.apply(view), filter.apply(view.clone()), cv::NORM_INF), 0.0);
  }
}

TEST(RealEvenFilter, RejectsBadInput) {
  EXPECT_THROW(RealEvenFilter(cv::Mat(), FftLibrary::kOpenCv), std::invalid_argument);
  EXPECT_THROW(RealEvenFilter(cv::Mat::ones(4, 4, CV_64F), FftLibrary::kOpenCv),
               std::invalid_argument);
  const RealEvenFilter filter(cv::Mat::ones(4, 4, CV_32F), FftLibrary::kOpenCv);
  EXPECT_THROW(filter.apply(cv::Mat::ones(4, 5, CV_32F)), std::invalid_argument);
  EXPECT_THROW(filter.apply(cv::Mat::ones(4, 4, CV_8U)), std::invalid_argument);
  if (!fftw_available()) {
    EXPECT_THROW(RealEvenFilter(cv::Mat::ones(4, 4, CV_32F), FftLibrary::kFftw),
                 std::invalid_argument);
  }
}

}  // namespace
}  // namespace ratslam::frontends
