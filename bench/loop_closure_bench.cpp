// Loop closures at scale: the CPU time of the frame that closes a loop, for the map back ends,
// as the experience map grows to 100k and 1M experiences (issue 22 item 5).
//
//   loop_closure_bench [--checkpoints 100000,1000000] [--local-size 500] [--loops 20]
//                      [--whole-up-to 1000000] [--back-laps 10] [--robust dcs]
//
// The map alone is grown as long_run_bench --map-only grows it (one experience per 0.1 s frame
// at 1 m/s on a 20 m circle, a chain of exact links). At each checkpoint, on copies of the map
// (restore: the state carries no settings), a loop-closure frame is one apply(kCreateEdge) to
// the experience --back-laps laps back after 0.5 m of driving, so the new link disagrees with
// the stored poses by 0.5 m. Timed: bounded relaxation (200 passes), the whole-graph Ceres solve
// (its first solve builds the problem, as after a restore; the next is the incremental one of a
// running system) up to --whole-up-to experiences, and the local solve (map_local_size
// --local-size): its first solve (which also indexes the graph's links), then --loops loop
// closures each after one new experience (p50 and max), then the run's closing whole solve
// (finish_run). Also printed: how far the new loop link still misfits after each solve (a local
// solve that bought its speed by not fitting the loop would show there) and the solves that did
// not converge.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "count_list.hpp"
#include "slam/experience_map.hpp"

