// MapStore and run_sequence's --map / --resume: the saved state equals the live one field by
// field, a resumed run equals an uninterrupted one exactly, localisation learns nothing, and
// every kind of bad store is a MapStoreError naming the file and the problem.
#include "store/map_store.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "config/ini_config.hpp"
#include "frontends/gsom_view_cells.hpp"
#include "pipeline/localise_runner.hpp"
#include "pipeline/sequence_runner.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/sequence_index.hpp"
#include "sequence_matching/sequence_state.hpp"
#include "store/retrieval_index_file.hpp"
#include "store/row_checksum.hpp"
#include "store/store_tables.hpp"
#include "store/store_test_support.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"
#include "support/text_file.hpp"

namespace ratslam {
using ratslam::test::read_text;

namespace {

namespace fs = std::filesystem;
using store::MapStore;
using store::MapStoreError;
using test::TempDir;

// An objects row as MapStore::save writes it: the values, then their RowChecksum.
void insert_object(SqliteDatabase& db, std::int64_t id, std::int64_t experience,
                   const std::string& label, double score, std::int64_t frame, double bearing,
                   std::int64_t has_range, double range, double extent) {
  SqliteStatement insert = db.prepare("INSERT INTO objects VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  store::RowChecksum sum("objects");
  sum.add(id).add(experience).add(label).add(score).add(frame).add(bearing).add(has_range);
  sum.add(range).add(extent);
  insert.bind(1, id).bind(2, experience).bind(3, label).bind(4, score).bind(5, frame);
  insert.bind(6, bearing).bind(7, has_range).bind(8, range).bind(9, extent).bind(10, sum.value());
  insert.run();
}

class MapStoreTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("ratslam_map_store");
    route_ = new DemoRoute(generate_demo_route(test::small_route_params(), dir_->str("route")));
  }
  static void TearDownTestSuite() {
    delete route_;
    delete dir_;
  }

  SequenceInput input() const {
    SequenceInput in;
    in.image_folders = {route_->image_dir};
    in.odometry_csv = route_->odometry_csv;
    return in;
  }
  //! The same input, failing when frame `fail_at` is read.
  SequenceInput failing_input(std::size_t fail_at) const {
    SequenceInput in;
    in.odometry_csv = route_->odometry_csv;
    const std::string folder = route_->image_dir;
    in.frame_source = [folder, fail_at]() -> std::unique_ptr<FrameSource> {
      return std::make_unique<test::FailingFrameSource>(open_image_folders({folder}), fail_at);
    };
    return in;
  }
  RunOptions options(const std::string& out) const {
    RunOptions o;
    o.out_dir = tmp_.str(out);
    o.progress = false;
    o.plots = false;
    o.keep_results = true;
    return o;
  }

  // A finished run's store with all 80 frames.
  std::string mapped_store() {
    RunOptions o = options("mapped");
    o.map_store = tmp_.str("mapped.db");
    o.map_save_interval = 9;
    run_sequence(config_, input(), o);
    return o.map_store;
  }

