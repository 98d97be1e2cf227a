// The FFT front ends (hsi: the homomorphic filter; gist: the prefilter and the Gabor bank) give
// the same results to the last bit when run twice on the same frames, each time with their FFTW
// plans chosen afresh (set_fftw_planning forgets FFTW's wisdom, as a new process starts without
// it): what makes two runs of one program byte-identical (tools/compare_run_outputs.sh). With
// plans chosen by timing (FftwPlanning::kMeasured) the planner may pick different algorithms,
// whose rounding differs (docs/performance.md: how often this test then failed).
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "frontends/fft_library.hpp"
#include "frontends/gist_descriptor.hpp"
#include "frontends/homomorphic_filter.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "ratslam/engine/backend.hpp"

namespace ratslam::frontends {
namespace {

// Smooth random 640x360 colour scenes; frames 6.. revisit frames 0.. with a little noise, so
// the view cells both create templates and match them (finite errors).
std::vector<cv::Mat> route_frames() {
  std::vector<cv::Mat> scenes;
  for (int i = 0; i < 6; ++i) {
    cv::Mat coarse(36, 64, CV_8UC3), scene;
    cv::RNG rng(static_cast<std::uint64_t>(100 + i));
    rng.fill(coarse, cv::RNG::UNIFORM, 0, 256);
    cv::resize(coarse, scene, cv::Size(640, 360), 0, 0, cv::INTER_CUBIC);
    scenes.push_back(scene);
  }
  std::vector<cv::Mat> frames = scenes;
  for (int i = 0; i < 6; ++i) {
    cv::Mat noise(scenes[i].size(), CV_8UC3), revisit;
    cv::RNG rng(static_cast<std::uint64_t>(200 + i));
    rng.fill(noise, cv::RNG::UNIFORM, 0, 6);
    cv::add(scenes[i], noise, revisit);
    frames.push_back(revisit);
  }
  return frames;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// One run: fresh view cells of `frontend`, plans chosen afresh; each frame's (id, error).
std::vector<ViewMatch> run_view_cells(const std::string& frontend, FftwPlanning planning,
                                      const std::vector<cv::Mat>& frames) {
  set_fftw_planning(planning);
  SystemConfig config;  // the whole image in 64x16 templates, shifts of up to 4 px
  config.view.template_x_size = 64;
  config.view.template_y_size = 16;
  config.view.vt_shift_match = 4;
  config.view.vt_step_match = 1;
  config.view.vt_match_threshold = 0.1;
  auto cells = make_view_cells(frontend, config, engine::create_backend(engine::BackendKind::kCpu));
  std::vector<ViewMatch> matches;
  for (const cv::Mat& frame : frames) matches.push_back(cells->process(frame, ChannelOrder::kBGR));
  set_fftw_planning(FftwPlanning::kEstimated);
  return matches;
}

// The two runs' matches are the same, errors to the last bit; some frames matched a template.
void expect_same_matches(const std::vector<ViewMatch>& a, const std::vector<ViewMatch>& b) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t matched = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id) << "frame " << i;
    EXPECT_TRUE(same_bits(a[i].error, b[i].error))
        << "frame " << i << ": " << a[i].error << " vs " << b[i].error;
    matched += a[i].is_new ? 0 : 1;
  }
  EXPECT_GT(matched, 0u);
}

TEST(FftPlans, HsiFrontEndRepeatsItsMatchErrorsBitForBit) {
  const std::vector<cv::Mat> frames = route_frames();
  expect_same_matches(run_view_cells("hsi", FftwPlanning::kEstimated, frames),
                      run_view_cells("hsi", FftwPlanning::kEstimated, frames));
}

TEST(FftPlans, GistFrontEndRepeatsItsMatchErrorsBitForBit) {
  const std::vector<cv::Mat> frames = route_frames();
  expect_same_matches(run_view_cells("gist", FftwPlanning::kEstimated, frames),
                      run_view_cells("gist", FftwPlanning::kEstimated, frames));
}

// The hsi front end's templates are 8-bit, which hides most last-bit differences of its FFT:
// its float stage, the homomorphic filter, is compared bit for bit too.
TEST(FftPlans, HomomorphicFilterAndGistDescriptorRepeatBitForBit) {
  const cv::Mat frame = route_frames()[0];
  cv::Mat grey, intensity;
  cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(intensity, CV_32F, 1.0 / 255.0);
  std::vector<cv::Mat> filtered;
  std::vector<std::vector<float>> gists;
  for (int run = 0; run < 2; ++run) {
    set_fftw_planning(FftwPlanning::kEstimated);
    HomomorphicFilter filter;
    filtered.push_back(filter.apply(intensity));
    gists.push_back(GistDescriptor().compute(frame));
  }
  ASSERT_EQ(filtered[0].size(), filtered[1].size());
  EXPECT_EQ(std::memcmp(filtered[0].data, filtered[1].data, filtered[0].total() * sizeof(float)),
            0);
  ASSERT_EQ(gists[0].size(), gists[1].size());
  EXPECT_EQ(std::memcmp(gists[0].data(), gists[1].data(), gists[0].size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace ratslam::frontends
