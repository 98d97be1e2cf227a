// Lifelong run of the whole system (issue 22 item 1): RatSlamSystem with the raw front end,
// sequence view cells (`--sequence 10`, `[sequence] search` indexed or exhaustive), the bounded
// map back end (Ceres with local loop solves, map_local_size; or bounded relaxation) and a map
// store (format 4, appending) saved every 100 frames, driving through a generated city.
//
// The city: an unbounded street grid; a street between two intersections is kStreet frames long
// and looks, driven in one direction, like a facade strip sliding past (frame p of a street
// shows the strip's columns [2ps, 2ps + width), s = width / 32 pixels per strip unit), so
// consecutive frames are alike and two streets are not. 64x32 draws the same scene as 32x16 at
// twice the resolution (cells, motion and the front end's shift range all scale with s), so a
// template matches frames as far along its street at either size. A visit adds its own brightness
// offset and pixel noise, so a revisit is near but not equal. At an intersection the robot drives
// straight, left or right: with probability kRevisitChance a street it has driven before (in that
// direction) when there is one, else one it has not, else any. Images are made straight at the
// template size (32x16 or 64x32), a few microseconds each.
//
// At each checkpoint it prints, over the last `--window` frames: CPU ms per frame (the
// process's CPU clock, all threads) p50 / p99 / max of the whole frame and of its parts (front
// end: the raw view cells' process(); sequence: the sequence view cells' own share; map: the
// rest of step(), pose cells and experience map; save: the store's save, as the time of one
// save, and amortised over the frames it covers in the whole frame's figure); the resident set
// and bytes per frame, beside the data the run holds (descriptors, templates, experiences and
// links); the store's size; the frames that closed a loop (a kCreateEdge action) and the map's
// solve counts; host<->device bytes per frame (the backend's TransferCounters: zeros on cpu);
// and, over every revisit so far, the share of revisit frames recognised at the right place
// (the matched frame on the same street within +-2 frames), at a wrong one, and decided by the
// sequence. A plain program: the run is the measurement (docs/performance.md).
//
// Usage: lifelong_bench [--checkpoints 10000,100000,300000,1000000] [--window 2000]
//                       [--template 32x16|64x32] [--search indexed|exhaustive]
//                       [--local-solve 500] [--store PATH] [--save-every 100] [--seed 1]
//                       [--backend cpu|vulkan|auto] [--device NAME]
//                       [--resume-check N] [--rebuild-index] [--from STORE]
//   --local-solve N  N >= 2: map_solver ceres with map_local_size N (a loop closure solves the N
//                    experiences around it; no closing whole solve, the run does not end);
//                    0: bounded relaxation (exp_bounded_loops 200 passes after a loop link,
//                    O(links) per loop closure).
//   --resume-check N After the last checkpoint (a save lands on it): keeps a copy of the store as
//                    saved there, drives N more frames, then opens the copy into a new system
//                    (the time and resident set of the load, the index rebuild included), drives
//                    the same N frames and counts the frames whose outcome (view cell, matched
//                    frame, experience action, experience, map and pose-cell pose) differs from
//                    the uninterrupted run's (it must be none), then localises N more frames
//                    against the resumed map (RatSlamSystem::localise) and scores the revisits:
//                    the experience found made on the same street within +-2 frames, or not.
//                    The sequence index is written beside the copy first, as a run's end writes
//                    it (store/retrieval_index_file.hpp), so the restore loads it;
//   --rebuild-index  ... unless this is given: the first frame then rebuilds it.
//   --from STORE     Starts from a store this bench wrote (same --template and --seed) instead
//                    of frame 0, so that a large N is measured without driving up to it: copies
//                    STORE (and the sequence index beside it) to --store, restores it on
//                    --backend, replays the city generator over its frames (no system step), and
//                    drives on from there to the checkpoints (each beyond STORE's frames). The
//                    shares count the frames driven after the start. Without an index beside
//                    STORE the bench builds it (every stored end, as the first frame would) and
//                    writes it beside STORE for the next start. --search may differ from
//                    STORE's (the bench says so): the state is the same, only the search
//                    differs. Prints a digest of every driven frame's decisions (view cell,
//                    matched frame, experience action and experience), so that two backends or
//                    two builds started from one store can be compared.
#include <malloc.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "count_list.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/sequence_view_cells.hpp"
#include "slam/system.hpp"
#include "slam/view_cells.hpp"
#include "store/map_store.hpp"
#include "store/retrieval_index_file.hpp"

namespace {

using namespace ratslam;

constexpr int kStreet = 25;             // frames per street (intersection to intersection)
constexpr double kRevisitChance = 0.7;  // at an intersection: drive a known street
constexpr double kDt = 0.1, kSpeed = 5.0;

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

long long resident_bytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    long long kib = 0;
    if (std::sscanf(line.c_str(), "VmRSS: %lld kB", &kib) == 1) return kib * 1024;
  }
  return 0;
}