  static TempDir* dir_;
  static DemoRoute* route_;
  TempDir tmp_{"ratslam_map_store_case"};
  SystemConfig config_ = preset_config("demo");
};
TempDir* MapStoreTest::dir_ = nullptr;
DemoRoute* MapStoreTest::route_ = nullptr;

TEST_F(MapStoreTest, SavedStateEqualsTheLiveSystemFieldByField) {
  RunOptions o = options("out");
  o.map_store = tmp_.str("map.db");
  o.map_save_interval = 7;  // 80 frames: 11 full saves and a last one of 3
  const RunSummary summary = run_sequence(config_, input(), o);

  RatSlamSystem live(config_);
  for (const test::RouteFrame& f : test::load_route(test::small_route_params(), tmp_.str("r")))
    live.step(f.image, ChannelOrder::kBGR, f.motion);

  const MapStore store = MapStore::open(o.map_store, false);
  EXPECT_EQ(store.format_version(), store::kMapStoreFormatVersion);
  EXPECT_EQ(store.front_end(), "raw");
  EXPECT_EQ(store.frames(), 80u);
  EXPECT_EQ(format_ini_config(store.config()), format_ini_config(config_));
  const std::optional<SystemState> saved = store.load_state();
  ASSERT_TRUE(saved);
  test::expect_same_states(*saved, live.state());
  const std::vector<store::StoredFrame> frames = store.load_frames();
  ASSERT_EQ(frames.size(), summary.results.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    test::expect_same_frames(frames[i].result, summary.results[i]);
    EXPECT_EQ(frames[i].name, "frame_" + std::string(5 - std::to_string(i).size(), '0') +
                                  std::to_string(i) + ".png");
  }
  const store::SequenceProgress progress = store.load_progress();
  EXPECT_EQ(progress.image_width, 160);
  EXPECT_EQ(progress.image_height, 60);
  EXPECT_FALSE(progress.visual_odometry);
}

// The interrupted run saves every 5 frames, so it loses up to 4 frames, which the resume redoes.
void expect_resume_equals_uninterrupted(const SystemConfig& config, const SequenceInput& full,
                                        const SequenceInput& interrupted, RunOptions options,
                                        const TempDir& tmp, const std::string& tag) {
  RunOptions plain = options;
  plain.out_dir = tmp.str(tag + "_plain");
  const RunSummary expected = run_sequence(config, full, plain);

  RunOptions first = options;
  first.out_dir = tmp.str(tag + "_first");
  first.map_store = tmp.str(tag + ".db");
  first.map_save_interval = 5;
  EXPECT_THROW(run_sequence(config, interrupted, first), std::runtime_error);

  RunOptions resumed = first;
  resumed.out_dir = tmp.str(tag + "_resumed");
  resumed.resume = true;
  const RunSummary got = run_sequence(config, full, resumed);
  ASSERT_EQ(got.results.size(), expected.results.size());
  for (std::size_t i = 0; i < got.results.size(); ++i)
    test::expect_same_frames(got.results[i], expected.results[i]);
  EXPECT_EQ(got.experiences, expected.experiences);
  EXPECT_EQ(got.loop_closures, expected.loop_closures);
  // The written map, node by node and link by link, and every frame row: byte for byte.
  for (const char* file : {"experience_map.json", "experiences.csv", "links.csv", "frames.csv"})
    EXPECT_EQ(read_text(fs::path(resumed.out_dir) / file),
              read_text(fs::path(plain.out_dir) / file))
        << file;
}

TEST_F(MapStoreTest, ResumeAfterAnInterruptionEqualsAnUninterruptedRun) {
  // In the first lap, at a save boundary, and in the second lap (loop closures after it).
  for (std::size_t fail_at : {3u, 13u, 40u, 66u}) {
    SCOPED_TRACE("interrupted at frame " + std::to_string(fail_at));
    expect_resume_equals_uninterrupted(config_, input(), failing_input(fail_at), options(""), tmp_,
                                       "at" + std::to_string(fail_at));
    const MapStore store = MapStore::open(tmp_.str("at" + std::to_string(fail_at) + ".db"), false);
    EXPECT_EQ(store.frames(), 80u);
  }
}

TEST_F(MapStoreTest, AnInterruptedRunKeepsItsLastSave) {
  RunOptions o = options("out");
  o.map_store = tmp_.str("map.db");
  o.map_save_interval = 5;
  EXPECT_THROW(run_sequence(config_, failing_input(23), o), std::runtime_error);
  const MapStore store = MapStore::open(o.map_store, false);
  EXPECT_EQ(store.frames(), 20u);  // saves after frames 5, 10, 15, 20; 21..23 were not saved
  EXPECT_EQ(store.load_state()->frames, 20u);
}

TEST_F(MapStoreTest, ResumeWithVisualOdometryEqualsAnUninterruptedRun) {
  SequenceInput full = input(), interrupted = failing_input(37);
  full.odometry_csv.clear();
  interrupted.odometry_csv.clear();
  expect_resume_equals_uninterrupted(config_, full, interrupted, options(""), tmp_, "vo");
}

TEST_F(MapStoreTest, ResumeWithTheGistFrontEndEqualsAnUninterruptedRun) {
  // Gist is slow: one lap of 20 frames, interrupted at 12.
  DemoRouteParams p = test::small_route_params();
  p.laps = 1;
  p.frames_per_lap = 20;  // the generator's minimum
  const DemoRoute route = generate_demo_route(p, tmp_.str("short"));
  SequenceInput full;
  full.image_folders = {route.image_dir};
  full.odometry_csv = route.odometry_csv;
  SequenceInput interrupted;
  interrupted.odometry_csv = route.odometry_csv;
  interrupted.frame_source = [folder = route.image_dir]() -> std::unique_ptr<FrameSource> {
    return std::make_unique<test::FailingFrameSource>(open_image_folders({folder}), 12);
  };
  RunOptions o = options("");
  o.front_end = "gist";
  o.make_view_cells = [](const SystemConfig&) -> std::unique_ptr<ViewCells> {
    return std::make_unique<frontends::GsomViewCells>();
  };
  expect_resume_equals_uninterrupted(config_, full, interrupted, o, tmp_, "gist");
}

// Sequence matching on the small route: short sequences and a short exclusion, so that the
// second lap is recognised by its sequences.
SystemConfig sequence_config() {
  SystemConfig c = preset_config("demo");
  c.sequence.length = 5;
  c.sequence.enhancement_radius = 3;
  c.sequence.uniqueness_radius = 3;
  c.sequence.exclude_recent = 20;
  return c;
}

void use_sequence_view_cells(RunOptions& o) {
  o.make_view_cells = [](const SystemConfig& c) {
    return make_view_cells("raw", c, engine::create_backend(engine::BackendKind::kCpu));
  };
}

TEST_F(MapStoreTest, ResumeWithSequenceMatchingEqualsAnUninterruptedRun) {
  const SystemConfig config = sequence_config();
  RunOptions o = options("");
  use_sequence_view_cells(o);
  RunOptions plain = o;
  plain.out_dir = tmp_.str("seq_reference");
  const RunSummary reference = run_sequence(config, input(), plain);
  std::size_t by_sequence = 0;  // frames recognised by their sequence (a frame in the past)
  for (const FrameResult& r : reference.results)
    by_sequence += r.view.frame >= 0 && r.view.frame + 20 < static_cast<long long>(r.frame);
  EXPECT_GE(by_sequence, 10u);  // so the comparisons below cover sequence decisions
  // Before anything is saved (0: nothing processed, 3: before the first save), at a save, after
  // several, and in the recognised second lap.
  for (std::size_t fail_at : {0u, 3u, 10u, 27u, 58u}) {
    SCOPED_TRACE("interrupted at frame " + std::to_string(fail_at));
    const std::string tag = "seq" + std::to_string(fail_at);
    expect_resume_equals_uninterrupted(config, input(), failing_input(fail_at), o, tmp_, tag);
    const MapStore store = MapStore::open(tmp_.str(tag + ".db"), false);
    EXPECT_EQ(store.frames(), 80u);
    const std::optional<SystemState> saved = store.load_state();
    ASSERT_TRUE(saved);
    EXPECT_EQ(saved->view_cells.frames.size(), 80u);  // every frame's descriptor, once
  }
}

// The first `count` frames of `inner`, then the end of the input (a run that stops there).
class FirstFrames final : public FrameSource {
 public:
  FirstFrames(std::unique_ptr<FrameSource> inner, std::size_t count)
      : inner_(std::move(inner)), count_(count) {}
  bool next(Frame& frame) override { return given_++ < count_ && inner_->next(frame); }
  long long size() const override { return static_cast<long long>(count_); }

