#include "frontends/gist_descriptor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "support/shared_data.hpp"

namespace ratslam::frontends {
namespace {

namespace fs = std::filesystem;
const fs::path kRefDir = fs::path(RATSLAM_SHARED_DATA_DIR) / "gist_reference";

// scene.ppm: binary P6, 96x96, maxval 255, RGB.
cv::Mat load_ppm_rgb(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  in >> magic >> w >> h >> maxval;
  in.get();
  cv::Mat img(h, w, CV_8UC3);
  in.read(reinterpret_cast<char*>(img.data), static_cast<std::streamsize>(w) * h * 3);
  EXPECT_EQ(magic, "P6");
  EXPECT_TRUE(in.good());
  return img;
}

std::vector<double> load_result(const fs::path& path) {
  std::ifstream in(path);
  return {std::istream_iterator<double>(in), std::istream_iterator<double>()};
}

std::vector<FftLibrary> libraries() {
  if (fftw_available()) return {FftLibrary::kOpenCv, FftLibrary::kFftw};
  return {FftLibrary::kOpenCv};
}

struct RefCase {
  const char* file;
  int blocks;
  std::vector<int> orientations;
};

TEST(GistDescriptor, MatchesLearReferenceOutputs) {
  RATSLAM_SHARED_DATA_OR_SKIP(kRefDir / "scene.ppm");
  const cv::Mat rgb = load_ppm_rgb(kRefDir / "scene.ppm");
  const std::vector<RefCase> cases = {{"scene.no_arg.result", 4, {8, 8, 4}},
                                      {"scene.nblocks4.result", 4, {8, 8, 4}},
                                      {"scene.nblocks2.result", 2, {8, 8, 4}},
                                      {"scene.ops_4_4_4.result", 4, {4, 4, 4}},
                                      {"scene.ops_8_8_8.result", 4, {8, 8, 8}}};
  for (const RefCase& rc : cases) {
    for (FftLibrary library : libraries()) {
      SCOPED_TRACE(std::string(rc.file) + (library == FftLibrary::kFftw ? " fftw" : " opencv"));
      GistParams p;
      p.fft = library;
      p.image_size = 0;  // the references were computed on the 96x96 image as it is
      p.blocks = rc.blocks;
      p.orientations_per_scale = rc.orientations;
      p.colour = true;
      const GistDescriptor gist(p);
      const std::vector<float> got = gist.compute(rgb, ChannelOrder::kRGB);
      const std::vector<double> ref = load_result(kRefDir / rc.file);
      ASSERT_EQ(got.size(), ref.size());
      double worst = 0.0;
      for (std::size_t i = 0; i < ref.size(); ++i) {
        // README tolerance: |ref - got| <= 1e-4 + 1e-4 |got| (numpy assert_allclose rtol=atol=1e-4)
        const double err = std::abs(ref[i] - got[i]);
        worst = std::max(worst, err);
        ASSERT_LE(err, 1e-4 + 1e-4 * std::abs(got[i])) << "index " << i;
      }
      RecordProperty(std::string("max_abs_err_") + rc.file, std::to_string(worst));
    }
  }
}

// The two DFT libraries give the same descriptor up to float rounding.
TEST(GistDescriptor, FftwAndOpenCvAgree) {
  if (!fftw_available()) GTEST_SKIP() << "built without FFTW";
  cv::Mat img(360, 640, CV_8UC3);
  cv::randu(img, 0, 255);
  GistParams p;
  p.fft = FftLibrary::kOpenCv;
  const std::vector<float> a = GistDescriptor(p).compute(img);
  p.fft = FftLibrary::kFftw;
  const std::vector<float> b = GistDescriptor(p).compute(img);
  ASSERT_EQ(a.size(), b.size());
  double max_a = 0.0;
  for (float v : a) max_a = std::max(max_a, static_cast<double>(std::abs(v)));
  ASSERT_GT(max_a, 0.01);  // a real texture, not an all-zero descriptor
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-5 * max_a) << i;
}

TEST(GistDescriptor, BgrInputEqualsRgbInputSwapped) {
  cv::Mat rgb(64, 64, CV_8UC3);
  cv::randu(rgb, 0, 255);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  GistParams p;
  p.image_size = 64;
  p.colour = true;
  const GistDescriptor gist(p);
  EXPECT_EQ(gist.compute(rgb, ChannelOrder::kRGB), gist.compute(bgr, ChannelOrder::kBGR));
}

TEST(GistDescriptor, DefaultIs512Dimensional) {
  const GistDescriptor gist;
  EXPECT_EQ(gist.dimension(), 512u);
  cv::Mat img(360, 640, CV_8UC3);
  cv::randu(img, 0, 255);
  EXPECT_EQ(gist.compute(img).size(), 512u);
}

TEST(GistDescriptor, ConstantImageGivesNearZero) {
  const GistDescriptor gist;
  const cv::Mat img(200, 300, CV_8UC1, cv::Scalar(128));
  for (float v : gist.compute(img)) EXPECT_NEAR(v, 0.0f, 1e-4f);
}

// A grating at each scale's peak frequency and a filter orientation: the energy of that
// the scale-s filter whose orientation matches the grating must be the largest of all filters.
TEST(GistDescriptor, OrientedGratingPeaksInItsScaleAndOrientation) {
  GistParams p;  // 256, {8,8,8,8}, 4 blocks, grey
  const GistDescriptor gist(p);
  const int n = 256;
  const double kPi = 3.14159265358979323846;
  for (int scale = 0; scale < 4; ++scale) {
    const double f = 0.3 / std::pow(1.85, scale);  // cycles per pixel at the filter's peak
    for (int j : {0, 2, 5}) {
      SCOPED_TRACE("scale " + std::to_string(scale) + " orientation " + std::to_string(j));
      // Filter (s, j) peaks at DFT angle phi = -theta_j (and the image is real, so also at
      // phi = pi - theta_j): the grating's wave vector has angle -theta_j.
      const double theta = kPi * j / 8.0;
      const double kx = f * std::cos(-theta), ky = f * std::sin(-theta);
      cv::Mat img(n, n, CV_8UC1);
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          img.at<unsigned char>(y, x) =
              cv::saturate_cast<unsigned char>(128 + 100 * std::cos(2 * kPi * (kx * x + ky * y)));
      const std::vector<float> g = gist.compute(img);
      std::vector<double> energy(32, 0.0);
      for (int k = 0; k < 32; ++k)
        for (int b = 0; b < 16; ++b) energy[k] += g[k * 16 + b];
      const int best =
          static_cast<int>(std::max_element(energy.begin(), energy.end()) - energy.begin());
      EXPECT_EQ(best, scale * 8 + j);
    }
  }
}

TEST(GistDescriptor, ValidateRejectsBadParameters) {
  GistParams p;
  p.blocks = 0;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.orientations_per_scale = {};
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.orientations_per_scale = {8, 0};
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = {};
  p.fft = FftLibrary::kFftw;
  if (fftw_available())
    EXPECT_NO_THROW(p.validate());
  else
    EXPECT_THROW(p.validate(), std::invalid_argument);
  EXPECT_NO_THROW(GistParams{}.validate());
}

TEST(GistDescriptor, NormaliseL2) {
  std::vector<float> v{3.0f, 4.0f};
  EXPECT_DOUBLE_EQ(normalise_l2(v), 5.0);
  EXPECT_FLOAT_EQ(v[0], 0.6f);
  std::vector<float> z{0.0f, 0.0f};
  EXPECT_EQ(normalise_l2(z), 0.0);
  EXPECT_EQ(z[1], 0.0f);
}

}  // namespace
}  // namespace ratslam::frontends