long long file_bytes(const std::string& path) {
  struct stat s {};
  return stat(path.c_str(), &s) == 0 ? static_cast<long long>(s.st_size) : 0;
}

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser: a hash of a few integers
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// A directed street: from intersection (x, y) heading h (0 east, 1 north, 2 west, 3 south).
struct Street {
  int x = 0, y = 0, heading = 0;
  std::uint64_t key() const {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 34) ^
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(y)) << 2) ^
           static_cast<std::uint64_t>(heading);
  }
  Street next(int turn) const {  // turn: 0 straight, 1 left, -1 right; from the far end
    static const int dx[4] = {1, 0, -1, 0}, dy[4] = {0, 1, 0, -1};
    return {x + dx[heading], y + dy[heading], (heading + turn + 4) % 4};
  }
};

// Where each frame was: its street and the position along it.
struct Place {
  std::uint64_t street = 0;
  int position = 0;
  bool revisit = false;  // the street had been driven in this direction before
};

// The rule every share of the bench scores by: the same street, within +-2 frames.
bool same_place(const Place& a, const Place& b) {
  return a.street == b.street && std::abs(a.position - b.position) <= 2;
}

// Keeps experience id -> the frame that made it (ids come in creation order).
void note_experience(std::vector<std::size_t>& made_by, int experience_id, std::size_t frame) {
  if (experience_id >= 0 && static_cast<std::size_t>(experience_id) >= made_by.size())
    made_by.resize(static_cast<std::size_t>(experience_id) + 1, frame);
}

// Keeps template id -> the frame that made it, from a frame's view match.
void note_template(std::vector<std::size_t>& made_by, const ViewMatch& view, std::size_t frame) {
  if (!view.is_new || view.id < 0) return;
  const auto id = static_cast<std::size_t>(view.id);
  if (id >= made_by.size()) made_by.resize(id + 1, frame);
  made_by[id] = frame;
}

// Copies a store as saved (idle, its last save committed: the database file and its WAL are a
// consistent snapshot) from `from` to `to`, replacing what was there.
void copy_store_files(const std::string& from, const std::string& to) {
  for (const char* suffix : {"", "-wal"}) {
    std::filesystem::remove(to + suffix);
    if (std::filesystem::exists(from + suffix))
      std::filesystem::copy_file(from + suffix, to + suffix);
  }
  std::filesystem::remove(to + "-shm");
}

class City {
 public:
  City(int width, int height, std::uint64_t seed)
      : width_(width), height_(height), scale_(std::max(1, width / 32)), rng_(seed) {}

  // The next frame's image and place, and its motion.
  void next(cv::Mat& image, Place& place, Motion& motion, bool first) {
    if (position_ == kStreet) choose_next_street();
    place.street = street_.key();
    place.position = position_;
    place.revisit = visit_ > 0;
    draw(image);
    motion.dt = first ? 0.0 : kDt;
    motion.vtrans = kSpeed;
    motion.vrot = position_ == 0 && turn_ != 0 ? turn_ * (M_PI / 2) / kDt : 0.0;
    ++position_;
  }

 private:
  void choose_next_street() {
    std::vector<Street> known, fresh;
    for (int turn : {0, 1, -1}) {
      const Street s = street_.next(turn);
      (visits_.count(s.key()) ? known : fresh).push_back(s);
    }
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const std::vector<Street>& pool =
        (!known.empty() && (unit(rng_) < kRevisitChance || fresh.empty())) ? known : fresh;
    const Street chosen =
        pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng_)];
    turn_ = (chosen.heading - street_.heading + 4) % 4 == 1   ? 1
            : (chosen.heading - street_.heading + 4) % 4 == 3 ? -1
                                                              : 0;
    street_ = chosen;
    visit_ = visits_[street_.key()]++;
    position_ = 0;
    visit_seed_ =
        mix(street_.key() * 31 + static_cast<std::uint64_t>(visit_) + mix(visit_count_++));
  }

  // The facade strip in cells of 4s x 4s pixels (levels from the street's hash), plus the
  // visit's brightness offset and per-pixel noise.
  void draw(cv::Mat& image) {
    image.create(height_, width_, CV_8UC1);
    const std::uint64_t street = mix(street_.key());
    const int brightness = static_cast<int>(visit_seed_ % 21) - 10;
    std::uint64_t noise = visit_seed_ ^ (static_cast<std::uint64_t>(position_) << 40);
    for (int y = 0; y < height_; ++y) {
      auto* row = image.ptr<std::uint8_t>(y);
      for (int x = 0; x < width_; ++x) {
        const int column = 2 * scale_ * position_ + x;
        const std::uint64_t cell =
            mix(street ^ (static_cast<std::uint64_t>(column / (4 * scale_)) << 20) ^
                static_cast<std::uint64_t>(y / (4 * scale_)));
        noise ^= noise << 13, noise ^= noise >> 7, noise ^= noise << 17;  // xorshift64
        const int level =
            30 + static_cast<int>(cell % 191) + brightness + static_cast<int>(noise % 13) - 6;
        row[x] = static_cast<std::uint8_t>(std::clamp(level, 0, 255));
      }
    }
  }

  int width_, height_;
  int scale_;  // pixels per strip unit: 1 at 32x16, 2 at 64x32
  std::mt19937_64 rng_;
  Street street_{0, 0, 0};
  std::map<std::uint64_t, int> visits_{{Street{0, 0, 0}.key(), 1}};
  int visit_ = 0, position_ = 0, turn_ = 0;
  std::uint64_t visit_seed_ = 1, visit_count_ = 0;
};