 private:
  std::unique_ptr<FrameSource> inner_;
  std::size_t count_, given_ = 0;
};

// With `search = indexed` a finished run leaves its sequence index beside the store
// (store/retrieval_index_file.hpp); a restore loads it when it is the graph of the stored frames,
// and a resume that goes on from it gives the uninterrupted run's frames. A damaged graph file,
// or a graph of more frames than the store holds, is not loaded: the index is rebuilt.
TEST_F(MapStoreTest, TheSequenceIndexBesideTheStoreIsLoadedWhenItFits) {
  SystemConfig config = sequence_config();
  config.sequence.search = "indexed";
  RunOptions o = options("");
  use_sequence_view_cells(o);
  // Visual odometry: the odometry CSV would not let a run stop at frame 60.
  SequenceInput full = input();
  full.odometry_csv.clear();
  RunOptions plain = o;
  plain.out_dir = tmp_.str("index_plain");
  const RunSummary expected = run_sequence(config, full, plain);
  EXPECT_FALSE(fs::exists(store::retrieval_index_header_path(tmp_.str("none.db"))));

  const std::string folder = route_->image_dir;
  SequenceInput first60 = full;
  first60.image_folders.clear();
  first60.frame_source = [folder]() -> std::unique_ptr<FrameSource> {
    return std::make_unique<FirstFrames>(open_image_folders({folder}), 60);
  };
  const auto backend =
      std::shared_ptr<engine::ComputeBackend>(engine::create_backend(engine::BackendKind::kCpu));
  // What a restore of `path` loads: the ends retrievable before the first search.
  const auto restored_ends = [&](const std::string& path) {
    const MapStore store = MapStore::open(path, false);
    RatSlamSystem system(config, make_view_cells("raw", config, backend), backend);
    store.restore(system);
    return system.view_cells().retrieval_index()->retrievable();
  };
  const auto resume_equals_uninterrupted = [&](const std::string& path, const std::string& tag) {
    RunOptions resumed = o;
    resumed.out_dir = tmp_.str(tag);
    resumed.map_store = path;
    resumed.resume = true;
    const RunSummary got = run_sequence(config, full, resumed);
    ASSERT_EQ(got.results.size(), expected.results.size());
    for (std::size_t i = 0; i < got.results.size(); ++i)
      test::expect_same_frames(got.results[i], expected.results[i]);
  };
  const auto first_run = [&](const std::string& tag) {
    RunOptions first = o;
    first.out_dir = tmp_.str(tag + "_first");
    first.map_store = tmp_.str(tag + ".db");
    first.map_save_interval = 7;
    EXPECT_EQ(run_sequence(config, first60, first).frames, 60u);
    return first.map_store;
  };

  const std::string path = first_run("index");
  ASSERT_TRUE(fs::exists(store::retrieval_index_header_path(path)));
  ASSERT_TRUE(fs::exists(store::retrieval_index_graph_path(path)));
  const std::size_t saved = restored_ends(path);
  EXPECT_GT(saved, 20u);  // the ends of the first 60 frames outside exclude_recent
  EXPECT_LE(saved, 60u - 20u);
  resume_equals_uninterrupted(path, "index_resumed");
  // The resumed run ended too: its index, of all 80 frames, replaced the one of 60.
  EXPECT_GT(restored_ends(path), saved);

  // A damaged graph: rebuilt on the first search, the same frames.
  const std::string damaged = first_run("damaged");
  {
    std::fstream graph(store::retrieval_index_graph_path(damaged),
                       std::ios::in | std::ios::out | std::ios::binary);
    graph.seekp(200);
    graph.put('\x5a');
  }
  EXPECT_EQ(restored_ends(damaged), 0u);
  resume_equals_uninterrupted(damaged, "damaged_resumed");
  // The header and graph of the 80-frame run on a store of these 60 frames: the same frames,
  // but 59 ends where the next search of 60 frames has 40 (exclude_recent 20), so the graph
  // would offer ends the uninterrupted run had not indexed yet: not loaded.
  const std::string other = first_run("other");
  fs::copy_file(store::retrieval_index_header_path(path), store::retrieval_index_header_path(other),
                fs::copy_options::overwrite_existing);
  fs::copy_file(store::retrieval_index_graph_path(path), store::retrieval_index_graph_path(other),
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(restored_ends(other), 0u);
}

// A store made but killed before its first save (it holds its configuration and no frame):
// --resume runs from frame 0, also with visual odometry (which such a store once refused).
TEST_F(MapStoreTest, ResumeOfAStoreWithNothingSavedRunsFromFrameZero) {
  SequenceInput full = input(), interrupted = failing_input(3);
  full.odometry_csv.clear();
  interrupted.odometry_csv.clear();
  expect_resume_equals_uninterrupted(config_, full, interrupted, options(""), tmp_, "empty_vo");
  // A store that was only created (the interrupted run above saved nothing either).
  const std::string path = tmp_.str("created.db");
  { MapStore::create(path, config_, "raw"); }
  RunOptions o = options("created");
  o.map_store = path;
  o.resume = true;
  EXPECT_EQ(run_sequence(config_, full, o).frames, 80u);
  // A real difference is still refused, and named.
  RunOptions other = options("created_other");
  other.map_store = tmp_.str("created_other.db");
  { MapStore::create(other.map_store, config_, "raw"); }
  other.resume = true;
  SystemConfig changed = config_;
  changed.view.vt_match_threshold *= 2;
  EXPECT_ERROR_MENTIONING(MapStoreError, run_sequence(changed, full, other),
                          {"vt_match_threshold"});
}

// What each save writes: the frames and sequence frames since the last save, appended; the
// experiences and pose-cell views whose values changed, and no others.
TEST_F(MapStoreTest, ASaveWritesWhatChangedSinceTheLastSave) {
  SystemConfig config = sequence_config();
  config.experience_map.exp_bounded_loops =
      5;  // relaxation only after a loop link: experiences stay put
  const auto backend =
      std::shared_ptr<engine::ComputeBackend>(engine::create_backend(engine::BackendKind::kCpu));
  RatSlamSystem system(config, make_view_cells("raw", config, backend), backend);
  const std::string path = tmp_.str("rows.db");
  MapStore store = MapStore::create(path, config, "raw");
  store::SequenceProgress progress;
  progress.image_width = 160;
  progress.image_height = 60;
  std::vector<store::StoredFrame> pending;
  std::size_t experiences_before = 0, quiet_saves = 0;
  bool loop_since_save = false;
  const std::vector<test::RouteFrame> route =
      test::load_route(test::small_route_params(), tmp_.str("r"));
  for (const test::RouteFrame& f : route) {
    const FrameResult r = system.step(f.image, ChannelOrder::kBGR, f.motion);
    loop_since_save = loop_since_save || r.action.type == ExperienceActionType::kCreateEdge;
    pending.push_back({r, "f" + std::to_string(r.frame) + ".png"});
    if (pending.size() < 10) continue;
    store.save(system, pending, progress);
    const store::SaveRows& rows = store.last_save_rows();
    EXPECT_EQ(rows.frames, 10u);
    EXPECT_EQ(rows.sequence_frames, 10u);
    const std::size_t experiences = system.experience_map().experiences().size();
    if (!loop_since_save) {
      // Nothing moved an old experience: only the new ones are written.
      EXPECT_EQ(rows.experiences, experiences - experiences_before) << "at " << r.frame;
      ++quiet_saves;
    }
    EXPECT_LE(rows.pose_cell_views, system.pose_cells().views().size());
    experiences_before = experiences;
    loop_since_save = false;
    pending.clear();
  }
  EXPECT_GE(quiet_saves, 3u);
  // Saved again with nothing new: no row but run_state's.
  store.save(system, {}, progress);
  EXPECT_EQ(store.last_save_rows().frames, 0u);
  EXPECT_EQ(store.last_save_rows().sequence_frames, 0u);
  EXPECT_EQ(store.last_save_rows().experiences, 0u);
  EXPECT_EQ(store.last_save_rows().pose_cell_views, 0u);
  EXPECT_EQ(store.last_save_rows().view_cells, 0u);
  const MapStore reopened = MapStore::open(path, false);
  const std::optional<SystemState> saved = reopened.load_state();
  ASSERT_TRUE(saved);
  test::expect_same_states(*saved, system.state());
}

// A version-3 store with sequence matching (every frame packed into run_state's front-end blob,
// the pose-cell views in run_state's pose_cell_views blob), made from a version-4 store by a
// fixture: it resumes to the uninterrupted run's map, and its first save makes it version 4.
void make_version3(const std::string& path) {
  SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
  SqliteTransaction transaction(db);
  SqliteStatement select = db.prepare(store::run_state_table().select_sql("WHERE id = 1"));
  ASSERT_TRUE(select.step());
  store::RowReader reader(select, "run_state");
  store::RunStateRow state = store::run_state_table().read(reader);
  select.reset();
  // The pose-cell views back into their blob.
  std::vector<double> views;
  SqliteStatement view_rows = db.prepare("SELECT x, y, th, decay FROM pose_cell_views ORDER BY id");
  while (view_rows.step())
    for (int c = 0; c < 4; ++c) views.push_back(view_rows.column_double(c));
  state.pose_cell_views.resize(views.size() * sizeof(double));
  std::memcpy(state.pose_cell_views.data(), views.data(), state.pose_cell_views.size());
  // The frames into the sequence view cells' record, after the front end's own bytes.
  const sequence_matching::DescriptorLayout layout =
      sequence_matching::make_frame_descriptor_encoder("raw", sequence_config())->layout();
  sequence_matching::SequenceFrames none, frames;
  const std::vector<std::uint8_t> own =
      sequence_matching::unpack_sequence_state(state.view_cells_front_end, layout, &none);
  SqliteStatement frame_rows =
      db.prepare("SELECT template_id, descriptor FROM sequence_frames ORDER BY frame");
  while (frame_rows.step()) {
    frames.template_of_frame.push_back(static_cast<int>(frame_rows.column_int(0)));
    const std::vector<std::uint8_t> d = frame_rows.column_blob(1);
    frames.bytes.insert(frames.bytes.end(), d.begin(), d.end());
  }
  ASSERT_GT(frames.template_of_frame.size(), 0u);
  state.view_cells_front_end = sequence_matching::pack_sequence_state(own, frames, layout);
  SqliteStatement replace = db.prepare(store::run_state_table().insert_sql(true));
  store::run_state_table().insert(replace, state);
  db.exec("DROP TABLE pose_cell_views; DROP TABLE sequence_frames; PRAGMA user_version = 3");
  SqliteStatement meta = db.prepare(store::meta_table().insert_sql(true));
  store::meta_table().insert(meta, {"format_version", "3"});
  transaction.commit();
}

TEST_F(MapStoreTest, AVersion3SequenceStoreResumesToTheUninterruptedMap) {
  const SystemConfig config = sequence_config();
  RunOptions o = options("");
  use_sequence_view_cells(o);
  RunOptions plain = o;
  plain.out_dir = tmp_.str("v3_plain");
  run_sequence(config, input(), plain);

  RunOptions first = o;
  first.out_dir = tmp_.str("v3_first");
  first.map_store = tmp_.str("v3.db");
  first.map_save_interval = 5;
  EXPECT_THROW(run_sequence(config, failing_input(47), first), std::runtime_error);
  make_version3(first.map_store);
  {
    const MapStore v3 = MapStore::open(first.map_store, false);
    ASSERT_EQ(v3.format_version(), 3);
    EXPECT_EQ(v3.frames(), 45u);
    EXPECT_EQ(v3.load_state()->view_cells.frames.size(), 0u);  // they are in the packed record
  }
  RunOptions resumed = first;
  resumed.out_dir = tmp_.str("v3_resumed");
  resumed.resume = true;
  run_sequence(config, input(), resumed);
  for (const char* file : {"experience_map.json", "experiences.csv", "links.csv", "frames.csv"})
    EXPECT_EQ(read_text(fs::path(resumed.out_dir) / file),
              read_text(fs::path(plain.out_dir) / file))
        << file;
  const MapStore v4 = MapStore::open(first.map_store, false);
  EXPECT_EQ(v4.format_version(), 4);
  EXPECT_EQ(v4.load_state()->view_cells.frames.size(), 80u);
}

// What a killed MapStore::create leaves (`<path>.creating-<digits>` and its journal) goes with
// the next create or writable open of that path; nothing else does, nor a creation whose
// process still holds SQLite's lock.
TEST_F(MapStoreTest, LeftoversOfAKilledCreationAreRemovedOnTheNextOpen) {
  const std::string path = tmp_.str("k.db");
  auto touch = [](const std::string& name) { std::ofstream(name) << "x"; };
  const std::vector<std::string> leftovers = {
      path + ".creating-123", path + ".creating-123-journal", path + ".creating-4567-journal"};
  const std::vector<std::string> others = {
      path + ".creating-12a", path + ".creating-", path + ".creating-9-journal.bak",
      tmp_.str("kk.db.creating-5"), path + "-journal.creating-1"};
  for (const std::string& f : leftovers) touch(f);
  for (const std::string& f : others) touch(f);
  // A live creation: another process holds a write transaction on its file.
  const std::string live = path + ".creating-777";
  int ready[2], done[2];
  ASSERT_EQ(pipe(ready), 0);
  ASSERT_EQ(pipe(done), 0);
  const pid_t child = fork();
  if (child == 0) {
    {
      SqliteDatabase db(live, SqliteDatabase::Mode::kCreate);
      db.exec("CREATE TABLE t(x); BEGIN EXCLUSIVE; INSERT INTO t VALUES(1)");
      char c = 1;
      if (write(ready[1], &c, 1) != 1) _exit(1);
      if (read(done[0], &c, 1) != 1) _exit(1);
    }
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(read(ready[0], &c, 1), 1);
  { MapStore::create(path, config_, "raw"); }
  for (const std::string& f : leftovers) EXPECT_FALSE(fs::exists(f)) << f;
  for (const std::string& f : others) EXPECT_TRUE(fs::exists(f)) << f;
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(live + "-journal"));
  ASSERT_EQ(write(done[1], &c, 1), 1);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_EQ(status, 0);
  // Its process gone, the live one is a leftover too: a writable open removes it, a read-only
  // open removes nothing.
  touch(path + ".creating-88");
  { const MapStore reader = MapStore::open(path, false); }
  EXPECT_TRUE(fs::exists(path + ".creating-88"));
  { MapStore writer = MapStore::open(path, true); }
  EXPECT_FALSE(fs::exists(live));
  EXPECT_FALSE(fs::exists(path + ".creating-88"));
  for (const std::string& f : others) EXPECT_TRUE(fs::exists(f)) << f;
}

TEST_F(MapStoreTest, LocaliseRecognisesTheMappedRouteAndLearnsNothing) {
  const std::string path = mapped_store();
  const std::string before = read_text(path);
  const MapStore map = MapStore::open(path, false);
  const std::vector<store::StoredFrame> mapped = map.load_frames();
  const std::optional<SystemState> state = map.load_state();

  LocaliseOptions o;
  o.map_store = path;
  o.out_dir = tmp_.str("localised");
  o.progress = false;
  o.keep_results = true;
  const LocaliseSummary s = localise_sequence(input(), o);
  EXPECT_EQ(s.frames, 80u);
  EXPECT_EQ(s.map_view_cells, state->view_cells.records.size());
  EXPECT_EQ(s.map_experiences, state->map.experiences.size());
  // Every frame of the mapped route is in the map: the template it created (matched exactly)
  // or the one it matched.
  EXPECT_EQ(s.recognised_frames, 80u);
  for (std::size_t i = 0; i < s.results.size(); ++i) {
    const LocalisationResult& r = s.results[i];
    if (mapped[i].result.view.is_new) {
      EXPECT_EQ(r.view.id, mapped[i].result.view.id) << "frame " << i;
      EXPECT_EQ(r.view.error, 0.0) << "frame " << i;
    }
    EXPECT_FALSE(r.view.is_new);
    if (r.experience_id >= 0) {
      const Experience& e = state->map.experiences[r.experience_id];
      EXPECT_EQ(e.view_id, r.view.id);
      EXPECT_EQ(r.map_x, e.x);
    }
  }
  EXPECT_GT(s.localised_frames, 60u);
  EXPECT_EQ(read_text(path), before);  // opened read-only: not a byte changed
  const std::string csv = read_text(fs::path(o.out_dir) / "localisation.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 81);
  EXPECT_TRUE(fs::exists(fs::path(o.out_dir) / "localisation_summary.json"));
}

TEST_F(MapStoreTest, LocaliseRejectsAnotherConfiguration) {
  const std::string path = mapped_store();
  LocaliseOptions o;
  o.map_store = path;
  o.out_dir = tmp_.str("localised");
  o.progress = false;
  o.config = preset_config("stlucia");
  EXPECT_ERROR_MENTIONING(MapStoreError, localise_sequence(input(), o),
                          {path, "different configuration"});
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / "localisation.csv"));
}

TEST_F(MapStoreTest, NewRunRefusesAnExistingStore) {
  const std::string path = mapped_store();
  RunOptions o = options("again");
  o.map_store = path;
  EXPECT_ERROR_MENTIONING(MapStoreError, run_sequence(config_, input(), o),
                          {path, "already exists", "--resume"});
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::create(path, config_, "raw"), "already exists");
}