namespace {

constexpr int kLap = 1257;  // frames per lap: 2 pi / (0.05 rad/s * 0.1 s)

double cpu_ms_since(std::clock_t start) {
  return 1000.0 * static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

void new_experience(ratslam::ExperienceMap& map) {
  map.on_odometry(1.0, 0.05, 0.1);
  const int id = static_cast<int>(map.experiences().size());
  map.apply({ratslam::ExperienceActionType::kCreateNode, map.current_id(), id, 0.0}, 0);
}

// How far the newest link puts its `to` from where `to` is, m.
double newest_link_misfit(const ratslam::ExperienceMap& map) {
  const ratslam::ExperienceLink& l = map.links().back();
  const ratslam::Experience& a = map.experiences()[l.from];
  const ratslam::Experience& b = map.experiences()[l.to];
  return std::hypot(b.x - a.x - l.d * std::cos(a.th + l.heading_rad),
                    b.y - a.y - l.d * std::sin(a.th + l.heading_rad));
}

struct LoopFrame {
  double ms = 0.0;      // CPU
  double misfit = 0.0;  // of the new link after the frame, m
};

// One frame that adds a loop link to the experience `back` frames ago, after 0.5 m of driving.
LoopFrame loop_frame(ratslam::ExperienceMap& map, int back) {
  map.on_odometry(5.0, 0.0, 0.1);
  const int dest = static_cast<int>(map.experiences().size()) - back;
  const std::size_t links = map.links().size();
  const std::clock_t start = std::clock();
  map.apply({ratslam::ExperienceActionType::kCreateEdge, map.current_id(), dest, 0.0}, 0);
  LoopFrame f{cpu_ms_since(start), 0.0};
  if (map.links().size() != links + 1) std::fprintf(stderr, "the loop frame made no link\n");
  f.misfit = newest_link_misfit(map);
  return f;
}

ratslam::ExperienceMap with_params(const ratslam::ExperienceMap& map,
                                   const ratslam::ExperienceMapParams& params) {
  ratslam::ExperienceMap out(params);
  out.restore(map.state());
  return out;
}

struct Options {
  std::vector<std::size_t> checkpoints = {100000, 1000000};
  int local_size = 500;
  int loops = 20;
  std::size_t whole_up_to = 1000000;
  int back_laps = 10;
  std::string robust = "dcs";
};

// long: one checkpoint's measurements in the order printed, each a few lines.
void measure(const ratslam::ExperienceMap& map, const Options& o) {
  const std::size_t n = map.experiences().size();
  const int back = o.back_laps * kLap;
  ratslam::ExperienceMapParams whole;
  whole.exp_loops = 0;
  whole.map_solver = "ceres";
  whole.map_robust = o.robust;
  std::printf("%zu experiences (loop span %d experiences):\n", n, back);
  if (n <= o.whole_up_to) {
    ratslam::ExperienceMapParams bounded;
    bounded.exp_loops = 0;
    bounded.exp_bounded_loops = 200;
    ratslam::ExperienceMap b = with_params(map, bounded);
    const LoopFrame fb = loop_frame(b, back);
    std::printf("  bounded relax (200 passes): %.1f ms, new link misfit %.3f m\n", fb.ms,
                fb.misfit);
    ratslam::ExperienceMap c = with_params(map, whole);
    const LoopFrame first = loop_frame(c, back);
    new_experience(c);
    const LoopFrame next = loop_frame(c, back);
    std::printf(
        "  ceres whole graph: first solve (builds the problem) %.1f ms, next (incremental) "
        "%.1f ms, new link misfit %.3f m; not converged %zu of %zu\n",
        first.ms, next.ms, next.misfit, c.solve_counts().not_converged, c.solve_counts().whole);
  }
  ratslam::ExperienceMapParams local = whole;
  local.map_local_size = o.local_size;
  ratslam::ExperienceMap l = with_params(map, local);
  const LoopFrame first = loop_frame(l, back);
  std::vector<double> ms;
  double worst_misfit = 0.0;
  for (int k = 0; k < o.loops; ++k) {
    new_experience(l);
    const LoopFrame f = loop_frame(l, back);
    ms.push_back(f.ms);
    worst_misfit = std::max(worst_misfit, f.misfit);
  }
  std::sort(ms.begin(), ms.end());
  const double p50 = ms.empty() ? 0.0 : ms[ms.size() / 2];
  const double max = ms.empty() ? 0.0 : ms.back();
  std::printf(
      "  ceres local (%d experiences): first solve (indexes the links) %.2f ms; %d loop "
      "closures: p50 %.2f ms, max %.2f ms, new link misfit <= %.3f m; not converged %zu of "
      "%zu\n",
      o.local_size, first.ms, o.loops, p50, max, worst_misfit, l.solve_counts().not_converged,
      l.solve_counts().local);
  if (n <= o.whole_up_to) {
    const std::clock_t start = std::clock();
    l.finish_run();
    std::printf("  ceres local, the run's closing whole solve: %.1f ms (%s)\n", cpu_ms_since(start),
                l.solve_counts().not_converged > 0 ? "some solve did not converge" : "converged");
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; i += 2) {
    if (i + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n", argv[i]);
      return 2;
    }
    const char* v = argv[i + 1];
    if (!std::strcmp(argv[i], "--checkpoints")) {
      o.checkpoints = ratslam::bench::parse_count_list(v);
    } else if (!std::strcmp(argv[i], "--local-size")) {
      o.local_size = std::stoi(v);
    } else if (!std::strcmp(argv[i], "--loops")) {
      o.loops = std::stoi(v);
    } else if (!std::strcmp(argv[i], "--whole-up-to")) {
      o.whole_up_to = std::stoul(v);
    } else if (!std::strcmp(argv[i], "--back-laps")) {
      o.back_laps = std::stoi(v);
    } else if (!std::strcmp(argv[i], "--robust")) {
      o.robust = v;
    } else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  std::sort(o.checkpoints.begin(), o.checkpoints.end());
  if (o.checkpoints.empty() || o.loops < 1 ||
      o.checkpoints.front() <= static_cast<std::size_t>(o.back_laps * kLap + 1)) {
    std::fprintf(stderr, "every checkpoint must exceed the loop span (%d experiences)\n",
                 o.back_laps * kLap);
    return 2;
  }
  ratslam::ExperienceMapParams grow;
  grow.exp_loops = 0;  // a chain of exact links: relaxation would not move it anyway
  ratslam::ExperienceMap map(grow);
  std::size_t next = 0;
  for (std::size_t f = 0; f < o.checkpoints.back(); ++f) {
    map.on_odometry(1.0, 0.05, f == 0 ? 0.0 : 0.1);
    map.apply(
        {ratslam::ExperienceActionType::kCreateNode, map.current_id(), static_cast<int>(f), 0.0},
        0);
    if (f + 1 == o.checkpoints[next]) {
      measure(map, o);
      ++next;
    }
  }
  return 0;
}