std::uint64_t moved_bytes(const engine::ComputeBackend& backend) {
  const engine::TransferCounters t = backend.transfers();
  return t.host_to_device_bytes + t.device_to_host_bytes;
}

// What a part of the frame cost: CPU ms and host<->device bytes.
struct Spent {
  double ms = 0;
  std::uint64_t bytes = 0;
};

// Adds the CPU time and the host<->device bytes of process() and process_among() to `*spent`
// (recognise() and the rest forward as they are).
class TimedViewCells final : public ViewCells {
 public:
  TimedViewCells(std::unique_ptr<ViewCells> inner, const engine::ComputeBackend& backend,
                 Spent* spent)
      : inner_(std::move(inner)), backend_(backend), spent_(spent) {}
  ViewMatch process(const cv::Mat& image, ChannelOrder order) override {
    const std::uint64_t moved = moved_bytes(backend_);
    const double start = cpu_ms();
    ViewMatch m = inner_->process(image, order);
    spent_->ms += cpu_ms() - start;
    spent_->bytes += moved_bytes(backend_) - moved;
    return m;
  }
  // Sequence view cells with search = indexed hand the front end the index's candidates.
  ViewMatch process_among(const cv::Mat& image, ChannelOrder order,
                          const std::vector<int>& candidates) override {
    const std::uint64_t moved = moved_bytes(backend_);
    const double start = cpu_ms();
    ViewMatch m = inner_->process_among(image, order, candidates);
    spent_->ms += cpu_ms() - start;
    spent_->bytes += moved_bytes(backend_) - moved;
    return m;
  }
  bool restricts_to_candidates() const override { return inner_->restricts_to_candidates(); }
  std::size_t size() const override { return inner_->size(); }
  ViewScanStatistics scan_statistics() const override { return inner_->scan_statistics(); }
  ViewMatch recognise(const cv::Mat& image, ChannelOrder order) override {
    return inner_->recognise(image, order);
  }
  ViewMatch recognise_among(const cv::Mat& image, ChannelOrder order,
                            const std::vector<int>& candidates) override {
    return inner_->recognise_among(image, order, candidates);
  }
  sequence_matching::SequenceIndex* retrieval_index() const override {
    return inner_->retrieval_index();
  }
  ViewCellsState state(std::size_t first) const override { return inner_->state(first); }
  ViewCellsState state_since(std::size_t first, std::size_t first_frame) const override {
    return inner_->state_since(first, first_frame);
  }
  void begin_traversal() override { inner_->begin_traversal(); }
  bool cells_change() const override { return inner_->cells_change(); }
  void restore(const ViewCellsState& state) override { inner_->restore(state); }
  std::vector<MapObject> last_frame_objects() const override {
    return inner_->last_frame_objects();
  }

 private:
  std::unique_ptr<ViewCells> inner_;
  const engine::ComputeBackend& backend_;
  Spent* spent_;
};

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
};

Percentiles percentiles(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
  };
  return {at(0.5), at(0.99), v.back()};
}

struct Options {
  std::vector<std::size_t> checkpoints{10000, 100000, 300000, 1000000};
  std::size_t window = 2000, save_every = 100;
  int width = 32, height = 16;
  int local_solve = 500;  // map_local_size (ceres); 0: bounded relaxation
  std::string search = "indexed", store = "/tmp/lifelong_bench.db", backend = "cpu", device;
  std::uint64_t seed = 1;
  std::size_t resume_check = 0;  // frames driven after the resume (0: no check)
  bool rebuild_index = false;    // --rebuild-index: no sequence index beside the copy
  std::string from;              // --from: the store to start from ("": frame 0)
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "lifelong_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--checkpoints")
      o.checkpoints = bench::parse_count_list(value().c_str());
    else if (a == "--window")
      o.window = std::stoull(value());
    else if (a == "--save-every")
      o.save_every = std::stoull(value());
    else if (a == "--template") {
      const std::string t = value();
      if (std::sscanf(t.c_str(), "%dx%d", &o.width, &o.height) != 2 || o.width < 8 ||
          o.height < 4) {
        std::fprintf(stderr, "lifelong_bench: --template WxH, e.g. 32x16 (got %s)\n", t.c_str());
        std::exit(2);
      }
    } else if (a == "--search")
      o.search = value();
    else if (a == "--local-solve")
      o.local_solve = std::stoi(value());
    else if (a == "--store")
      o.store = value();
    else if (a == "--seed")
      o.seed = std::stoull(value());
    else if (a == "--backend")
      o.backend = value();
    else if (a == "--device")
      o.device = value();
    else if (a == "--resume-check")
      o.resume_check = std::stoull(value());
    else if (a == "--rebuild-index")
      o.rebuild_index = true;
    else if (a == "--from")
      o.from = value();
    else {
      std::fprintf(stderr, "lifelong_bench: unknown argument %s (see the file's header)\n",
                   a.c_str());
      std::exit(2);
    }
  }
  return o;
}

