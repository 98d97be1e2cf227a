// Map-store saves of a `--sequence` run as it grows: N frames of 2 KB descriptors (64x32 raw
// templates), one template and one experience every 10 frames, saved into a map store; then 100
// frames more and the save a run makes every 100 frames. Prints, per N: the first save (every
// frame), the save of the 100 new frames, the store's size on disk, and the resident bytes per
// frame of the restored system (descriptors, templates, map).
//
// The system is not stepped through N frames (the sequence search is O(N) a frame, so reaching
// 1M would take hours): a state of N frames is made directly (random descriptors, a chain of
// experiences) and restored, which is what a resumed run holds. The state is built with the
// sequence frames packed into the front-end record, which every version of SequenceViewCells
// restores, so the same source builds against an older tree for the before/after comparison
// (docs/map-store.md, "Cost of a save").
//
// Each save's CPU time (the store's own work: rows, checksums, SQLite's pages) and wall time
// (with its fsyncs: on a shared disk mostly waiting); --dir /dev/shm leaves the disk out.
//
// Usage: map_store_bench [--frames 10000,100000,300000] [--dir /tmp] [--new 100]
#include <malloc.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "ratslam/engine/backend.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/sequence_state.hpp"
#include "slam/system.hpp"
#include "store/map_store.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kWidth = 64, kHeight = 32;  // 2048-byte descriptors and templates
constexpr std::size_t kFramesPerTemplate = 10;

long long resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  long long pages = 0, rss = 0;
  statm >> pages >> rss;
  return rss * sysconf(_SC_PAGESIZE);
}

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// CPU time of this process, ms (the saves' own work, without waiting for the disk).
double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

ratslam::SystemConfig bench_config() {
  ratslam::SystemConfig c;
  c.view.template_x_size = kWidth;
  c.view.template_y_size = kHeight;
  c.view.vt_shift_match = 1;
  c.view.vt_step_match = 1;
  c.sequence.length = 2;  // the restore recomputes L - 1 columns: keep that short
  c.sequence.enhancement_radius = 1;
  c.sequence.uniqueness_radius = 1;
  c.sequence.exclude_recent = 2;
  return c;
}

// Cheap reproducible pixels (xorshift).
void fill_random(std::uint8_t* out, std::size_t bytes, std::uint64_t& s) {
  for (std::size_t i = 0; i < bytes; ++i) {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    out[i] = static_cast<std::uint8_t>(s >> 24);
  }
}

// The state after `frames` frames: a template and an experience every kFramesPerTemplate frames.
ratslam::SystemState make_state(const ratslam::SystemConfig& config, std::size_t frames) {
  using namespace ratslam;
  const std::size_t bytes = static_cast<std::size_t>(kWidth) * kHeight;
  const std::size_t templates = (frames + kFramesPerTemplate - 1) / kFramesPerTemplate;
  std::uint64_t seed = 88172645463325252ULL;
  SystemState s;
  s.frames = frames;
  s.time = 0.1 * static_cast<double>(frames);
  s.view_cells.kind = "templates";
  s.view_cells.records.resize(templates, std::vector<std::uint8_t>(bytes));
  for (auto& r : s.view_cells.records) fill_random(r.data(), bytes, seed);
  sequence_matching::SequenceFrames sequence;
  sequence.bytes.resize(frames * bytes);
  fill_random(sequence.bytes.data(), sequence.bytes.size(), seed);
  for (std::size_t f = 0; f < frames; ++f)
    sequence.template_of_frame.push_back(static_cast<int>(f / kFramesPerTemplate));
  const auto layout = sequence_matching::make_frame_descriptor_encoder("raw", config)->layout();
  s.view_cells.front_end = sequence_matching::pack_sequence_state({}, sequence, layout);
  const int n = config.pose_cells.pc_dim_xy, nth = config.pose_cells.pc_dim_th;
  s.pose_cells.activity.assign(static_cast<std::size_t>(n) * n * nth, 0.0);
  s.pose_cells.activity[0] = 1.0;
  for (std::size_t t = 0; t < templates; ++t) {
    const double x = static_cast<double>(t % n), th = static_cast<double>(t % nth);
    s.pose_cells.views.push_back({x, x, th, config.pose_cells.vt_active_decay});
    s.selector.experiences.push_back({{x, x, th}, static_cast<int>(t)});
    Experience e;
    e.id = static_cast<int>(t);
    e.x = static_cast<double>(t);
    e.view_id = static_cast<int>(t);
    e.time = static_cast<double>(t);
    s.map.experiences.push_back(e);
    if (t > 0)
      s.map.links.push_back({static_cast<int>(t) - 1, static_cast<int>(t), 1.0, 0.0, 0.0, 1.0});
  }
  s.pose_cells.current_view = static_cast<int>(templates) - 1;
  s.selector.current = s.map.current = static_cast<int>(templates) - 1;
  s.selector.previous_view = static_cast<int>(templates) - 1;
  s.map.time = s.time;
  return s;
}

