// Front-end stages on a real frame (Gardens Point night_right/Image100.jpg scaled to 640x360):
//   BM_HsiStage       HSI + homomorphic filter on I + guided filter on S, back to grey
//                     (/0 default DFT library, /1 cv::dft, /2 FFTW with measured plans)
//   BM_HsiStageOneThread  the same with TBB limited to one thread
//   BM_HsiStagePart   its parts on their own: /0 conversion + grey, /1 homomorphic, /2 guided
//   BM_GistDescriptor the 512-float Gist descriptor (grey, 256x256, 4 scales x 8 orientations),
//                     /0 with the default DFT library (FFTW when built with it), /1 with cv::dft,
//                     /2 with FFTW and measured plans
// The default FFTW plans are FFTW_ESTIMATE ones (the same in every process); /2 plans with
// FFTW_MEASURE (frontends/fft_library.hpp), what the front ends did before, for the comparison.
// Before the benchmarks, prints the HSI paper's Table 2 ablation (entropy, mean, variance of the
// grey result for none / guided only / homomorphic only / both) on the full-size frame.
// Skips (exit 0 with a message) when the data set is absent.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval/image_quality.hpp"
#include "frontends/fft_library.hpp"
#include "frontends/gist_descriptor.hpp"
#include "frontends/guided_filter.hpp"
#include "frontends/homomorphic_filter.hpp"
#include "frontends/hsi_colour.hpp"
#include "frontends/hsi_preprocessor.hpp"

namespace {

const std::filesystem::path kFrame = std::filesystem::path(RATSLAM_SHARED_DATA_DIR) /
                                     "gardens_point_walking" / "night_right" / "Image100.jpg";

cv::Mat frame_640x360() {
  static const cv::Mat frame = [] {
    cv::Mat img = cv::imread(kFrame.string(), cv::IMREAD_COLOR), small;
    if (img.empty()) return small;
    cv::resize(img, small, cv::Size(640, 360), 0, 0, cv::INTER_AREA);
    return small;
  }();
  return frame;
}

void print_ablation() {
  const cv::Mat img = cv::imread(kFrame.string(), cv::IMREAD_COLOR);
  std::printf("HSI ablation on %s (%dx%d), grey result:\n", kFrame.c_str(), img.cols, img.rows);
  std::printf("| filters | entropy (bits) | mean | variance |\n|---|---|---|---|\n");
  const struct {
    const char* name;
    bool guided, homomorphic;
  } rows[] = {{"none", false, false},
              {"guided only", true, false},
              {"homomorphic only", false, true},
              {"both", true, true}};
  for (const auto& r : rows) {
    ratslam::frontends::HsiPreprocessorParams p;
    p.use_guided = r.guided;
    p.use_homomorphic = r.homomorphic;
    ratslam::frontends::HsiPreprocessor stage(p);
    const cv::Mat grey = stage.apply(img);
    std::printf("| %s | %.3f | %.2f | %.1f |\n", r.name, ratslam::eval::image_entropy(grey),
                ratslam::eval::pixel_mean(grey), ratslam::eval::pixel_variance(grey));
  }
}

// Arg 0: the default DFT library (FFTW when built with it); 1: cv::dft; 2: FFTW, plans chosen by
// measurement (FFTW_MEASURE) instead of FFTW_ESTIMATE. Returns the label.
const char* choose_dft(const benchmark::State& state, ratslam::frontends::FftLibrary& library) {
  using ratslam::frontends::FftLibrary;
  using ratslam::frontends::FftwPlanning;
  if (state.range(0) == 1) library = FftLibrary::kOpenCv;
  ratslam::frontends::set_fftw_planning(state.range(0) == 2 ? FftwPlanning::kMeasured
                                                            : FftwPlanning::kEstimated);
  if (library == FftLibrary::kOpenCv) return "cv::dft";
  return state.range(0) == 2 ? "fftw measured" : "fftw estimated";
}

void BM_HsiStage(benchmark::State& state) {
  const cv::Mat frame = frame_640x360();
  ratslam::frontends::HsiPreprocessorParams p;
  state.SetLabel(choose_dft(state, p.homomorphic.fft));
  ratslam::frontends::HsiPreprocessor stage(p);
  stage.apply(frame);  // warm-up: caches the filter's transfer function, plans and buffers
  for (auto _ : state) benchmark::DoNotOptimize(stage.apply(frame));
  ratslam::frontends::set_fftw_planning(ratslam::frontends::FftwPlanning::kEstimated);
}
BENCHMARK(BM_HsiStage)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

// BM_HsiStage on one thread (TBB limited to one; the stage's parallel loops then run serially).
void BM_HsiStageOneThread(benchmark::State& state) {
  const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  BM_HsiStage(state);
}
BENCHMARK(BM_HsiStageOneThread)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The HSI stage's parts, each on its own (the stage fuses some of them, so they do not add up
// exactly): /0 the conversion both ways and grey with both filters off, /1 the homomorphic
// filter on I (default DFT library), /2 the guided filter on S (r = 2, eps = 0.8).
void BM_HsiStagePart(benchmark::State& state) {
  const cv::Mat frame = frame_640x360();
  const ratslam::frontends::HsiImage hsi = ratslam::frontends::bgr_to_hsi(frame);
  ratslam::frontends::HsiPreprocessorParams p;
  p.use_guided = p.use_homomorphic = false;
  ratslam::frontends::HsiPreprocessor conversion(p);
  ratslam::frontends::HomomorphicFilter homomorphic(p.homomorphic);
  const char* labels[] = {"conversion + grey", "homomorphic on I", "guided on S"};
  state.SetLabel(labels[state.range(0)]);
  auto run = [&] {
    switch (state.range(0)) {
      case 0:
        return conversion.apply(frame);
      case 1:
        return homomorphic.apply(hsi.i);
      default:
        return ratslam::frontends::guided_filter(hsi.s, hsi.s, p.guided_radius, p.guided_eps);
    }
  };
  run();  // warm-up
  for (auto _ : state) benchmark::DoNotOptimize(run());
}
BENCHMARK(BM_HsiStagePart)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Args as BM_HsiStage's.
void BM_GistDescriptor(benchmark::State& state) {
  const cv::Mat frame = frame_640x360();
  ratslam::frontends::GistParams p;
  state.SetLabel(choose_dft(state, p.fft));
  const ratslam::frontends::GistDescriptor gist(p);
  gist.compute(frame);  // warm-up: builds the filter bank and the DFT plans
  for (auto _ : state) benchmark::DoNotOptimize(gist.compute(frame));
  ratslam::frontends::set_fftw_planning(ratslam::frontends::FftwPlanning::kEstimated);
}
BENCHMARK(BM_GistDescriptor)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  if (!std::filesystem::exists(kFrame)) {
    std::printf("frontend_stages_bench: %s not found; nothing to measure\n", kFrame.c_str());
    return 0;
  }
  print_ablation();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