SystemConfig city_config(const Options& o) {
  SystemConfig c;
  c.view.template_x_size = o.width;
  c.view.template_y_size = o.height;
  c.view.vt_shift_match = o.width / 8;  // +-4 columns at 32x16, +-8 at 64x32
  c.view.vt_step_match = 1;
  c.view.vt_match_threshold = 0.06;
  if (o.local_solve > 0) {  // the bounded back end: a loop closure solves its region only
    c.experience_map.map_solver = "ceres";
    c.experience_map.map_local_size = o.local_solve;
    c.experience_map.map_final_solve = 0;  // the run does not end: no closing whole solve
  } else {
    c.experience_map.exp_bounded_loops = 200;  // relaxation only after a loop link
  }
  c.sequence.length = 10;
  c.sequence.search = o.search;
  c.validate();
  return c;
}

struct Window {  // per-frame records of the last frames (trimmed to `window` now and then)
  std::vector<double> total, front, sequence, map, save, loop;
  // host<->device bytes of each frame: all (the save included), the front end's, the sequence's
  std::vector<std::uint64_t> transfer, transfer_front, transfer_sequence;
};

template <typename T>
std::vector<T> tail(const std::vector<T>& v, std::size_t n) {
  return std::vector<T>(v.end() - static_cast<long long>(std::min(n, v.size())), v.end());
}

template <typename T>
void keep_last(std::vector<T>& v, std::size_t keep) {
  if (v.size() > 2 * keep) v.erase(v.begin(), v.end() - static_cast<long long>(keep));
}

void check_options(const Options& o) {
  auto fail = [](const char* what) {
    std::fprintf(stderr, "lifelong_bench: %s\n", what);
    std::exit(2);
  };
  if (o.checkpoints.empty() || o.checkpoints.front() == 0) fail("--checkpoints needs counts > 0");
  if (!std::is_sorted(o.checkpoints.begin(), o.checkpoints.end()) ||
      std::adjacent_find(o.checkpoints.begin(), o.checkpoints.end()) != o.checkpoints.end())
    fail("--checkpoints must be increasing, e.g. 10000,100000");
  if (o.window == 0) fail("--window must be > 0");
  if (o.save_every == 0) fail("--save-every must be > 0");
  if (o.local_solve == 1 || o.local_solve < 0) fail("--local-solve is 0 (relaxation) or >= 2");
  if (o.search != "indexed" && o.search != "exhaustive") fail("--search is indexed or exhaustive");
  if (o.resume_check > 0 && o.checkpoints.back() % o.save_every != 0)
    fail("--resume-check needs the last checkpoint to be a multiple of --save-every");
  if (!o.from.empty() && std::filesystem::absolute(o.from) == std::filesystem::absolute(o.store))
    fail("--from and --store name the same file (the bench copies --from to --store)");
}

// The system as the bench drives it: raw view cells inside sequence view cells, each timed.
struct Stack {
  std::unique_ptr<RatSlamSystem> system;
  const sequence_matching::SequenceViewCells* sequence = nullptr;
  std::size_t descriptor_bytes = 0;
};

Stack make_stack(const SystemConfig& config, const std::shared_ptr<engine::ComputeBackend>& backend,
                 Spent* front, Spent* views) {
  Stack stack;
  auto raw = std::make_unique<TimedViewCells>(
      std::make_unique<TemplateViewCells>(config.view, backend), *backend, front);
  auto encoder = sequence_matching::make_frame_descriptor_encoder("raw", config);
  stack.descriptor_bytes = encoder->layout().byte_size();
  auto sequence = std::make_unique<sequence_matching::SequenceViewCells>(
      std::move(raw), std::move(encoder), config.sequence, backend);
  stack.sequence = sequence.get();
  stack.system = std::make_unique<RatSlamSystem>(
      config, std::make_unique<TimedViewCells>(std::move(sequence), *backend, views), backend);
  return stack;
}

// One frame's outcome, as the resume check compares it (exactly: the same arithmetic on the
// same state gives the same bits).
struct FrameRecord {
  int view_id = -1;
  bool is_new = false;
  long long matched_frame = -1;
  int action = 0, experience = -1;
  double x = 0, y = 0, th = 0, pc_x = 0, pc_y = 0, pc_th = 0;
  bool operator==(const FrameRecord& o) const {
    return view_id == o.view_id && is_new == o.is_new && matched_frame == o.matched_frame &&
           action == o.action && experience == o.experience && x == o.x && y == o.y && th == o.th &&
           pc_x == o.pc_x && pc_y == o.pc_y && pc_th == o.pc_th;
  }
};

FrameRecord record_of(const FrameResult& r) {
  return {r.view.id,       r.view.is_new,  r.view.frame,   static_cast<int>(r.action.type),
          r.experience_id, r.map_x,        r.map_y,        r.map_th,
          r.pose_cells.x,  r.pose_cells.y, r.pose_cells.th};
}