std::vector<ratslam::store::StoredFrame> frame_rows(std::size_t first, std::size_t count) {
  std::vector<ratslam::store::StoredFrame> rows(count);
  for (std::size_t i = 0; i < count; ++i) {
    rows[i].result.frame = first + i;
    rows[i].result.view.id = static_cast<int>((first + i) / kFramesPerTemplate);
    rows[i].result.experience_id = rows[i].result.view.id;
    rows[i].name = "frame_" + std::to_string(first + i) + ".png";
  }
  return rows;
}

std::unique_ptr<ratslam::RatSlamSystem> restored(const ratslam::SystemConfig& config,
                                                 std::size_t frames) {
  auto backend = std::shared_ptr<ratslam::engine::ComputeBackend>(
      ratslam::engine::create_backend(ratslam::engine::BackendKind::kCpu));
  auto system = std::make_unique<ratslam::RatSlamSystem>(
      config, ratslam::make_view_cells("raw", config, backend), backend);
  system->restore(make_state(config, frames));
  malloc_trim(0);  // the state's many small records go back, so the resident set is the system's
  return system;
}

double file_mb(const std::string& path) {
  std::error_code ec;
  double bytes = 0;
  for (const std::string& p : {path, path + "-wal"})
    if (fs::exists(p, ec)) bytes += static_cast<double>(fs::file_size(p, ec));
  return bytes / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes = {10000, 100000, 300000};
  std::string dir = fs::temp_directory_path().string();
  std::size_t added = 100;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--frames") {
      sizes.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::stoul(item));
    } else if (key == "--dir") {
      dir = value;
    } else if (key == "--new") {
      added = std::stoul(value);
    } else {
      std::fprintf(stderr, "usage: map_store_bench [--frames N,N,...] [--dir D] [--new K]\n");
      return 2;
    }
  }
  const ratslam::SystemConfig config = bench_config();
  std::printf("%9s %22s %22s %10s %10s %14s\n", "frames", "first save ms cpu/wall",
              "save +new ms cpu/wall", "store MB", "B/frame", "resident B/fr");
  for (std::size_t n : sizes) {
    const std::string path =
        (fs::path(dir) / ("map_store_bench_" + std::to_string(n) + ".db")).string();
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
    double first_ms = -1, next_ms = -1, first_cpu = -1, next_cpu = -1;
    long long resident = 0;
    std::string failure;
    try {
      ratslam::store::MapStore store = ratslam::store::MapStore::create(path, config, "raw");
      {
        const long long before = resident_bytes();
        std::unique_ptr<ratslam::RatSlamSystem> system = restored(config, n);
        resident = resident_bytes() - before;
        std::vector<ratslam::store::StoredFrame> rows = frame_rows(0, n);
        const auto start = Clock::now();
        const double cpu = cpu_ms();
        store.save(*system, rows, {});
        first_cpu = cpu_ms() - cpu;
        first_ms = ms_since(start);
      }
      {
        std::unique_ptr<ratslam::RatSlamSystem> system = restored(config, n + added);
        std::vector<ratslam::store::StoredFrame> rows = frame_rows(n, added);
        const auto start = Clock::now();
        const double cpu = cpu_ms();
        store.save(*system, rows, {});
        next_cpu = cpu_ms() - cpu;
        next_ms = ms_since(start);
      }
    } catch (const std::exception& e) {
      failure = e.what();
    }
    const double mb = file_mb(path);
    std::printf("%9zu %10.1f / %9.1f %10.2f / %9.2f %10.1f %10.0f %14.0f%s%s\n", n, first_cpu,
                first_ms, next_cpu, next_ms, mb, 1e6 * mb / static_cast<double>(n + added),
                static_cast<double>(resident) / static_cast<double>(n),
                failure.empty() ? "" : "  failed: ", failure.c_str());
    std::fflush(stdout);
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  }
  return 0;
}
