// Batch view-template SAD: one query against N templates of 60x10 pixels at +-5 column shifts
// (11 offsets x 500 pixels = 5,500 absolute differences per template), per backend:
//   BM_SadMatch/N/backend   backend 0 = reference, 1 = cpu (no pruning), 2 = cpu (pruning),
//                           3 = vulkan (skipped when no device)
//   BM_FrontEndScan/N/mode  the whole store against the candidates only (see below)
//   BM_ReadTemplates/N/threads   the memory-bandwidth floor: one pass summing the store's bytes
// Counters: per_template = seconds per template per query (so "45n" = 45 ns); read_fraction =
// templates whose pixels the pruned scan read. Templates are a drifting sequence of scenes
// (consecutive ones alike, as along a route); queries are near-copies of random templates at
// random shifts, cycled so consecutive iterations differ. Each run checks its first answer
// against the reference once.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "ratslam/engine/backend.hpp"

namespace {

using namespace ratslam::engine;

constexpr int kWidth = 60, kHeight = 10, kShift = 5;
constexpr std::size_t kBytes = kWidth * kHeight;
constexpr int kQueries = 16;

SadShape bench_shape() {
  SadShape shape;
  shape.width = kWidth;
  shape.height = kHeight;
  shape.shift = kShift;
  return shape;
}

struct Data {
  std::vector<std::uint8_t> templates;  // N row-major templates
  std::vector<std::vector<std::uint8_t>> queries;
  SadMatch first_answer;  // the reference's answer to queries[0]
};

const Data& data(std::size_t n) {
  static std::map<std::size_t, Data> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Data& d = cache[n];
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> start(40, 215), step(-4, 4), drift(-2, 2), jitter(-6, 6);
  d.templates.resize(n * kBytes);
  for (std::size_t i = 0; i < kBytes; ++i) d.templates[i] = static_cast<std::uint8_t>(start(rng));
  for (std::size_t t = 1; t < n; ++t) {
    const int shift = drift(rng);
    for (std::size_t i = 0; i < kBytes; ++i)
      d.templates[t * kBytes + i] = static_cast<std::uint8_t>(
          std::clamp(d.templates[(t - 1) * kBytes + i] + step(rng) + shift, 0, 255));
  }
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::uniform_int_distribution<int> offset(0, 2 * kShift);
  for (int q = 0; q < kQueries; ++q) {
    const std::uint8_t* t = d.templates.data() + pick(rng) * kBytes;
    const int o = offset(rng);
    std::vector<std::uint8_t> query(kBytes);
    for (int y = 0; y < kHeight; ++y)
      for (int c = 0; c < kWidth; ++c) {
        const int src = std::clamp(c - kShift + o, 0, kWidth - 1);
        query[y * kWidth + c] =
            static_cast<std::uint8_t>(std::clamp(t[y * kWidth + src] + jitter(rng), 0, 255));
      }
    d.queries.push_back(std::move(query));
  }
  auto reference = create_backend(BackendKind::kReference)->create_sad_store(bench_shape());
  reference->append(d.templates.data(), n);
  d.first_answer = reference->match(d.queries[0].data(), {});
  return d;
}

// The backend of `kind`, labelling the benchmark with its name; null (the benchmark skipped,
// saying why) where it is unavailable, e.g. no Vulkan device.
std::unique_ptr<ComputeBackend> backend_or_skip(benchmark::State& state, BackendKind kind,
                                                const BackendOptions& options) {
  try {
    std::unique_ptr<ComputeBackend> backend = create_backend(kind, options);
    state.SetLabel(backend->name());
    return backend;
  } catch (const BackendUnavailable& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void BM_SadMatch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int which = static_cast<int>(state.range(1));
  const Data& d = data(n);
  BackendOptions options;
  options.prune = which == 2;
  const BackendKind kind = which == 0   ? BackendKind::kReference
                           : which == 3 ? BackendKind::kVulkan
                                        : BackendKind::kCpu;
  const std::unique_ptr<ComputeBackend> backend = backend_or_skip(state, kind, options);
  if (!backend) return;
  auto store = backend->create_sad_store(bench_shape());
  store->append(d.templates.data(), n);
  const SadMatch check = store->match(d.queries[0].data(), {});
  if (check.template_index != d.first_answer.template_index ||
      check.offset != d.first_answer.offset || check.sad != d.first_answer.sad) {
    state.SkipWithError("answer differs from the reference");
    return;
  }
  std::uint64_t read = 0;
  std::size_t q = 0;
  for (auto _ : state) {
    const SadMatch m = store->match(d.queries[q].data(), {});
    benchmark::DoNotOptimize(m);
    read += m.templates_read;
    q = (q + 1) % kQueries;
  }
  state.counters["per_template"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
  state.counters["read_fraction"] =
      static_cast<double>(read) / (static_cast<double>(n) * state.iterations());
}

// The front end's scan per frame under `[sequence] search = indexed` (issue 22 item 2): the
// whole store (match(), cpu with pruning, what the front end does alone) against the candidate
// templates only (match_among()): kCandidateRuns runs of kRunLength consecutive templates, as
// the index's windows of frames give them, one run around the full scan's answer, so both give
// the same answer (checked for every query before timing).
//   BM_FrontEndScan/N/mode   mode 0 = cpu match() over all N, 1 = cpu match_among(),
//                            2 = vulkan match_among() (shaders/sad_listed.comp over the listed
//                            candidates; not at N = 1M, whose 600 MB upload to lavapipe is not
//                            the point)
constexpr std::size_t kCandidateRuns = 50, kRunLength = 40;  // K = 50 windows of +-20

void BM_FrontEndScan(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int mode = static_cast<int>(state.range(1));
  const Data& d = data(n);
  const std::unique_ptr<ComputeBackend> backend =
      backend_or_skip(state, mode == 2 ? BackendKind::kVulkan : BackendKind::kCpu, {});
  if (!backend) return;
  auto store = backend->create_sad_store(bench_shape());
  store->append(d.templates.data(), n);
  auto full =
      mode == 2 ? create_backend(BackendKind::kCpu)->create_sad_store(bench_shape()) : nullptr;
  if (full) full->append(d.templates.data(), n);
  std::mt19937 rng(99);
  std::uniform_int_distribution<std::size_t> start(0, n - kRunLength);
  std::vector<std::vector<std::uint32_t>> lists;
  for (const std::vector<std::uint8_t>& query : d.queries) {
    const SadMatch answer = (full ? *full : *store).match(query.data(), {});
    std::vector<std::uint32_t> ids;
    for (std::size_t r = 0; r < kCandidateRuns; ++r) {
      const auto best = static_cast<std::size_t>(answer.template_index);
      const std::size_t a =
          r == 0 ? std::min(best - std::min<std::size_t>(best, kRunLength / 2), n - kRunLength)
                 : start(rng);
      for (std::size_t t = a; t < a + kRunLength; ++t) ids.push_back(static_cast<std::uint32_t>(t));
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    const SadMatch among = store->match_among(query.data(), {}, ids.data(), ids.size());
    if (among.template_index != answer.template_index || among.offset != answer.offset ||
        among.sad != answer.sad) {
      state.SkipWithError("the candidates' answer differs from the full scan's");
      return;
    }
    lists.push_back(std::move(ids));
  }
  std::uint64_t read = 0;
  std::size_t q = 0;
  for (auto _ : state) {
    const std::vector<std::uint8_t>& query = d.queries[q];
    const SadMatch m = mode == 0
                           ? store->match(query.data(), {})
                           : store->match_among(query.data(), {}, lists[q].data(), lists[q].size());
    benchmark::DoNotOptimize(m);
    read += m.templates_read;
    q = (q + 1) % kQueries;
  }
  state.counters["templates_read"] =
      static_cast<double>(read) / static_cast<double>(state.iterations());
}

// Sum of every stored byte, on 1 thread or on all (oneTBB): the cost of just reading them.
void BM_ReadTemplates(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const bool parallel = state.range(1) > 1;
  const std::vector<std::uint8_t>& bytes = data(n).templates;
  auto sum_range = [&](std::size_t begin, std::size_t end) {
    std::uint64_t total = 0;
    for (std::size_t i = begin; i < end; i += 4096) {
      std::uint32_t part = 0;  // widening sum in 32-bit lanes (vectorised)
      const std::size_t stop = std::min(end, i + 4096);
      for (std::size_t j = i; j < stop; ++j) part += bytes[j];
      total += part;
    }
    return total;
  };
  for (auto _ : state) {
    std::uint64_t total = 0;
    if (parallel) {
      total = tbb::parallel_reduce(
          tbb::blocked_range<std::size_t>(0, bytes.size(), 64 * 1024), std::uint64_t{0},
          [&](const tbb::blocked_range<std::size_t>& r, std::uint64_t acc) {
            return acc + sum_range(r.begin(), r.end());
          },
          [](std::uint64_t a, std::uint64_t b) { return a + b; });
    } else {
      total = sum_range(0, bytes.size());
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["per_template"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}

void sizes(benchmark::internal::Benchmark* b, int last_arg) {
  for (int n : {1000, 10000, 100000})
    for (int a = 0; a <= last_arg; ++a) b->Args({n, a});
}

BENCHMARK(BM_SadMatch)
    ->Apply([](auto* b) { sizes(b, 3); }) -> Unit(benchmark::kMicrosecond)
        -> UseRealTime();  // oneTBB and GPU work is not in the calling thread's CPU time
BENCHMARK(BM_FrontEndScan)
    ->Apply([](auto* b) {
      for (int n : {10000, 100000, 1000000})
        for (int mode = 0; mode <= (n < 1000000 ? 2 : 1); ++mode) b->Args({n, mode});
    }) -> Unit(benchmark::kMicrosecond) -> UseRealTime();
BENCHMARK(BM_ReadTemplates)
    ->Apply([](auto* b) {
      for (int n : {1000, 10000, 100000}) b->Args({n, 1})->Args({n, 2});
    }) -> Unit(benchmark::kMicrosecond) -> UseRealTime();

}  // namespace

BENCHMARK_MAIN();
