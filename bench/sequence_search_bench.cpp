// Sequence matching, the online step of one frame, per backend (0 = reference, 1 = cpu,
// 2 = vulkan, skipped when no device), at N entries, L = 10, speeds {0.8 .. 1.2}, R = 10:
//   BM_PushAndSearch/N/backend   push_column (enhancement) + search over every end
//   BM_Push/N/backend            push_column alone
//   BM_Search/N/backend          search alone (the resident columns unchanged)
//   BM_Enhance/N/R/backend       push_column alone at enhancement radius R (cpu, vulkan)
// and the whole online step on cpu, the distance column included:
//   BM_OnlineFrame/N/width/height/shift   cpu SadTemplateStore::similarity(query, 1) of N 8-bit
//                                         templates, conversion to float, push_column, search
//   BM_SadColumn/N/width/height/shift     the similarity() column alone
// Columns are random distances with a planted route, cycled so consecutive frames differ; each
// configuration checks that the route's end wins once. Counter process_cpu_ms: CPU time of the
// whole process (every oneTBB thread) per iteration, which waiting for a shared core does not
// inflate, unlike the wall time.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>
#include <tuple>
#include <vector>

#include "ratslam/engine/backend.hpp"

namespace {

using namespace ratslam::engine;

// CPU seconds used by the process so far, all threads.
double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

// Records process_cpu_ms per iteration for the timing loop it spans.
class ProcessCpu {
 public:
  explicit ProcessCpu(benchmark::State& state) : state_(state), start_(process_cpu_seconds()) {}
  ~ProcessCpu() {
    state_.counters["process_cpu_ms"] = benchmark::Counter((process_cpu_seconds() - start_) * 1e3,
                                                           benchmark::Counter::kAvgIterations);
  }

