// Throughput of the Vulkan backend's kernels, standalone: needs only ratslam_engine_vulkan and
// the Vulkan loader (no Google Benchmark, OpenCV or TBB), so bench/gpu.sh can build and run it
// on a GPU machine with nothing else installed. Per kernel and N: median wall time of one call
// (query upload, dispatch, readback, host reduction) over repeats with varying queries, ns per
// stored template, and GB/s of stored template bytes read. Each configuration checks its answer
// once (a planted exact match must be found). Sequence matching: the online step (push_column +
// search at N entries) and a batch (the N x N similarity matrix of 64x32 queries, then per query
// push_column + search), each checked on a planted route or template.
//
//   vulkan_kernels_bench [--device NAME|INDEX] [--validation] [--max-n N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "ratslam/engine/backend.hpp"
#include "ratslam/engine/vulkan_diagnostics.hpp"
#if __has_include("backend_factories.hpp")  // engine-only build: no backend.cpp (spdlog, TBB)
#include "backend_factories.hpp"
#define RATSLAM_BENCH_FACTORY(options) ratslam::engine::create_vulkan_backend(options, false)
#else
#define RATSLAM_BENCH_FACTORY(options) \
  ratslam::engine::create_backend(ratslam::engine::BackendKind::kVulkan, options)
#endif