TEST_F(MapStoreTest, ResumeOfAMissingStoreStartsANewOne) {
  RunOptions o = options("out");
  o.map_store = tmp_.str("new.db");
  o.resume = true;
  EXPECT_EQ(run_sequence(config_, input(), o).frames, 80u);
  EXPECT_EQ(MapStore::open(o.map_store, false).frames(), 80u);
}

TEST_F(MapStoreTest, ResumeWithAnotherConfigurationNamesTheKey) {
  const std::string path = mapped_store();
  SystemConfig other = config_;
  other.view.vt_match_threshold = 0.05;
  RunOptions o = options("resumed");
  o.map_store = path;
  o.resume = true;
  EXPECT_ERROR_MENTIONING(MapStoreError, run_sequence(other, input(), o),
                          {path, "different configuration", "vt_match_threshold", "0.045", "0.05"});
  o.front_end = "hsi";
  EXPECT_ERROR_MENTIONING(MapStoreError, run_sequence(config_, input(), o),
                          {path, "front end 'raw'", "'hsi'"});
  // A ROS topic prefix cannot change the map: not compared.
  SystemConfig renamed = config_;
  renamed.topic_root = "/elsewhere/";
  o.front_end = "raw";
  EXPECT_EQ(run_sequence(renamed, input(), o).frames, 80u);
  // Nor what localisation compares with; an index key that shapes the map is.
  const MapStore store = MapStore::open(path, false);
  SystemConfig scanning = config_;
  scanning.sequence.index_localise_scan = "every";
  scanning.pose_cells.exp_localise = "mapping";
  EXPECT_NO_THROW(store.check_same_run(scanning, "raw"));
  scanning.sequence.index_window = 7;
  EXPECT_ERROR_MENTIONING(MapStoreError, store.check_same_run(scanning, "raw"), {"index_window"});
}