 private:
  benchmark::State& state_;
  double start_;
};

constexpr int kColumns = 16;  // distinct columns, cycled
constexpr std::size_t kPlantedEnd = 54321;

// kColumns columns of n random distances in [100, 200), with low ones along a speed-1 route
// that ends at kPlantedEnd in column kColumns - 1.
const std::vector<std::vector<float>>& columns(std::size_t n) {
  static std::map<std::size_t, std::vector<std::vector<float>>> cache;
  auto& out = cache[n];
  if (!out.empty()) return out;
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> noise(100.0f, 200.0f);
  for (int t = 0; t < kColumns; ++t) {
    std::vector<float> column(n);
    for (float& d : column) d = noise(rng);
    const std::size_t at = (kPlantedEnd % n) + t + 1 - kColumns;
    column[at] = 20.0f;
    out.push_back(std::move(column));
  }
  return out;
}

std::unique_ptr<ComputeBackend> backend_or_skip(benchmark::State& state, int which) {
  const BackendKind kind = which == 0   ? BackendKind::kReference
                           : which == 1 ? BackendKind::kCpu
                                        : BackendKind::kVulkan;
  try {
    auto backend = create_backend(kind);
    state.SetLabel(backend->name());
    return backend;
  } catch (const BackendUnavailable& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

// A search with the kColumns columns pushed (so the route is complete); nullptr (and the state
// skipped) when the backend is missing or the route does not win.
std::unique_ptr<SequenceSearch> loaded_search(benchmark::State& state, ComputeBackend& backend,
                                              std::size_t n) {
  auto search = backend.create_sequence_search(SequenceSearchParams{});
  for (const auto& column : columns(n)) search->push_column(column.data(), n);
  if (search->search(0, n).end != static_cast<std::int64_t>(kPlantedEnd % n)) {
    state.SkipWithError("the planted route did not win");
    return nullptr;
  }
  return search;
}

void BM_PushAndSearch(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto backend = backend_or_skip(state, static_cast<int>(state.range(1)));
  if (!backend) return;
  auto search = loaded_search(state, *backend, n);
  if (!search) return;
  std::size_t t = 0;
  ProcessCpu cpu_time(state);
  for (auto _ : state) {
    search->push_column(columns(n)[t].data(), n);
    benchmark::DoNotOptimize(search->search(0, n));
    t = (t + 1) % kColumns;
  }
}

void BM_Push(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto backend = backend_or_skip(state, static_cast<int>(state.range(1)));
  if (!backend) return;
  auto search = loaded_search(state, *backend, n);
  if (!search) return;
  std::size_t t = 0;
  ProcessCpu cpu_time(state);
  for (auto _ : state) {
    search->push_column(columns(n)[t].data(), n);
    t = (t + 1) % kColumns;
  }
}

// push_column alone at enhancement radius R: BM_Enhance/N/R/backend. The cpu enhancement is
// O(n) whatever R, reference and vulkan O(n * R) (sequence_search.hpp).
void BM_Enhance(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto backend = backend_or_skip(state, static_cast<int>(state.range(2)));
  if (!backend) return;
  SequenceSearchParams params;
  params.enhancement_radius = static_cast<int>(state.range(1));
  auto search = backend->create_sequence_search(params);
  std::size_t t = 0;
  ProcessCpu cpu_time(state);
  for (auto _ : state) {
    search->push_column(columns(n)[t].data(), n);
    t = (t + 1) % kColumns;
  }
}

void BM_Search(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto backend = backend_or_skip(state, static_cast<int>(state.range(1)));
  if (!backend) return;
  auto search = loaded_search(state, *backend, n);
  if (!search) return;
  ProcessCpu cpu_time(state);
  for (auto _ : state) benchmark::DoNotOptimize(search->search(0, n));
}

// N random templates of width x height and 16 queries, per shape.
struct SadData {
  std::vector<std::uint8_t> templates, queries;
};
const SadData& sad_data(std::size_t n, int width, int height) {
  static std::map<std::tuple<std::size_t, int, int>, SadData> cache;
  SadData& d = cache[{n, width, height}];
  if (!d.templates.empty()) return d;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pixel(0, 255);
  const std::size_t bytes = static_cast<std::size_t>(width) * height;
  d.templates.resize(n * bytes);
  for (auto& p : d.templates) p = static_cast<std::uint8_t>(pixel(rng));
  d.queries.resize(kColumns * bytes);
  for (auto& p : d.queries) p = static_cast<std::uint8_t>(pixel(rng));
  return d;
}

std::unique_ptr<SadTemplateStore> cpu_sad_store(benchmark::State& state, ComputeBackend& cpu) {
  const auto n = static_cast<std::size_t>(state.range(0));
  SadShape shape;
  shape.width = static_cast<int>(state.range(1));
  shape.height = static_cast<int>(state.range(2));
  shape.shift = static_cast<int>(state.range(3));
  auto store = cpu.create_sad_store(shape);
  store->append(sad_data(n, shape.width, shape.height).templates.data(), n);
  state.SetLabel(cpu.name() + ", " + std::to_string(shape.width) + "x" +
                 std::to_string(shape.height) + " shift " + std::to_string(shape.shift));
  return store;
}

void BM_SadColumn(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto cpu = create_backend(BackendKind::kCpu);
  auto store = cpu_sad_store(state, *cpu);
  const SadData& d =
      sad_data(n, static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  const std::size_t bytes = d.queries.size() / kColumns;
  std::vector<std::uint32_t> sad(n);
  std::size_t q = 0;
  ProcessCpu cpu_time(state);
  for (auto _ : state) {
    store->similarity(d.queries.data() + q * bytes, 1, sad.data());
    benchmark::DoNotOptimize(sad.data());
    q = (q + 1) % kColumns;
  }
}

void BM_OnlineFrame(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  auto cpu = create_backend(BackendKind::kCpu);
  auto store = cpu_sad_store(state, *cpu);
  const SadData& d =
      sad_data(n, static_cast<int>(state.range(1)), static_cast<int>(state.range(2)));
  const std::size_t bytes = d.queries.size() / kColumns;
  auto search = cpu->create_sequence_search(SequenceSearchParams{});
  std::vector<std::uint32_t> sad(n);
  std::vector<float> distances(n);
  auto frame = [&](std::size_t q) {
    store->similarity(d.queries.data() + q * bytes, 1, sad.data());
    std::copy(sad.begin(), sad.end(), distances.begin());  // the column as floats
    search->push_column(distances.data(), n);
  };
  for (int q = 0; q < SequenceSearchParams{}.length; ++q) frame(q);
  std::size_t q = 0;
  ProcessCpu cpu_time(state);
  for (auto _ : state) {
    frame(q);
    benchmark::DoNotOptimize(search->search(0, n));
    q = (q + 1) % kColumns;
  }
}

void backends(benchmark::internal::Benchmark* b) {
  for (int which : {0, 1, 2}) b->Args({100000, which});
  b->Args({1000000, 1});
}

void shapes(benchmark::internal::Benchmark* b) {
  b->Args({100000, 32, 16, 0})->Args({100000, 32, 16, 5})->Args({100000, 16, 8, 0});
}

BENCHMARK(BM_PushAndSearch)->Apply(backends)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Push)->Apply(backends)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Enhance)
    ->ArgsProduct({{100000}, {10, 100, 1000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Search)->Apply(backends)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SadColumn)->Apply(shapes)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OnlineFrame)->Apply(shapes)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