double wall_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// What the resume check needs of the main run at its last frame.
struct ResumePoint {
  const City& city;                            // the generator as it stands after the last frame
  std::vector<Place>& places;                  // every frame's place so far
  std::vector<std::size_t>& experience_frame;  // experience id -> the frame that made it
  std::size_t frames = 0;
};

// --resume-check: see the file's header. Returns the number of frames that differ.
std::size_t resume_check(const Options& o, const SystemConfig& config,
                         const std::shared_ptr<engine::ComputeBackend>& backend,
                         RatSlamSystem& system, ResumePoint at) {
  const std::string copy = o.store + ".at" + std::to_string(at.frames);
  copy_store_files(o.store, copy);
  // The sequence index beside the copy, as a run's end writes it (unless --rebuild-index): the
  // restore below loads it instead of rebuilding it at the first frame.
  for (const std::string& file :
       {store::retrieval_index_header_path(copy), store::retrieval_index_graph_path(copy)})
    std::filesystem::remove(file);
  double index_write_s = 0.0;
  if (!o.rebuild_index) {
    const double start = wall_s();
    store::save_retrieval_index(copy, system);
    index_write_s = wall_s() - start;
  }

  City uninterrupted = at.city, resumed_city = at.city;
  cv::Mat image;
  Place place;
  Motion motion;
  std::vector<FrameRecord> expected;
  for (std::size_t n = 0; n < o.resume_check; ++n) {
    uninterrupted.next(image, place, motion, false);
    expected.push_back(record_of(system.step(image, ChannelOrder::kBGR, motion)));
  }

  const double wall0 = wall_s(), cpu0 = cpu_ms();
  const long long rss0 = resident_bytes();
  Spent front, views;
  Stack resumed = make_stack(config, backend, &front, &views);
  {
    const store::MapStore saved = store::MapStore::open(copy, false);
    saved.restore(*resumed.system);
  }
  const sequence_matching::SequenceIndex* index = resumed.system->view_cells().retrieval_index();
  const std::size_t loaded_ends = index ? index->retrievable() : 0;
  const double load_wall = wall_s() - wall0, load_cpu_s = (cpu_ms() - cpu0) / 1000.0;
  const long long rss_added = resident_bytes() - rss0;

  std::size_t differ = 0;
  long long first_differ = -1;
  std::vector<double> ms;
  for (std::size_t n = 0; n < o.resume_check; ++n) {
    resumed_city.next(image, place, motion, false);
    at.places.push_back(place);
    const double start = cpu_ms();
    const FrameResult r = resumed.system->step(image, ChannelOrder::kBGR, motion);
    ms.push_back(cpu_ms() - start);
    note_experience(at.experience_frame, r.experience_id, r.frame);
    if (!(record_of(r) == expected[n])) {
      ++differ;
      if (first_differ < 0) first_differ = static_cast<long long>(at.frames + n);
    }
  }
  const double first_ms = ms.empty() ? 0.0 : ms.front();
  const Percentiles resumed_ms = percentiles(ms);

  // Localisation against the resumed map: the frames after, which no map has seen.
  std::size_t revisits = 0, right = 0, wrong = 0;
  ms.clear();
  for (std::size_t n = 0; n < o.resume_check; ++n) {
    resumed_city.next(image, place, motion, false);
    const double start = cpu_ms();
    const LocalisationResult l =
        resumed.system->localise(image, ChannelOrder::kBGR, motion, at.frames + o.resume_check + n);
    ms.push_back(cpu_ms() - start);
    if (!place.revisit) continue;
    ++revisits;
    if (l.experience_id < 0 ||
        static_cast<std::size_t>(l.experience_id) >= at.experience_frame.size())
      continue;
    const Place& made = at.places[at.experience_frame[static_cast<std::size_t>(l.experience_id)]];
    (same_place(made, place) ? right : wrong)++;
  }
  const Percentiles localise_ms = percentiles(ms);
  auto share = [revisits](std::size_t k) {
    return revisits ? 100.0 * static_cast<double>(k) / static_cast<double>(revisits) : 0.0;
  };
  std::printf(
      "resume check at frame %zu: store copy %s (%.1f MB); sequence index beside it %s (%.1f MB, "
      "written in %.1f s); load into a new system %.1f s wall, "
      "%.1f s CPU, +%.1f MB resident, %zu ends of the index loaded; %zu frames driven on: %zu "
      "differ from the uninterrupted run%s%s (frame ms p50/p99/max %.2f %.2f %.1f; the first, "
      "which inserts the index's missing ends, %.1f)\n",
      at.frames, copy.c_str(),
      static_cast<double>(file_bytes(copy) + file_bytes(copy + "-wal")) / 1e6,
      o.rebuild_index ? "not written (--rebuild-index)" : "written",
      static_cast<double>(file_bytes(store::retrieval_index_graph_path(copy))) / 1e6, index_write_s,
      load_wall, load_cpu_s, static_cast<double>(rss_added) / 1e6, loaded_ends, o.resume_check,
      differ, first_differ >= 0 ? ", the first at frame " : "",
      first_differ >= 0 ? std::to_string(first_differ).c_str() : "", resumed_ms.p50, resumed_ms.p99,
      resumed_ms.max, first_ms);
  std::printf(
      "localise against the resumed map: %zu frames (ms p50/p99/max %.2f %.2f %.1f), %zu on "
      "revisited streets: %.1f %% at the right place, %.1f %% at a wrong one, %.1f %% none\n",
      o.resume_check, localise_ms.p50, localise_ms.p99, localise_ms.max, revisits, share(right),
      share(wrong), 100.0 - share(right) - share(wrong));
  std::fflush(stdout);
  return differ;
}

