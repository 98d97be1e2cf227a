// Indexed sequence search (`[sequence] search = indexed`), the sequence part of one online frame
// at N stored frames, on the host (cpu backend's descriptor store):
//   BM_IndexedSequenceFrame/frames:N/F/K/W
//                               IndexedSequenceSearch::search (index vector, one index query,
//                               the windows' distances read back from the store, enhancement,
//                               lines, best and second) + the frame stored (its index vector,
//                               one HNSW insertion, its descriptor appended)
// with Nordland's settings (64x32 8-bit templates, no shifts, L = 20, R = 5, speeds 0.8 .. 1.2,
// 4x4 cells, M = 50; F frames per index item, K candidates, window ±W as the arguments say: the
// defaults F = L, K = 50, W = 20, and K = 20 to show what K costs). The stored frames are a
// generated route of N places whose look changes smoothly from place to place (blocks interpolated
// between random looks every 8 places, pixel noise); the timed frames revisit its places from N / 2
// on with other noise, so the windows are those of a real revisit. Each configuration checks that
// the revisit is found (the best end within 2 of the true place for most frames). Counters: p50_ms,
// p90_ms: per-frame thread CPU time percentiles (the work is single-threaded; CPU time is not
// inflated by waiting for a shared core); build_s: the index's construction time for the N frames
// (setup, not timed); index_mb: the index's bytes.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <memory>
#include <random>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "sequence_matching/distance_column_store.hpp"
#include "sequence_matching/indexed_sequence_search.hpp"

namespace {

namespace sm = ratslam::sequence_matching;

constexpr int kWidth = 64, kHeight = 32;

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Place p's look: 8 x 4 blocks interpolated between random looks p / 8 and p / 8 + 1, plus noise.
sm::FrameDescriptor place(std::size_t p, std::uint32_t noise_seed) {
  auto look = [](std::size_t k, int block) {
    std::uint64_t h =
        (k + 1) * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(block) * 0xBF58476D1CE4E5B9ull;
    h ^= h >> 31;
    h *= 0x94D049BB133111EBull;
    h ^= h >> 29;
    return static_cast<double>(h % 200) + 28.0;
  };
  const double a = static_cast<double>(p % 8) / 8.0;
  std::minstd_rand noise(static_cast<std::uint32_t>(p) * 7919u + noise_seed);
  std::uniform_int_distribution<int> jitter(-6, 6);
  sm::FrameDescriptor d;
  d.bytes.resize(kWidth * kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      const int block = (y / 8) * 8 + x / 8;
      const double v = (1 - a) * look(p / 8, block) + a * look(p / 8 + 1, block) + jitter(noise);
      d.bytes[static_cast<std::size_t>(y * kWidth + x)] =
          static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  return d;
}

sm::SequenceParams nordland_params(int frames, int candidates, int window) {
  sm::SequenceParams p;
  p.index_window = window;
  p.index_frames = frames;
  p.index_candidates = candidates;
  p.length = 20;
  p.enhancement_radius = 5;
  p.uniqueness_radius = 10;
  p.exclude_recent = 50;
  p.search = "indexed";
  p.validate();
  return p;
}

void BM_IndexedSequenceFrame(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  sm::DescriptorLayout layout;
  layout.sad_shape = {kWidth, kHeight, 0, 1, false};
  std::shared_ptr<ratslam::engine::ComputeBackend> backend =
      ratslam::engine::create_backend(ratslam::engine::BackendKind::kCpu);
  sm::DistanceColumnStore store(layout, backend);
  const sm::SequenceParams params =
      nordland_params(static_cast<int>(state.range(1)), static_cast<int>(state.range(2)),
                      static_cast<int>(state.range(3)));
  sm::IndexedSequenceSearch search(layout, params);
  // The windows' distances straight from the store (SequenceViewCells does the same).
  const auto read = [&](const std::uint8_t* query, const ratslam::engine::StoreRange* ranges,
                        std::size_t count,
                        float* out) { store.distances(query, ranges, count, out); };
  const auto build_start = std::chrono::steady_clock::now();
  for (std::size_t p = 0; p < n; ++p) {
    const sm::FrameDescriptor d = place(p, 1);
    store.append(d);
    search.replay_stored(d.bytes.data(), nullptr);
  }
  // The revisit starts at place n / 2: its first L frames fill the query ring (and insert every
  // stored end into the graph).
  std::size_t revisit = n / 2;
  const auto one_frame = [&]() {
    const sm::FrameDescriptor d = place(revisit, 2);
    const std::size_t stored = store.size();
    const auto outcome = search.search(d, stored, stored - 50, read);
    search.store_last_query();
    store.append(d);
    return std::make_pair(outcome, revisit++);
  };
  for (int i = 0; i < params.length; ++i) one_frame();
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
  std::vector<double> ms;
  std::size_t correct = 0;
  for (auto _ : state) {
    const double start = thread_cpu_seconds();
    const auto [outcome, truth] = one_frame();
    ms.push_back(1e3 * (thread_cpu_seconds() - start));
    const long long gap = outcome.result.end - static_cast<long long>(truth);
    correct += outcome.result.end >= 0 && gap >= -2 && gap <= 2;
    benchmark::DoNotOptimize(outcome);
  }
  if (correct * 10 < ms.size() * 9) state.SkipWithError("the revisit was not found");
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[ms.size() * 9 / 10];
  state.counters["build_s"] = build_s;
  state.counters["index_mb"] = static_cast<double>(search.index().bytes()) / (1 << 20);
  state.counters["found"] = static_cast<double>(correct) / static_cast<double>(ms.size());
}
BENCHMARK(BM_IndexedSequenceFrame)
    ->ArgNames({"frames", "F", "K", "W"})
    ->Args({10000, 20, 50, 20})
    ->Args({10000, 20, 20, 20})
    ->Args({100000, 20, 50, 20})
    ->Args({100000, 20, 20, 20})
    ->Args({1000000, 20, 50, 20})
    ->Iterations(500)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
