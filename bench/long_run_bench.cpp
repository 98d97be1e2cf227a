// Long run: memory and time per frame as the map grows to 10k, 50k, 100k templates.
//
// Every frame is a new random 60x10 grey image (uniform noise: two such templates differ by about
// 1/3 per pixel on average, far above vt_match_threshold), so every frame creates a view template
// and an experience linked to the previous one: the worst case for growth. The cpu backend, the
// OpenRatSLAM code defaults otherwise, with the St Lucia template geometry (60x10, +-5 shifts).
//
// At each checkpoint it prints the resident set (current and peak, /proc/self/status), the mean
// wall time per frame over the last `window` frames, and the bytes the stored data should take
// (expected_bytes below) next to the measured growth of the resident set since the first
// checkpoint. A plain program (not Google Benchmark): one long run is the measurement.
//
// Usage: long_run_bench [--checkpoints 10000,50000,100000] [--window 1000] [--seed 1]
//                       [--exp-loops N]
// --exp-loops overrides the relaxation passes per frame (default 10, OpenRatSLAM's). With 0 the
// map stores exactly the same experiences and links (relaxation only moves them), so memory is
// the same while time per frame leaves out relaxation, which is O(experiences) per pass.
//
// At each checkpoint it also times relaxation alone: 10 passes (OpenRatSLAM's exp_loops) over a
// copy of the map as it stands, so a run with --exp-loops 0 (which reaches 100k in a fraction of
// the time) still measures what relaxation costs per frame at that size; the copy is released
// before the next frame.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "slam/system.hpp"

namespace {

constexpr int kTemplateWidth = 60, kTemplateHeight = 10, kShift = 5;

// VmRSS / VmHWM of this process, bytes.
struct Resident {
  long long current = 0, peak = 0;
};

Resident resident() {
  std::ifstream status("/proc/self/status");
  Resident r;
  std::string line;
  while (std::getline(status, line)) {
    long long kib = 0;
    if (std::sscanf(line.c_str(), "VmRSS: %lld kB", &kib) == 1) r.current = kib * 1024;
    if (std::sscanf(line.c_str(), "VmHWM: %lld kB", &kib) == 1) r.peak = kib * 1024;
  }
  return r;
}

// What the stored data should occupy once `templates` templates and `experiences` experiences
// (each linked to the previous one) are stored: the host's copy of the template bytes, the cpu
// store's copy with its per-template sums (one pixel total, one region sum per offset), the pose
// cells' record per view cell, and per experience its node, its link and its link-index vector
// (an empty std::vector plus one heap chunk of malloc's minimum size, 32 bytes, for one int).
// Capacity slack of the growing vectors (up to 2x) is not counted.
double expected_bytes(std::size_t templates, std::size_t experiences) {
  const double pixels = kTemplateWidth * kTemplateHeight;
  const double offsets = 2 * kShift + 1;
  const double per_template = pixels             // ViewTemplateMatcher::pixels_
                              + pixels           // cpu SadStore::columns_
                              + 8 + 4 * offsets  // SadStore::totals_, region_
                              + 4 * 8;           // PoseCellNetwork view-cell record (4 doubles)
  const double per_experience =
      sizeof(ratslam::Experience) + sizeof(ratslam::ExperienceLink) + sizeof(std::vector<int>) + 32;
  return per_template * static_cast<double>(templates) +
         per_experience * static_cast<double>(experiences);
}

std::vector<std::size_t> parse_list(const char* text) {
  std::vector<std::size_t> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(std::stoul(item));
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> checkpoints = {10000, 50000, 100000};
  std::size_t window = 1000;
  unsigned seed = 1;
  int exp_loops = -1;  // -1: the default
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--checkpoints")) {
      checkpoints = parse_list(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--window")) {
      window = std::stoul(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--exp-loops")) {
      exp_loops = std::stoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--seed")) {
      seed = static_cast<unsigned>(std::stoul(argv[i + 1]));
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  if (checkpoints.empty() || window == 0) return 2;

  ratslam::SlamConfig config;  // OpenRatSLAM code defaults
  config.view.template_x_size = kTemplateWidth;
  config.view.template_y_size = kTemplateHeight;
  config.view.vt_shift_match = kShift;
  config.view.vt_step_match = 1;
  config.view.vt_match_threshold = 0.085;  // St Lucia's
  if (exp_loops >= 0) config.experience_map.exp_loops = exp_loops;
  ratslam::RatSlamSystem system(config);  // cpu backend

  cv::RNG rng(seed);
  cv::Mat image(kTemplateHeight, kTemplateWidth, CV_8UC1);
  const Resident start = resident();
  std::printf("start: rss %.1f MiB, exp_loops %d\n", start.current / 1048576.0,
              config.experience_map.exp_loops);
  std::printf("%10s %10s %11s %11s %13s %12s %12s %14s %14s %16s\n", "templates", "experiences",
              "ms/frame", "cpu ms", "rss MiB", "peak MiB", "rss growth", "expected",
              "growth/expected", "10 relax cpu ms");

  Resident first{};
  std::size_t first_templates = 0, first_experiences = 0;
  using clock = std::chrono::steady_clock;
  clock::time_point window_start = clock::now();
  std::clock_t window_cpu_start = std::clock();
  std::size_t next = 0;
  const std::size_t frames = checkpoints.back();
  for (std::size_t f = 0; f < frames; ++f) {
    if (f + window == checkpoints[next] || (checkpoints[next] < window && f == 0)) {
      window_start = clock::now();
      window_cpu_start = std::clock();
    }
    rng.fill(image, cv::RNG::UNIFORM, 0, 256);
    system.step(image, ratslam::ChannelOrder::kBGR, {1.0, 0.05, f == 0 ? 0.0 : 0.1});
    if (f + 1 != checkpoints[next]) continue;

    const double ms =
        std::chrono::duration<double, std::milli>(clock::now() - window_start).count() /
        static_cast<double>(std::min(window, f + 1));
    const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - window_cpu_start) /
                          CLOCKS_PER_SEC / static_cast<double>(std::min(window, f + 1));
    const Resident now = resident();
    double relax_ms = 0.0;
    {
      constexpr int kPasses = 10;
      ratslam::ExperienceMap copy = system.experience_map();
      const std::clock_t relax_start = std::clock();
      for (int pass = 0; pass < kPasses; ++pass) copy.relax_once();
      relax_ms = 1000.0 * static_cast<double>(std::clock() - relax_start) / CLOCKS_PER_SEC;
    }
    const std::size_t templates = system.view_cells().size();
    const std::size_t experiences = system.experience_map().experiences().size();
    if (next == 0) {
      first = now;
      first_templates = templates;
      first_experiences = experiences;
    }
    const double growth = static_cast<double>(now.current - first.current);
    const double expected =
        expected_bytes(templates, experiences) - expected_bytes(first_templates, first_experiences);
    std::printf("%10zu %10zu %11.3f %11.3f %13.1f %12.1f %11.1fM %13.1fM %14s %16.3f\n", templates,
                experiences, ms, cpu_ms, now.current / 1048576.0, now.peak / 1048576.0,
                growth / 1048576.0, expected / 1048576.0,
                next == 0 ? "-" : std::to_string(growth / expected).substr(0, 5).c_str(), relax_ms);
    std::fflush(stdout);
    if (++next == checkpoints.size()) break;
  }
  std::printf("bytes expected per template %.0f, per experience %.0f\n", expected_bytes(1, 0),
              expected_bytes(0, 1));
  return 0;
}
