// Pose-cell step on OpenRatSLAM's 30x30x36 grid (excitation 7^3, inhibition 5^3, global
// inhibition 2e-5) with a realistic activity packet: 20 steps from a single active cell first.
//   BM_PosecellStep/backend   0 = reference, 1 = cpu, 2 = vulkan (skipped when no device)
// The same packet is copied in before every step (outside the timing) so each iteration does
// the same work. Counter: cells = grid cells processed per second. The first step is checked
// against the reference once.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "ratslam/engine/backend.hpp"

namespace {

using namespace ratslam::engine;

PoseCellStepParams params() {
  PoseCellStepParams p;
  p.dim_xy = 30;
  p.dim_th = 36;
  p.excite_dim = 7;
  p.inhibit_dim = 5;
  p.excite_weights = gaussian_kernel_3d(7, 1.0);
  p.inhibit_weights = gaussian_kernel_3d(5, 2.0);
  p.global_inhibition = 0.00002;
  return p;
}

const std::vector<double>& packet() {
  static const std::vector<double> grid = [] {
    std::vector<double> g(30 * 30 * 36, 0.0);
    g[(18 * 30 + 15) * 30 + 15] = 1.0;
    auto reference = create_backend(BackendKind::kReference);
    for (int i = 0; i < 20; ++i) reference->posecell_step(g.data(), params());
    return g;
  }();
  return grid;
}

void BM_PosecellStep(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  std::unique_ptr<ComputeBackend> backend;
  try {
    backend = create_backend(which == 0   ? BackendKind::kReference
                             : which == 1 ? BackendKind::kCpu
                                          : BackendKind::kVulkan);
  } catch (const BackendUnavailable& e) {
    state.SkipWithError(e.what());
    return;
  }
  state.SetLabel(backend->name());
  const PoseCellStepParams p = params();
  const std::vector<double>& start = packet();
  std::vector<double> want = start, grid = start;
  create_backend(BackendKind::kReference)->posecell_step(want.data(), p);
  backend->posecell_step(grid.data(), p);
  double max_error = 0.0;
  for (std::size_t i = 0; i < grid.size(); ++i)
    max_error = std::max(max_error, std::abs(grid[i] - want[i]));
  if (max_error > 1e-5 * *std::max_element(want.begin(), want.end())) {
    state.SkipWithError("result differs from the reference");
    return;
  }
  std::size_t active = 0;
  for (double v : start) active += v > 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    grid = start;
    state.ResumeTiming();
    backend->posecell_step(grid.data(), p);
    benchmark::DoNotOptimize(grid.data());
  }
  state.counters["cells"] = benchmark::Counter(static_cast<double>(grid.size()),
                                               benchmark::Counter::kIsIterationInvariantRate);
  state.counters["active_cells"] = static_cast<double>(active);
}

BENCHMARK(BM_PosecellStep)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