namespace {

using namespace ratslam::engine;
using Clock = std::chrono::steady_clock;

// Median seconds of f(i) over repeats: at least 3 and at most 25 calls, about 0.5 s in all.
template <typename F>
double median_seconds(F&& f) {
  f(0);  // warm-up: pipeline caches, first-touch of readback memory
  std::vector<double> times;
  double total = 0.0;
  for (int i = 1; times.size() < 3 || (total < 0.5 && times.size() < 25); ++i) {
    const auto start = Clock::now();
    f(i);
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    times.push_back(s);
    total += s;
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

void row(const char* kernel, const std::string& size, double seconds, double items, double bytes) {
  std::printf("%-18s %12s %12.3f %14.2f %10.2f\n", kernel, size.c_str(), seconds * 1e3,
              items > 0 ? seconds * 1e9 / items : 0.0, bytes / seconds / 1e9);
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("result check failed: " + what);
}

std::vector<std::uint8_t> noise(std::size_t bytes, std::mt19937& rng) {
  std::vector<std::uint8_t> out(bytes);
  std::uniform_int_distribution<int> value(0, 255);
  for (auto& p : out) p = static_cast<std::uint8_t>(value(rng));
  return out;
}

void bench_sad(ComputeBackend& backend, std::size_t n, std::mt19937& rng) {
  SadShape shape;
  shape.width = 60;
  shape.height = 10;
  shape.shift = 5;
  const std::size_t bytes = 600;
  auto store = backend.create_sad_store(shape);
  const auto pixels = noise(n * bytes, rng);
  store->append(pixels.data(), n);
  std::vector<std::vector<std::uint8_t>> queries;
  for (int q = 0; q < 8; ++q) queries.push_back(noise(bytes, rng));
  const std::size_t planted = n / 3;
  queries[0].assign(pixels.begin() + planted * bytes, pixels.begin() + (planted + 1) * bytes);
  const SadMatch m = store->match(queries[0].data(), {});
  check(m.template_index == static_cast<std::int64_t>(planted) && m.sad == 0 && m.offset == 5,
        "sad_match planted template");
  const double s = median_seconds([&](int i) { store->match(queries[i % 8].data(), {}); });
  row("sad_match", std::to_string(n), s, n, static_cast<double>(n) * bytes);
}

void bench_similarity(ComputeBackend& backend, std::size_t m, std::size_t n, std::mt19937& rng) {
  SadShape shape;
  shape.width = 60;
  shape.height = 10;
  shape.shift = 5;
  auto store = backend.create_sad_store(shape);
  const auto pixels = noise(n * 600, rng);
  store->append(pixels.data(), n);
  auto queries = noise(m * 600, rng);
  std::copy(pixels.begin() + 7 * 600, pixels.begin() + 8 * 600, queries.begin() + 600);
  std::vector<std::uint32_t> out(m * n);
  store->similarity(queries.data(), m, out.data());
  check(out[1 * n + 7] == 0, "similarity_matrix planted template");
  const double s = median_seconds([&](int) { store->similarity(queries.data(), m, out.data()); });
  row("similarity_matrix", std::to_string(m) + "x" + std::to_string(n), s,
      static_cast<double>(m) * n, static_cast<double>(m) * n * 600);
}

void bench_gist(ComputeBackend& backend, std::size_t n, std::mt19937& rng) {
  const std::size_t dimension = 512;
  auto store = backend.create_gist_store(dimension);
  std::vector<float> vectors(n * dimension);
  std::uniform_real_distribution<float> value(0.0f, 1.0f);
  for (float& v : vectors) v = value(rng);
  store->append(vectors.data(), n);
  std::vector<std::vector<float>> queries(8, std::vector<float>(dimension));
  for (auto& q : queries)
    for (float& v : q) v = value(rng);
  const std::size_t planted = n / 2;
  std::copy(vectors.begin() + planted * dimension, vectors.begin() + (planted + 1) * dimension,
            queries[0].begin());
  const GistMatch g = store->match(queries[0].data());
  check(g.index == static_cast<std::int64_t>(planted) && g.distance == 0.0f,
        "gist_distance planted vector");
  const double s = median_seconds([&](int i) { store->match(queries[i % 8].data()); });
  row("gist_distance", std::to_string(n) + "x512", s, n, static_cast<double>(n) * dimension * 4);
}

void bench_posecell(ComputeBackend& backend) {
  PoseCellStepParams p;
  p.dim_xy = 30;
  p.dim_th = 36;
  p.excite_dim = 7;
  p.inhibit_dim = 5;
  for (int i = 0; i < 343; ++i) p.excite_weights.push_back(1.0 / 343);
  for (int i = 0; i < 125; ++i) p.inhibit_weights.push_back(0.0001);
  p.global_inhibition = 0.00002;
  std::vector<double> grid(30 * 30 * 36, 0.0);
  grid[1234] = 1.0;
  backend.posecell_step(grid.data(), p);
  double total = 0.0;
  for (double v : grid) total += v;
  check(std::fabs(total - 1.0) < 1e-6, "posecell_step normalised");
  const double s = median_seconds([&](int) { backend.posecell_step(grid.data(), p); });
  row("posecell_step", "30x30x36", s, 0, 32400.0 * 4 * 2);
}

// N random distances per column with a planted speed-1 route ending at `planted` in the last.
std::vector<std::vector<float>> route_columns(std::size_t n, std::size_t planted, int count,
                                              std::mt19937& rng) {
  std::uniform_real_distribution<float> value(100.0f, 200.0f);
  std::vector<std::vector<float>> columns(count, std::vector<float>(n));
  for (int t = 0; t < count; ++t) {
    for (float& d : columns[t]) d = value(rng);
    columns[t][planted + t + 1 - count] = 20.0f;
  }
  return columns;
}

// The online step of sequence matching: push_column (upload, enhancement) + search of every end.
void bench_sequence_step(ComputeBackend& backend, std::size_t n, std::mt19937& rng) {
  const SequenceSearchParams params;  // L = 10, 5 speeds, R = 10
  auto search = backend.create_sequence_search(params);
  const std::size_t planted = n / 2;
  const auto columns = route_columns(n, planted, 16, rng);
  for (const auto& c : columns) search->push_column(c.data(), n);
  check(search->search(0, n).end == static_cast<std::int64_t>(planted),
        "sequence_search planted route");
  const double s = median_seconds([&](int i) {
    search->push_column(columns[i % 16].data(), n);
    search->search(0, n);
  });
  const double bytes = static_cast<double>(n) * 4 * params.length;
  row("sequence_step", std::to_string(n), s, n, bytes);
  // The two halves: the upload and enhancement, and the search with its readback.
  const double push_s =
      median_seconds([&](int i) { search->push_column(columns[i % 16].data(), n); });
  row("  sequence_push", std::to_string(n), push_s, n, static_cast<double>(n) * 4);
  const double search_s = median_seconds([&](int) { search->search(0, n); });
  row("  sequence_search", std::to_string(n), search_s, n, bytes);
}

// A batch of m queries against m templates (64x32, shift 0): the similarity matrix on the
// device, then per query its row as floats, push_column and search. Prints both parts.
void bench_sequence_batch(ComputeBackend& backend, std::size_t m, std::mt19937& rng) {
  SadShape shape;
  shape.width = 64;
  shape.height = 32;
  const std::size_t bytes = 64 * 32;
  auto store = backend.create_sad_store(shape);
  const auto pixels = noise(m * bytes, rng);
  store->append(pixels.data(), m);
  auto queries = noise(m * bytes, rng);
  std::copy(pixels.begin(), pixels.begin() + bytes, queries.begin() + 3 * bytes);
  std::vector<std::uint32_t> matrix(m * m);
  std::vector<float> row_distances(m);
  auto search = backend.create_sequence_search(SequenceSearchParams{});
  store->similarity(queries.data(), m, matrix.data());
  check(matrix[3 * m] == 0, "sequence batch planted template");
  const double matrix_s =
      median_seconds([&](int) { store->similarity(queries.data(), m, matrix.data()); });
  const double rows_s = median_seconds([&](int) {
    search->clear();
    for (std::size_t q = 0; q < m; ++q) {
      std::copy(matrix.begin() + q * m, matrix.begin() + (q + 1) * m, row_distances.begin());
      search->push_column(row_distances.data(), m);
      if (search->columns() == static_cast<std::size_t>(search->params().length))
        search->search(0, m);
    }
  });
  const std::string size = std::to_string(m) + "x" + std::to_string(m);
  row("seq_batch_matrix", size, matrix_s, static_cast<double>(m) * m,
      static_cast<double>(m) * m * bytes);
  row("seq_batch_rows", size, rows_s, static_cast<double>(m) * m, static_cast<double>(m) * m * 4);
}

}  // namespace

int main(int argc, char** argv) {
  BackendOptions options;
  std::size_t max_n = 100'000;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--device" && i + 1 < argc)
      options.vulkan_device = argv[++i];
    else if (arg == "--validation")
      options.vulkan_validation = true;
    else if (arg == "--max-n" && i + 1 < argc)
      max_n = std::stoul(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--device NAME|INDEX] [--validation] [--max-n N]\n", argv[0]);
      return 2;
    }
  }
  try {
    std::unique_ptr<ComputeBackend> backend = RATSLAM_BENCH_FACTORY(options);
    const auto d = vulkan_diagnostics(*backend);
    std::printf(
        "device: %s\nlimits: maxStorageBufferRange %llu B, maxComputeWorkGroupCount[0] "
        "%u, local size %u\n\n",
        d->device_name.c_str(), static_cast<unsigned long long>(d->device_storage_range),
        d->device_max_group_count_x, d->local_size);
    std::printf("%-18s %12s %12s %14s %10s\n", "kernel", "N", "ms/call", "ns/template", "GB/s");
    std::mt19937 rng(7767517);
    for (std::size_t n : {1'000, 10'000, 100'000})
      if (n <= max_n) bench_sad(*backend, n, rng);
    for (std::size_t n : {10'000, 100'000})
      if (n <= max_n) bench_gist(*backend, n, rng);
    bench_similarity(*backend, 100, std::min<std::size_t>(10'000, max_n), rng);
    bench_posecell(*backend);
    bench_sequence_step(*backend, std::min<std::size_t>(100'000, max_n), rng);
    bench_sequence_batch(*backend, std::min<std::size_t>(4'000, max_n), rng);
    std::printf(
        "\nsad_match: 60x10 templates, shift +-5 (11 offsets, 500 pixels each); GB/s "
        "counts template bytes once per call.\n"
        "sequence_step: push_column + search of every end, L = 10, 5 speeds, R = 10 (ns per "
        "entry; GB/s of the L resident columns).\nseq_batch_*: N 64x32 queries against N "
        "templates: the similarity matrix, then per query push_column + search (ns per "
        "matrix cell).\n");
    if (d->validation_enabled && d->validation_errors > 0) {
      std::fprintf(stderr, "validation errors: %zu\n", d->validation_errors);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vulkan_kernels_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