TEST_F(MapStoreTest, ResumeWithAnotherInputIsAnError) {
  const std::string path = mapped_store();
  // The same images under other names.
  const fs::path renamed = tmp_.path() / "renamed";
  fs::create_directories(renamed);
  for (const auto& entry : fs::directory_iterator(route_->image_dir))
    fs::copy_file(entry.path(), renamed / ("img_" + entry.path().filename().string()));
  RunOptions o = options("resumed");
  o.map_store = path;
  o.resume = true;
  SequenceInput in = input();
  in.image_folders = {renamed.string()};
  EXPECT_ERROR_MENTIONING(InputError, run_sequence(config_, in, o),
                          {"frame 0", "img_frame_00000.png", "frame_00000.png", "same input"});

  // The first 40 frames only: the store already holds more.
  const fs::path half = tmp_.path() / "half";
  fs::create_directories(half);
  std::ifstream rows(route_->odometry_csv);
  std::ofstream half_csv(tmp_.str("half.csv"));
  std::string line;
  std::getline(rows, line);
  half_csv << line << "\n";
  for (int i = 0; i < 40 && std::getline(rows, line); ++i) half_csv << line << "\n";
  half_csv.close();
  for (int i = 0; i < 40; ++i) {
    const std::string name =
        "frame_000" + std::string(i < 10 ? "0" : "") + std::to_string(i) + ".png";
    fs::copy_file(fs::path(route_->image_dir) / name, half / name);
  }
  in.image_folders = {half.string()};
  in.odometry_csv = tmp_.str("half.csv");
  EXPECT_ERROR_MENTIONING(InputError, run_sequence(config_, in, o),
                          {"40 frames", "already holds 80"});
}

