// Host <-> device bytes per frame of online sequence matching on the Vulkan backend, against the
// number N of stored frames: the TransferCounters (backend.hpp) read around each frame. N random
// 32x16 8-bit descriptors (SAD over shifts 0..4, step 1) are appended first (that traffic is
// printed apart), then L frames fill the ring and `frames` more are measured: a query's
// distance column, its enhancement and the search of every end, and the best end's distance
// (what the sequence view cells read as the match error).
//
//   path host:   DistanceColumnStore::column() to the host, SequenceSearch::push_column() back
//   path device: DistanceColumnStore::push_column(), the column never leaves the device
//
//   sequence_transfer_bench [--sizes 10000,1000000] [--frames 3] [--length 10]
//                           [--paths host,device]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "count_list.hpp"
#include "ratslam/engine/backend.hpp"
#include "sequence_matching/distance_column_store.hpp"

namespace {

using namespace ratslam;
using Clock = std::chrono::steady_clock;

struct Options {
  std::vector<std::size_t> sizes{10000, 1000000};
  std::size_t frames = 3;
  int length = 10;
  std::vector<std::string> paths{"host", "device"};
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--sizes") {
      o.sizes = bench::parse_count_list(argv[i + 1]);
    } else if (key == "--frames") {
      o.frames = std::stoul(argv[i + 1]);
    } else if (key == "--length") {
      o.length = std::stoi(argv[i + 1]);
    } else if (key == "--paths") {
      o.paths.clear();
      std::stringstream in(argv[i + 1]);
      std::string item;
      while (std::getline(in, item, ',')) o.paths.push_back(item);
    } else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      std::exit(2);
    }
  }
  return o;
}

engine::TransferCounters operator-(const engine::TransferCounters& a,
                                   const engine::TransferCounters& b) {
  return {a.host_to_device_bytes - b.host_to_device_bytes,
          a.device_to_host_bytes - b.device_to_host_bytes};
}

// One frame: column, enhancement, search, the best end's distance. Returns the best end.
long long frame(const std::string& path, sequence_matching::DistanceColumnStore& store,
                engine::SequenceSearch& search, const sequence_matching::FrameDescriptor& query,
                std::vector<float>& column, bool searched, float* error) {
  const std::size_t n = store.size();
  if (path == "host") {
    column.resize(n);
    store.column(query, column.data());
    search.push_column(column.data(), n);
  } else {
    store.push_column(query, search);
  }
  if (!searched) return -1;
  const engine::SequenceResult r = search.search(0, n);
  if (r.end < 0) return -1;
  if (path == "host") {
    *error = column[static_cast<std::size_t>(r.end)];
  } else {
    const std::size_t end = static_cast<std::size_t>(r.end);
    search.newest_distances(&end, 1, error);
  }
  return r.end;
}

void run(const Options& o, std::size_t n, const std::string& path) {
  std::shared_ptr<engine::ComputeBackend> backend =
      engine::create_backend(engine::BackendKind::kVulkan);
  sequence_matching::DescriptorLayout layout;
  layout.sad_shape = engine::SadShape{32, 16, 2, 1, false};
  sequence_matching::DistanceColumnStore store(layout, backend);
  const std::size_t pixels = layout.size();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);

  const engine::TransferCounters before_append = backend->transfers();
  const auto append_start = Clock::now();
  std::vector<std::uint8_t> batch;
  for (std::size_t first = 0; first < n; first += 65536) {
    const std::size_t count = std::min<std::size_t>(65536, n - first);
    batch.resize(count * pixels);
    for (auto& b : batch) b = static_cast<std::uint8_t>(byte(rng));
    store.append_bytes(batch.data(), count);
  }
  const double append_s = std::chrono::duration<double>(Clock::now() - append_start).count();
  const engine::TransferCounters append = backend->transfers() - before_append;
  std::printf("%-6s N=%-8zu append: %12llu B up, %8llu B down, %.2f s\n", path.c_str(), n,
              static_cast<unsigned long long>(append.host_to_device_bytes),
              static_cast<unsigned long long>(append.device_to_host_bytes), append_s);

  engine::SequenceSearchParams params;
  params.length = o.length;
  auto search = backend->create_sequence_search(params);
  sequence_matching::FrameDescriptor query;
  query.bytes.resize(pixels);
  std::vector<float> column;
  const std::size_t total = static_cast<std::size_t>(o.length) - 1 + o.frames;
  for (std::size_t f = 0; f < total; ++f) {
    for (auto& b : query.bytes) b = static_cast<std::uint8_t>(byte(rng));
    const bool searched = f + 1 >= static_cast<std::size_t>(o.length);
    const engine::TransferCounters before = backend->transfers();
    const auto start = Clock::now();
    float error = 0.0f;
    const long long end = frame(path, store, *search, query, column, searched, &error);
    const double s = std::chrono::duration<double>(Clock::now() - start).count();
    const engine::TransferCounters moved = backend->transfers() - before;
    if (searched)
      std::printf(
          "%-6s N=%-8zu frame %zu: %10llu B up, %10llu B down, %8.1f ms (end %lld, "
          "error %.4f)\n",
          path.c_str(), n, f, static_cast<unsigned long long>(moved.host_to_device_bytes),
          static_cast<unsigned long long>(moved.device_to_host_bytes), s * 1e3, end,
          static_cast<double>(error));
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  for (std::size_t n : o.sizes)
    for (const std::string& path : o.paths) run(o, n, path);
  return 0;
}