// The copied store of --from: STORE (and its WAL and the sequence index beside it) copied to
// --store, opened for writing, so that STORE itself is never written to.
store::MapStore copied_store(const Options& o) {
  if (!std::filesystem::exists(o.from))
    throw std::runtime_error("--from " + o.from + ": no such file");
  copy_store_files(o.from, o.store);
  for (auto path : {store::retrieval_index_header_path, store::retrieval_index_graph_path}) {
    std::filesystem::remove(path(o.store));
    if (std::filesystem::exists(path(o.from)))
      std::filesystem::copy_file(path(o.from), path(o.store));
  }
  return store::MapStore::open(o.store, true);
}

// What the main loop keeps of the frames before its first.
struct History {
  City& city;
  std::vector<Place>& places;
  std::vector<std::size_t>& template_frame;
  std::vector<std::size_t>& experience_frame;
  store::SequenceProgress& progress;
};

// --from: restores the copied store into `system`, builds the sequence index when none was
// beside it (and writes it beside --from), and replays the city over the stored frames. Returns
// the number of stored frames, the first frame the bench drives.
std::size_t start_from(const Options& o, const SystemConfig& config, store::MapStore& map_store,
                       RatSlamSystem& system, History h) {
  try {
    map_store.check_same_run(config, "raw");
  } catch (const store::MapStoreError& e) {
    std::printf("--from: %s; restoring it all the same (the bench measures from its state)\n",
                e.what());
  }
  const double wall0 = wall_s(), cpu0 = cpu_ms();
  map_store.restore(system);
  const std::size_t stored = map_store.frames();
  std::printf("--from %s: %zu frames restored on %s in %.1f s wall, %.1f s CPU\n", o.from.c_str(),
              stored, o.backend.c_str(), wall_s() - wall0, (cpu_ms() - cpu0) / 1000.0);
  sequence_matching::SequenceIndex* index = system.view_cells().retrieval_index();
  const auto exclude = static_cast<std::size_t>(std::max(0, config.sequence.exclude_recent));
  if (index && index->retrievable() == 0 && stored > exclude) {
    const double start = wall_s();
    index->make_retrievable(stored - exclude);  // what the first frame's search would insert
    const double built = wall_s();
    store::save_retrieval_index(o.from, system);
    std::printf(
        "--from: the sequence index built in %.1f s (%zu ends), written beside %s in "
        "%.1f s\n",
        built - start, index->retrievable(), o.from.c_str(), wall_s() - built);
  }
  h.progress = map_store.load_progress();
  const std::vector<store::StoredFrame> frames = map_store.load_frames();
  if (frames.size() != stored)
    throw std::runtime_error("--from: the store lists " + std::to_string(frames.size()) +
                             " frames, not " + std::to_string(stored));
  cv::Mat image;
  Motion motion;
  for (std::size_t f = 0; f < stored; ++f) {
    Place place;
    h.city.next(image, place, motion, f == 0);
    h.places.push_back(place);
    const FrameResult& r = frames[f].result;
    note_experience(h.experience_frame, r.experience_id, f);
    note_template(h.template_frame, r.view, f);
  }
  if (o.checkpoints.front() <= stored)
    throw std::runtime_error("--from: the checkpoints must lie beyond the store's " +
                             std::to_string(stored) + " frames");
  std::fflush(stdout);
  return stored;
}

// FNV-1a over the decisions of a frame (view cell, new or not, matched frame, action,
// experience): equal digests, equal decisions.
void digest_decisions(std::uint64_t& digest, const FrameResult& r) {
  const long long values[] = {r.view.id, r.view.is_new ? 1 : 0, r.view.frame,
                              static_cast<long long>(r.action.type), r.experience_id};
  for (long long v : values)
    for (int i = 0; i < 8; ++i) {
      digest ^= static_cast<std::uint64_t>(v >> (8 * i)) & 0xFF;
      digest *= 0x100000001B3ULL;
    }
}