TEST_F(MapStoreTest, MissingFileAndNotAStoreAreNamed) {
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::open(tmp_.str("none.db"), false),
                          {"none.db", "no such map store"});
  std::ofstream(tmp_.str("text.db")) << "this is not a database, just some text\n"
                                     << std::string(200, 'x');
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::open(tmp_.str("text.db"), false),
                          {"text.db", "not a ratslam map store"});
  {
    SqliteDatabase other(tmp_.str("other.db"), SqliteDatabase::Mode::kCreate);
    other.exec("CREATE TABLE t(x INTEGER); INSERT INTO t VALUES(1);");
  }
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::open(tmp_.str("other.db"), true),
                          {"other.db", "not a ratslam map store", "application_id is 0"});
}

TEST_F(MapStoreTest, NewerFormatVersionIsRefused) {
  const std::string path = mapped_store();
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    db.exec("PRAGMA user_version = " + std::to_string(store::kMapStoreFormatVersion + 1));
  }
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::open(path, false),
                          {path, "format version 5", "newer", "up to version 4"});
}

// A damaged store: SQLite reports it on open (integrity check) or while reading it; either way
// the error must be a MapStoreError naming the file and saying the store is damaged.
void expect_damaged(const std::string& path) {
  try {
    const MapStore store = MapStore::open(path, false);
    RatSlamSystem system(store.config());
    store.restore(system);
    store.load_frames();
    ADD_FAILURE() << "a damaged store opened and loaded";
  } catch (const MapStoreError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_TRUE(msg.find("integrity check") != std::string::npos ||
                msg.find("damaged") != std::string::npos ||
                msg.find("not a ratslam map store") != std::string::npos)
        << msg;
  }
}

