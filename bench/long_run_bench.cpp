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
//                       [--exp-loops N] [--bounded-loops 200] [--robust dcs] [--map-only]
// --map-only grows the experience map alone (same motion, one experience per frame) and prints
// only the map-cost lines: the map's cost does not depend on the templates.
// --exp-loops overrides the relaxation passes per frame (default 10, OpenRatSLAM's). With 0 the
// map stores exactly the same experiences and links (relaxation only moves them), so memory is
// the same while time per frame leaves out relaxation, which is O(experiences) per pass.
//
// At each checkpoint it also times relaxation alone: 10 passes (OpenRatSLAM's exp_loops) over a
// copy of the map as it stands, so a run with --exp-loops 0 (which reaches 100k in a fraction of
// the time) still measures what relaxation costs per frame at that size; the copy is released
// before the next frame.
//
// Map cost per frame at each checkpoint, on copies of the map (the run itself is not changed):
// a frame without a loop (one new experience: apply(kCreateNode), mean over 100) for full
// relaxation (exp_loops 10), bounded relaxation (exp_bounded_loops, --bounded-loops) and the
// Ceres back end (map_solver ceres, --robust); and the cost of one frame that adds a loop link
// (a link to the experience ten laps back, 0.5 m off: the route is a 20 m circle, 1257 frames a
// lap) for bounded relaxation and for Ceres, whose first solve also builds the whole problem
// (a restored map) and whose second is the incremental one of a running system.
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

#include "count_list.hpp"
#include "slam/experience_map.hpp"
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

double cpu_ms_since(std::clock_t start) {
  return 1000.0 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

// Mean CPU ms of apply(kCreateNode) over `frames` new experiences, each after 0.1 s of driving.
double new_experience_ms(ratslam::ExperienceMap& map, int frames) {
  const std::clock_t start = std::clock();
  for (int i = 0; i < frames; ++i) {
    map.on_odometry(1.0, 0.05, 0.1);
    const int id = static_cast<int>(map.experiences().size());
    map.apply({ratslam::ExperienceActionType::kCreateNode, map.current_id(), id, 0.0}, 0);
  }
  return cpu_ms_since(start) / frames;
}

// CPU ms of one frame that adds a loop link to the experience `back` frames ago, after moving
// 0.5 m so the link disagrees with the stored poses.
double loop_link_ms(ratslam::ExperienceMap& map, int back) {
  map.on_odometry(5.0, 0.0, 0.1);
  const int dest = static_cast<int>(map.experiences().size()) - back;
  const std::clock_t start = std::clock();
  map.apply({ratslam::ExperienceActionType::kCreateEdge, map.current_id(), dest, 0.0}, 0);
  return cpu_ms_since(start);
}

// The same map under other back-end settings (restore: the state carries no settings).
ratslam::ExperienceMap with_params(const ratslam::ExperienceMap& map,
                                   const ratslam::ExperienceMapParams& params) {
  ratslam::ExperienceMap out(params);
  out.restore(map.state());
  return out;
}

// One line: the map cost per frame at this size (see the header comment).
void print_map_cost(const ratslam::ExperienceMap& map, const ratslam::ExperienceMapParams& base,
                    int bounded_loops, const std::string& robust) {
  constexpr int kFrames = 100, kLap = 1257;
  const std::size_t experiences = map.experiences().size();
  ratslam::ExperienceMapParams full = base;
  full.exp_loops = 10;
  full.exp_bounded_loops = 0;
  ratslam::ExperienceMapParams bounded = full;
  bounded.exp_bounded_loops = bounded_loops;
  ratslam::ExperienceMapParams ceres = full;
  ceres.map_solver = "ceres";
  ceres.map_robust = robust;
  ratslam::ExperienceMap full_map = with_params(map, full);
  const double full_ms = new_experience_ms(full_map, kFrames);
  ratslam::ExperienceMap bounded_map = with_params(map, bounded);
  const double bounded_ms = new_experience_ms(bounded_map, kFrames);
  ratslam::ExperienceMap ceres_map = with_params(map, ceres);
  const double ceres_ms = new_experience_ms(ceres_map, kFrames);
  double bounded_loop_ms = 0.0, ceres_first_ms = 0.0, ceres_next_ms = 0.0;
  if (experiences > 10 * kLap + 10) {
    ratslam::ExperienceMap b = with_params(map, bounded);
    bounded_loop_ms = loop_link_ms(b, 10 * kLap);
    ratslam::ExperienceMap c = with_params(map, ceres);
    ceres_first_ms = loop_link_ms(c, 10 * kLap);
    new_experience_ms(c, 1);  // a new experience, so the next loop is a new link
    const std::size_t links = c.links().size();
    ceres_next_ms = loop_link_ms(c, 10 * kLap);
    if (c.links().size() != links + 1) std::fprintf(stderr, "the second loop made no link\n");
  }
  std::printf(
      "  map cost at %zu experiences, cpu ms per frame without a loop: full relax (10 "
      "passes) %.3f, bounded relax %.4f, ceres %.4f; a frame adding a loop link: bounded "
      "relax (%d passes) %.1f, ceres %s first solve (builds the problem) %.1f, next "
      "(incremental) %.1f\n",
      experiences, full_ms, bounded_ms, ceres_ms, bounded_loops, bounded_loop_ms, robust.c_str(),
      ceres_first_ms, ceres_next_ms);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> checkpoints = {10000, 50000, 100000};
  std::size_t window = 1000;
  unsigned seed = 1;
  int exp_loops = -1;  // -1: the default
  int bounded_loops = 200;
  bool map_only = false;
  std::string robust = "dcs";
  for (int i = 1; i < argc; i += 2) {
    if (!std::strcmp(argv[i], "--map-only")) {
      map_only = true;
      --i;  // a flag: no value
    } else if (i + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n", argv[i]);
      return 2;
    } else if (!std::strcmp(argv[i], "--checkpoints")) {
      checkpoints = ratslam::bench::parse_count_list(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--window")) {
      window = std::stoul(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--exp-loops")) {
      exp_loops = std::stoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--bounded-loops")) {
      bounded_loops = std::stoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--robust")) {
      robust = argv[i + 1];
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
  if (map_only) {
    // The experience map alone, grown by the same motion with one experience per frame (what
    // the full run makes too): its cost does not depend on the templates, and this reaches
    // 100k in seconds rather than the better part of an hour.
    ratslam::ExperienceMapParams grow = config.experience_map;
    grow.exp_loops = 0;  // a chain of exact links: relaxation would not move it anyway
    ratslam::ExperienceMap map(grow);
    std::size_t next_checkpoint = 0;
    for (std::size_t f = 0; f < checkpoints.back(); ++f) {
      map.on_odometry(1.0, 0.05, f == 0 ? 0.0 : 0.1);
      map.apply(
          {ratslam::ExperienceActionType::kCreateNode, map.current_id(), static_cast<int>(f), 0.0},
          0);
      if (f + 1 == checkpoints[next_checkpoint]) {
        print_map_cost(map, config.experience_map, bounded_loops, robust);
        ++next_checkpoint;
      }
    }
    return 0;
  }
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
    print_map_cost(system.experience_map(), config.experience_map, bounded_loops, robust);
    if (++next == checkpoints.size()) break;
  }
  std::printf("bytes expected per template %.0f, per experience %.0f\n", expected_bytes(1, 0),
              expected_bytes(0, 1));
  return 0;
}