int run(const Options& o) {
  const SystemConfig config = city_config(o);
  engine::BackendOptions backend_options;
  backend_options.vulkan_device = o.device;
  std::shared_ptr<engine::ComputeBackend> backend =
      engine::create_backend(engine::parse_backend_kind(o.backend), backend_options);

  Spent front, views;  // the raw view cells; the sequence view cells (the raw ones inside)
  Stack stack = make_stack(config, backend, &front, &views);
  RatSlamSystem& system = *stack.system;
  const sequence_matching::SequenceViewCells* sequence_cells = stack.sequence;
  const std::size_t descriptor_bytes = stack.descriptor_bytes;

  auto new_store = [&]() {
    std::filesystem::remove(o.store);
    std::filesystem::remove(o.store + "-wal");
    std::filesystem::remove(o.store + "-shm");
    store::MapStore created = store::MapStore::create(o.store, config, "raw");
    created.begin_session("generated city", store::utc_timestamp_now());
    return created;
  };
  store::MapStore map_store = o.from.empty() ? new_store() : copied_store(o);
  store::SequenceProgress progress;
  progress.image_width = o.width;
  progress.image_height = o.height;

  std::printf(
      "lifelong_bench: %dx%d templates (shifts +-%d), --sequence %d search %s, map %s, backend "
      "%s, store %s every %zu frames, percentiles over the last %zu frames\n",
      o.width, o.height, config.view.vt_shift_match, config.sequence.length, o.search.c_str(),
      o.local_solve > 0 ? ("ceres local " + std::to_string(o.local_solve)).c_str()
                        : "bounded relaxation (200 passes a loop)",
      backend->name().c_str(), o.store.c_str(), o.save_every, o.window);
  std::printf(
      "%9s %7s | %-20s | %-20s | %-20s | %-20s | %-13s | %7s %6s %7s | %8s | %-13s | %9s | "
      "%6s %6s %6s %6s %6s\n",
      "frames", "wall s", "frame ms p50/p99/max", "front end", "sequence", "map", "save ms p50/max",
      "RSS MB", "B/fr", "data MB", "store MB", "loop ms p50/max", "xfer B/fr", "revis%", "right%",
      "wrong%", "seq%", "sbest%");
  std::fflush(stdout);

  City city(o.width, o.height, o.seed);
  std::vector<Place> places;
  std::vector<std::size_t> template_frame;    // template id -> the frame that made it
  std::vector<std::size_t> experience_frame;  // experience id -> the frame that made it
  const std::size_t first =
      o.from.empty() ? 0
                     : start_from(o, config, map_store, system,
                                  {city, places, template_frame, experience_frame, progress});
  std::uint64_t digest = 0xCBF29CE484222325ULL;
  std::vector<store::StoredFrame> unsaved;
  Window w;
  // Revisit frames: matched at the right place, at a wrong one, decided by the sequence, and
  // whose sequence search's best end (decided or not) is at the right place.
  std::size_t revisits = 0, right = 0, wrong = 0, by_sequence = 0, best_end_right = 0;
  double amortised_save_ms = 0;  // the last save's time over the frames it saved
  const auto wall_start = std::chrono::steady_clock::now();
  cv::Mat image;
  std::size_t next_checkpoint = 0;
  const std::size_t last = o.checkpoints.back();
  places.reserve(last);
  for (std::size_t f = first; f < last; ++f) {
    Place place;
    Motion motion;
    city.next(image, place, motion, f == 0);
    places.push_back(place);

    front = views = Spent{};
    const std::uint64_t moved_before = moved_bytes(*backend);
    const double start = cpu_ms();
    const FrameResult r = system.step(image, ChannelOrder::kBGR, motion);
    const double stepped = cpu_ms();
    digest_decisions(digest, r);
    double save_ms = 0;
    unsaved.push_back({r, "city_" + std::to_string(f), 0});
    if (unsaved.size() == o.save_every) {
      map_store.save(system, unsaved, progress);
      unsaved.clear();
      save_ms = cpu_ms() - stepped;
      w.save.push_back(save_ms);
    }
    const std::uint64_t moved = moved_bytes(*backend) - moved_before;
    w.transfer.push_back(moved);
    w.transfer_front.push_back(front.bytes);
    w.transfer_sequence.push_back(views.bytes - front.bytes);
    const double frame_ms = stepped - start;
    if (save_ms > 0) amortised_save_ms = save_ms / static_cast<double>(o.save_every);
    w.total.push_back(frame_ms + amortised_save_ms);
    w.front.push_back(front.ms);
    w.sequence.push_back(views.ms - front.ms);
    w.map.push_back(frame_ms - views.ms);
    if (r.action.type == ExperienceActionType::kCreateEdge) w.loop.push_back(frame_ms);

    note_experience(experience_frame, r.experience_id, f);
    // Recognition: the frame (sequence) or the template's first frame (front end) matched.
    note_template(template_frame, r.view, f);
    auto at_place = [&places, &place](long long frame) {
      return same_place(places[static_cast<std::size_t>(frame)], place);
    };
    if (place.revisit) {
      ++revisits;
      if (r.view.sequence) ++by_sequence;
      const sequence_matching::SequenceDecision& searched = sequence_cells->last_decision();
      if (searched.searched && searched.end >= 0 && at_place(searched.end)) ++best_end_right;
      long long matched = -1;
      if (r.view.frame >= 0)
        matched = r.view.frame;
      else if (!r.view.is_new && r.view.id >= 0 &&
               static_cast<std::size_t>(r.view.id) < template_frame.size())
        matched = static_cast<long long>(template_frame[static_cast<std::size_t>(r.view.id)]);
      if (matched >= 0 && static_cast<std::size_t>(matched) + 1 < f)
        (at_place(matched) ? right : wrong)++;
    }
    keep_last(w.total, o.window), keep_last(w.front, o.window), keep_last(w.sequence, o.window);
    keep_last(w.map, o.window), keep_last(w.transfer, o.window);
    keep_last(w.transfer_front, o.window), keep_last(w.transfer_sequence, o.window);
    keep_last(w.save, o.window / o.save_every + 1), keep_last(w.loop, std::size_t{64});

    if (f + 1 != o.checkpoints[next_checkpoint]) continue;
    const Percentiles total = percentiles(tail(w.total, o.window));
    const Percentiles front = percentiles(tail(w.front, o.window));
    const Percentiles seq = percentiles(tail(w.sequence, o.window));
    const Percentiles map = percentiles(tail(w.map, o.window));
    const Percentiles save =
        percentiles(tail(w.save, std::max<std::size_t>(1, o.window / o.save_every)));
    const Percentiles loop = percentiles(tail(w.loop, 64));
    auto mean_bytes = [&](const std::vector<std::uint64_t>& v) {
      const std::vector<std::uint64_t> last_frames = tail(v, o.window);
      double sum = 0;
      for (std::uint64_t b : last_frames) sum += static_cast<double>(b);
      return sum / static_cast<double>(std::max<std::size_t>(1, last_frames.size()));
    };
    const double moved_per_frame = mean_bytes(w.transfer);
    const long long rss = resident_bytes();
    const std::size_t frames = f + 1;
    const ExperienceMap& em = system.experience_map();
    const double data_bytes = static_cast<double>(frames * descriptor_bytes) +
                              static_cast<double>(system.view_cells().size()) * o.width * o.height +
                              static_cast<double>(em.experiences().size() * sizeof(Experience)) +
                              static_cast<double>(em.links().size() * sizeof(ExperienceLink));
    const double store_mb =
        static_cast<double>(file_bytes(o.store) + file_bytes(o.store + "-wal")) / 1e6;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    auto share = [revisits](std::size_t n) {
      return revisits ? 100.0 * static_cast<double>(n) / static_cast<double>(revisits) : 0.0;
    };
    std::printf(
        "%9zu %7.0f | %6.2f %6.2f %6.1f | %6.2f %6.2f %6.1f | %6.2f %6.2f %6.1f | "
        "%6.2f %6.2f %6.1f | %6.1f %6.1f | %7.1f %6.0f %7.1f | %8.1f | %6.2f %6.1f | %9.0f | "
        "%6.1f %6.1f %6.2f %6.1f %6.1f\n",
        frames, wall, total.p50, total.p99, total.max, front.p50, front.p99, front.max, seq.p50,
        seq.p99, seq.max, map.p50, map.p99, map.max, save.p50, save.max,
        static_cast<double>(rss) / 1e6, static_cast<double>(rss) / static_cast<double>(frames),
        data_bytes / 1e6, store_mb, loop.p50, loop.max, moved_per_frame,
        100.0 * static_cast<double>(revisits) / static_cast<double>(frames - first), share(right),
        share(wrong), share(by_sequence), share(best_end_right));
    const MapSolveCounts& solves = em.solve_counts();
    std::printf(
        "          (templates %zu, sequence frames %zu, experiences %zu, links %zu, loop-closure "
        "frames in window %zu; solves local %zu whole %zu not converged %zu failed %zu; "
        "host<->device B/frame: front end %.0f, sequence %.0f, the rest %.0f)\n",
        system.view_cells().size(), sequence_cells->frames(), em.experiences().size(),
        em.links().size(), std::min<std::size_t>(w.loop.size(), 64), solves.local, solves.whole,
        solves.not_converged, solves.failed, mean_bytes(w.transfer_front),
        mean_bytes(w.transfer_sequence),
        moved_per_frame - mean_bytes(w.transfer_front) - mean_bytes(w.transfer_sequence));
    // glibc's view of the heap: what is allocated (arena and mmapped blocks) against what the
    // arenas hold free, so the resident set splits into live data, fragmentation and the rest.
    const struct mallinfo2 heap = mallinfo2();
    std::printf(
        "          (heap MB: in use %.1f (of it mmapped blocks %.1f), free in arenas %.1f, arena "
        "top %.1f)\n",
        static_cast<double>(heap.uordblks + heap.hblkhd) / 1e6,
        static_cast<double>(heap.hblkhd) / 1e6, static_cast<double>(heap.fordblks) / 1e6,
        static_cast<double>(heap.keepcost) / 1e6);
    std::printf("          (decisions of frames %zu .. %zu: digest %016llx)\n", first, f,
                static_cast<unsigned long long>(digest));
    std::fflush(stdout);
    ++next_checkpoint;
  }
  if (o.resume_check == 0) return 0;
  const std::size_t differ =
      resume_check(o, config, backend, system, {city, places, experience_frame, last});
  return differ == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    check_options(o);
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lifelong_bench: %s\n", e.what());
    return 1;
  }
}