TEST_F(MapStoreTest, TruncatedStoreIsAClearError) {
  const std::string path = mapped_store();
  const auto size = fs::file_size(path);
  ASSERT_GT(size, 16u * 4096u);
  for (double fraction : {0.9, 0.5, 0.1}) {
    const std::string cut = tmp_.str("cut_" + std::to_string(fraction) + ".db");
    fs::copy_file(path, cut);
    fs::resize_file(cut, static_cast<std::uintmax_t>(size * fraction));
    SCOPED_TRACE(cut);
    expect_damaged(cut);
  }
  const std::string tiny = tmp_.str("tiny.db");
  fs::copy_file(path, tiny);
  fs::resize_file(tiny, 50);  // not even a whole SQLite header
  expect_damaged(tiny);
}

TEST_F(MapStoreTest, CorruptedPagesAreAClearErrorOrUnused) {
  const std::string path = mapped_store();
  const MapStore original = MapStore::open(path, false);
  const std::optional<SystemState> expected = original.load_state();
  const auto size = fs::file_size(path);
  const std::uintmax_t pages = size / 4096;
  std::mt19937 rng(11);
  int detected = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const std::string bad = tmp_.str("bad_" + std::to_string(trial) + ".db");
    fs::copy_file(path, bad);
    // Garbage over three whole pages after the header page: a b-tree or overflow page is
    // reported by the integrity check or a row's checksum; a page on the free list (the store's
    // earlier saves) holds nothing.
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    const std::uintmax_t first = 1 + rng() % (pages - 4);
    f.seekp(static_cast<std::streamoff>(first * 4096));
    for (int i = 0; i < 3 * 4096; ++i) f.put(static_cast<char>(rng()));
    f.close();
    SCOPED_TRACE(bad + ", pages " + std::to_string(first) + "..." + std::to_string(first + 2));
    try {
      const MapStore store = MapStore::open(bad, false);
      const std::optional<SystemState> got = store.load_state();
      ASSERT_TRUE(got);
      test::expect_same_states(*got, *expected);  // only unused pages were hit
      EXPECT_EQ(store.load_frames().size(), 80u);
    } catch (const MapStoreError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(bad), std::string::npos) << msg;
      EXPECT_TRUE(msg.find("integrity check") != std::string::npos ||
                  msg.find("damaged") != std::string::npos)
          << msg;
      ++detected;
    }
  }
  EXPECT_GE(detected, 3);  // the test must actually have damaged live pages
}

TEST_F(MapStoreTest, MapObjectsAreLoadedWithEveryFieldAndChecked) {
  // The raw front end places no objects: the rows are written as the semantic front end's
  // save writes them, checksum included.
  const std::string path = mapped_store();
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    insert_object(db, 0, 3, "person", 0.75, 12, 0.25, 1, 4.5, 0.6);
    insert_object(db, 1, 5, "bench", 0.5, 30, -1.0, 0, 0.0, 0.0);
  }
  const MapStore store = MapStore::open(path, false);
  const std::optional<SystemState> state = store.load_state();
  ASSERT_EQ(state->map.objects.size(), 2u);
  const MapObject& o = state->map.objects[0];
  EXPECT_EQ(o.experience_id, 3);
  EXPECT_EQ(o.label, "person");
  EXPECT_EQ(o.score, 0.75);
  EXPECT_EQ(o.frame, 12u);
  EXPECT_EQ(o.bearing_rad, 0.25);
  EXPECT_TRUE(o.has_range);
  EXPECT_EQ(o.range_m, 4.5);
  EXPECT_EQ(o.extent_m, 0.6);
  EXPECT_FALSE(state->map.objects[1].has_range);
  RatSlamSystem system(store.config());
  store.restore(system);
  ASSERT_EQ(system.experience_map().objects().size(), 2u);
  // Placed from its experience's saved pose.
  const MapObjectPlacement p = system.experience_map().place(system.experience_map().objects()[0]);
  const Experience& e = state->map.experiences[3];
  EXPECT_DOUBLE_EQ(p.x, e.x + 4.5 * std::cos(wrap_pi(e.th + 0.25)));

  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    insert_object(db, 2, 9999, "ghost", 0.5, 30, 0.0, 0, 0.0, 0.0);
  }
  const MapStore bad = MapStore::open(path, false);
  RatSlamSystem fresh(bad.config());
  EXPECT_ERROR_MENTIONING(MapStoreError, bad.restore(fresh), {path, "ghost", "9999"});
}

TEST_F(MapStoreTest, RowsThatDisagreeAreRejectedOnLoad) {
  const std::string path = mapped_store();
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    db.exec("DELETE FROM view_cells WHERE id = (SELECT MAX(id) FROM view_cells)");
  }
  const MapStore store = MapStore::open(path, false);
  RatSlamSystem system(store.config());
  EXPECT_ERROR_MENTIONING(MapStoreError, store.restore(system),
                          {path, "does not fit", "pose-cell records"});
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    db.exec("DELETE FROM frames WHERE frame = 3");
  }
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::open(path, false),
                          {path, "frames", "79 frames", "after 80"});
  {
    SqliteDatabase db(path, SqliteDatabase::Mode::kReadWrite);
    // With a matching checksum, so the configuration's own check is what rejects it.
    SqliteStatement update =
        db.prepare("UPDATE meta SET value = ?, checksum = ? WHERE key = 'config'");
    update.bind(1, std::string("nonsense_key=1"))
        .bind(2, store::RowChecksum("meta")
                     .add(std::string("config"))
                     .add(std::string("nonsense_key=1"))
                     .value())
        .run();
  }
  EXPECT_ERROR_MENTIONING(MapStoreError, MapStore::open(path, false),
                          {path, "stored configuration", "nonsense_key"});
}

}  // namespace
}  // namespace ratslam
