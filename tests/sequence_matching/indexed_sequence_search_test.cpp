// Indexed sequence search (`[sequence] search = indexed`): the planted route of
// sequence_view_cells_test found through the index, the same decisions as the exhaustive search
// when the windows cover every end, an exact resume, localisation, the uniqueness rule on a
// hand-made case, the index vectors' z-scores by hand, retrieval, one pair's distance equal to
// the column store's, and the keys' validation.
#include "sequence_matching/indexed_sequence_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/parameter_check.hpp"
#include "config/ini_config.hpp"
#include "registry/frontend_registry.hpp"
#include "sequence_matching/block_look_frame.hpp"
#include "sequence_matching/descriptor_distance.hpp"
#include "sequence_matching/distance_column_store.hpp"
#include "sequence_matching/sequence_view_cells.hpp"
#include "sequence_matching/vulkan_decisions.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam::sequence_matching {
namespace {

constexpr int kPlaces = test::kTwoLapPlaces;

// The route of sequence_view_cells_test.cpp: single frames repeat all along it, runs of several
// places are unique; a lap adds a little noise.
std::vector<cv::Mat> two_laps() { return test::two_lap_frames(); }

SystemConfig route_config(const std::string& search) {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 0;
  c.view.vt_step_match = 1;
  c.view.vt_match_threshold = 0.05;
  c.sequence.length = 14;
  c.sequence.enhancement_radius = 5;
  c.sequence.uniqueness_radius = 5;
  c.sequence.exclude_recent = 30;
  c.sequence.uniqueness_threshold = 1.05;
  c.sequence.search = search;
  c.sequence.index_candidates = 10;
  c.sequence.index_window = 6;
  c.sequence.index_cell = 2;  // 8 x 4 cells of the 16 x 8 templates
  return c;
}

std::unique_ptr<SequenceViewCells> make_cells(const SystemConfig& c,
                                              std::shared_ptr<engine::ComputeBackend> backend) {
  return std::make_unique<SequenceViewCells>(std::make_unique<TemplateViewCells>(c.view, backend),
                                             make_frame_descriptor_encoder("raw", c), c.sequence,
                                             backend);
}

std::unique_ptr<SequenceViewCells> make_cells(const SystemConfig& c) {
  return make_cells(c, engine::create_backend(engine::BackendKind::kCpu));
}

TEST(IndexedSequenceSearch, FindsThePlantedRouteWithTenCandidates) {
  const SystemConfig c = route_config("indexed");
  const std::vector<cv::Mat> frames = two_laps();
  auto cells = make_cells(c);
  int correct = 0, wrong = 0;
  for (int f = 0; f < static_cast<int>(frames.size()); ++f) {
    const ViewMatch m = cells->process(frames[f], ChannelOrder::kBGR);
    if (f < kPlaces) {
      EXPECT_EQ(m.frame, -1) << "frame " << f;
      continue;
    }
    if (m.frame >= 0) (m.frame == f - kPlaces ? correct : wrong)++;
  }
  // As the exhaustive search: every second-lap frame whose sequence lies in the second lap.
  EXPECT_GE(correct, kPlaces - (c.sequence.length - 1));
  EXPECT_EQ(wrong, 0);
}

TEST(IndexedSequenceSearch, WindowsCoveringEveryEndDecideAsTheExhaustiveSearch) {
  SystemConfig indexed = route_config("indexed");
  indexed.sequence.index_candidates = 10000;  // every end retrieved ...
  indexed.sequence.index_window = 0;          // ... each its own window
  const std::vector<cv::Mat> frames = two_laps();
  auto a = make_cells(route_config("exhaustive"));
  auto b = make_cells(indexed);
  int searched = 0, recognised = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const ViewMatch ma = a->process(frames[f], ChannelOrder::kBGR);
    const ViewMatch mb = b->process(frames[f], ChannelOrder::kBGR);
    const SequenceDecision& da = a->last_decision();
    const SequenceDecision& db = b->last_decision();
    ASSERT_EQ(da.searched, db.searched) << "frame " << f;
    ASSERT_EQ(da.end, db.end) << "frame " << f;
    // cpu enhancement within 1e-6 of the reference's, which the indexed search computes.
    EXPECT_NEAR(da.score, db.score, 14 * 1e-6) << "frame " << f;
    EXPECT_EQ(da.has_second, db.has_second) << "frame " << f;
    EXPECT_NEAR(da.uniqueness, db.uniqueness, 2e-6) << "frame " << f;
    EXPECT_EQ(ma.frame, mb.frame) << "frame " << f;
    EXPECT_EQ(ma.id, mb.id) << "frame " << f;
    EXPECT_FLOAT_EQ(ma.error, mb.error) << "frame " << f;
    searched += da.searched;
    recognised += ma.frame >= 0;
  }
  EXPECT_GT(searched, 200);
  EXPECT_GT(recognised, 100);
}

TEST(IndexedSequenceSearch, ResumedStateDecidesExactlyAsAnUninterruptedRun) {
  const SystemConfig c = route_config("indexed");
  const std::vector<cv::Mat> frames = two_laps();
  auto whole = make_cells(c);
  std::vector<ViewMatch> expected;
  std::vector<SequenceDecision> decisions;
  for (const cv::Mat& f : frames) {
    expected.push_back(whole->process(f, ChannelOrder::kBGR));
    decisions.push_back(whole->last_decision());
  }
  for (const std::size_t stop : {std::size_t{kPlaces + 20}, std::size_t{40}}) {
    auto first = make_cells(c);
    for (std::size_t f = 0; f < stop; ++f) first->process(frames[f], ChannelOrder::kBGR);
    auto resumed = make_cells(c);
    resumed->restore(first->state());  // the index is rebuilt from the stored descriptors
    int recognised = 0;
    for (std::size_t f = stop; f < frames.size(); ++f) {
      const ViewMatch m = resumed->process(frames[f], ChannelOrder::kBGR);
      ASSERT_EQ(m.id, expected[f].id) << "frame " << f;
      ASSERT_EQ(m.frame, expected[f].frame) << "frame " << f;
      ASSERT_EQ(m.error, expected[f].error) << "frame " << f;
      // The same search, not only the same outcome: the same best end, score and uniqueness.
      ASSERT_EQ(resumed->last_decision().end, decisions[f].end) << "frame " << f;
      ASSERT_EQ(resumed->last_decision().score, decisions[f].score) << "frame " << f;
      ASSERT_EQ(resumed->last_decision().uniqueness, decisions[f].uniqueness) << "frame " << f;
      recognised += m.frame >= 0;
    }
    EXPECT_GT(recognised, 80) << "stopped at " << stop;
  }
}

// On vulkan the windows are searched on the device (window_sequence_search.hpp: the SADs, their
// enhancement in float, the lines and the best and second end there; the windows up, 20 bytes
// back): the decisions are the cpu backend's (the host's double enhancement), the scores within
// L * 1e-4, the match error exact (the same SAD, converted on the host); a state restored on
// vulkan decides exactly as the uninterrupted vulkan run; and a searched frame reads back only
// the window result and the front end's best (16 bytes), never a distance.
TEST(IndexedSequenceSearch, OnVulkanTheWindowsAreSearchedOnTheDeviceAsOnCpu) {
  RATSLAM_SEQUENCE_VULKAN_OR_SKIP(vulkan);
  const SystemConfig c = route_config("indexed");
  const std::vector<cv::Mat> frames = two_laps();
  auto want = make_cells(c);
  auto got = make_cells(c, vulkan);
  std::vector<ViewMatch> matches;
  std::vector<SequenceDecision> decisions;
  int recognised = 0, searched = 0;
  std::uint64_t most_read = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const ViewMatch w = want->process(frames[f], ChannelOrder::kBGR);
    const std::uint64_t before = vulkan->transfers().device_to_host_bytes;
    const ViewMatch g = got->process(frames[f], ChannelOrder::kBGR);
    const SequenceDecision &dw = want->last_decision(), &dg = got->last_decision();
    ASSERT_EQ(dg.searched, dw.searched) << "frame " << f;
    if (dg.searched)
      most_read = std::max(most_read, vulkan->transfers().device_to_host_bytes - before);
    ASSERT_EQ(dg.end, dw.end) << "frame " << f;
    test::expect_decided_alike(dw, dg, c.sequence.length, static_cast<int>(f));
    test::expect_matched_alike(w, g, static_cast<int>(f));
    EXPECT_EQ(g.error, w.error) << "frame " << f;  // the same SAD, converted on the host
    matches.push_back(g);
    decisions.push_back(dg);
    recognised += g.frame >= 0;
    searched += dg.searched;
  }
  EXPECT_GT(recognised, 100);
  EXPECT_GT(searched, 200);
  EXPECT_LE(most_read, 20u + 16u);
  const std::size_t stop = kPlaces + 20;
  auto first = make_cells(c, vulkan);
  for (std::size_t f = 0; f < stop; ++f) first->process(frames[f], ChannelOrder::kBGR);
  auto resumed = make_cells(c, vulkan);
  resumed->restore(first->state());
  for (std::size_t f = stop; f < frames.size(); ++f) {
    const ViewMatch m = resumed->process(frames[f], ChannelOrder::kBGR);
    ASSERT_EQ(m.id, matches[f].id) << "frame " << f;
    ASSERT_EQ(m.frame, matches[f].frame) << "frame " << f;
    ASSERT_EQ(resumed->last_decision().end, decisions[f].end) << "frame " << f;
    ASSERT_EQ(resumed->last_decision().score, decisions[f].score) << "frame " << f;
  }
}

// Two laps as two traversals: the indexed search too waits for L frames of the new traversal,
// and a state saved inside that stretch resumes exactly.
TEST(IndexedSequenceSearch, BeginsTraversalsAndResumesInsideTheBlindStretch) {
  const SystemConfig c = route_config("indexed");
  const std::vector<cv::Mat> frames = two_laps();
  auto whole = make_cells(c);
  std::vector<ViewMatch> expected;
  std::vector<SequenceDecision> decisions;
  int correct = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (f == kPlaces) whole->begin_traversal();
    expected.push_back(whole->process(frames[f], ChannelOrder::kBGR));
    decisions.push_back(whole->last_decision());
    if (f >= kPlaces) {
      const bool blind = f < static_cast<std::size_t>(kPlaces + c.sequence.length - 1);
      EXPECT_EQ(decisions.back().searched, !blind) << "frame " << f;
      correct +=
          expected.back().sequence && expected.back().frame == static_cast<long long>(f) - kPlaces;
    }
  }
  EXPECT_GT(correct, 80);
  auto first = make_cells(c);
  const std::size_t stop = kPlaces + 5;
  for (std::size_t f = 0; f < stop; ++f) {
    if (f == kPlaces) first->begin_traversal();
    first->process(frames[f], ChannelOrder::kBGR);
  }
  auto resumed = make_cells(c);
  resumed->restore(first->state());
  for (std::size_t f = stop; f < frames.size(); ++f) {
    const ViewMatch m = resumed->process(frames[f], ChannelOrder::kBGR);
    ASSERT_EQ(resumed->last_decision().searched, decisions[f].searched) << "frame " << f;
    ASSERT_EQ(m.id, expected[f].id) << "frame " << f;
    ASSERT_EQ(m.frame, expected[f].frame) << "frame " << f;
    ASSERT_EQ(resumed->last_decision().score, decisions[f].score) << "frame " << f;
  }
}

TEST(IndexedSequenceSearch, LocalisesASecondSessionWithoutLearning) {
  const SystemConfig c = route_config("indexed");
  const std::vector<cv::Mat> frames = two_laps();
  auto cells = make_cells(c);
  for (int f = 0; f < kPlaces; ++f) cells->process(frames[f], ChannelOrder::kBGR);
  int correct = 0, wrong = 0;
  for (int f = kPlaces; f < 2 * kPlaces; ++f) {
    const ViewMatch m = cells->recognise(frames[f], ChannelOrder::kBGR);
    if (m.frame >= 0) (m.frame == f - kPlaces ? correct : wrong)++;
  }
  EXPECT_EQ(cells->frames(), static_cast<std::size_t>(kPlaces));
  EXPECT_GE(correct, kPlaces - 13);  // the first L - 1 queries have no sequence yet
  EXPECT_EQ(wrong, 0);
}

TEST(IndexedSequenceSearch, FusedFrontEndIsRefused) {
  SystemConfig c = route_config("indexed");
  std::shared_ptr<engine::ComputeBackend> backend =
      engine::create_backend(engine::BackendKind::kCpu);
  EXPECT_THROW(SequenceViewCells(std::make_unique<TemplateViewCells>(c.view, backend),
                                 make_frame_descriptor_encoder("raw+gist", c), c.sequence, backend),
               std::invalid_argument);
}

// The uniqueness rule: the second score is the lowest among every scored end (all candidates'
// windows) farther than the radius from the best, wherever in the list it is.
TEST(IndexedSequenceSearch, SecondScoreIsTheBestOutsideTheRadiusOverEveryWindow) {
  // Window one: ends 10..14, best at 12; window two: ends 40..42, its best 41 (-3); ends 14 and
  // 16 lie within radius 4 of 12 and do not count, however low.
  const std::vector<std::pair<std::size_t, float>> scores = {
      {10, -1.0f}, {11, -4.0f}, {12, -6.0f}, {13, -5.5f}, {14, -5.0f},
      {16, -5.9f}, {40, -2.0f}, {41, -3.0f}, {42, -2.5f}, {50, engine::SequenceResult::kNoScore}};
  const engine::SequenceResult r = best_and_second(scores, 4);
  EXPECT_EQ(r.end, 12);
  EXPECT_FLOAT_EQ(r.score, -6.0f);
  EXPECT_EQ(r.second_end, 41);
  EXPECT_FLOAT_EQ(r.second_score, -3.0f);
  // Radius 3: end 16 (-5.9) is now outside and the runner-up.
  EXPECT_EQ(best_and_second(scores, 3).second_end, 16);
  // Every end within the radius: no second candidate (sequence_uniqueness.hpp: no match).
  const engine::SequenceResult alone = best_and_second({{5, -2.0f}, {6, -1.0f}}, 4);
  EXPECT_EQ(alone.end, 5);
  EXPECT_EQ(alone.second_end, -1);
  EXPECT_EQ(best_and_second({}, 4).end, -1);
}

// Cell averages z-scored against the newest M frames (the frame itself included), by hand.
TEST(IndexVectorMaker, ZScoresEachCellAgainstTheNewestFrames) {
  DescriptorLayout layout;
  layout.sad_shape = {4, 2, 0, 1, false};  // 4 x 2 pixels, cell 2: two cells
  IndexVectorParams p;
  p.cell = 2;
  p.zscore_frames = 2;
  IndexVectorMaker maker(layout, p);
  ASSERT_EQ(maker.dimension(), 2u);
  auto frame = [](int left, int right) {
    FrameDescriptor d;
    d.bytes = {static_cast<std::uint8_t>(left),  static_cast<std::uint8_t>(left),
               static_cast<std::uint8_t>(right), static_cast<std::uint8_t>(right),
               static_cast<std::uint8_t>(left),  static_cast<std::uint8_t>(left),
               static_cast<std::uint8_t>(right), static_cast<std::uint8_t>(right)};
    return d;
  };
  // First frame: its own mean, no spread: 0.
  std::vector<float> v = maker.next(frame(51, 102));
  EXPECT_FLOAT_EQ(v[0], 0.0f);
  EXPECT_FLOAT_EQ(v[1], 0.0f);
  // Second: cells 0.2 and 0.4 -> 0.6 and 0.4 (/255): means 0.4, 0.4, spreads 0.2, 0: z = 1 and
  // 0 (the spread floored at kMinStd, the difference 0).
  v = maker.next(frame(153, 102));
  EXPECT_NEAR(v[0], 1.0f, 1e-5);
  EXPECT_NEAR(v[1], 0.0f, 1e-5);
  // Third: only the newest two count (0.6, 0.2): mean 0.4, spread 0.2: z = -1; the second cell
  // (0.4, 0.8): mean 0.6, spread 0.2: z = 1.
  v = maker.next(frame(51, 204));
  EXPECT_NEAR(v[0], -1.0f, 1e-5);
  EXPECT_NEAR(v[1], 1.0f, 1e-5);
  // Unit norm: (-1, 1) / sqrt 2 on the same frames.
  p.unit = true;
  IndexVectorMaker unit(layout, p);
  unit.next(frame(51, 102));
  unit.next(frame(153, 102));
  v = unit.next(frame(51, 204));
  EXPECT_NEAR(v[0], -1.0f / std::sqrt(2.0f), 1e-5);
  EXPECT_NEAR(v[1], 1.0f / std::sqrt(2.0f), 1e-5);
  EXPECT_NEAR(index_vector_cosine_distance(v.data(), v.data(), 2), 0.0f, 1e-6);
  const float zero[2] = {0.0f, 0.0f};
  EXPECT_FLOAT_EQ(index_vector_cosine_distance(v.data(), zero, 2), 1.0f);
}

TEST(SequenceIndex, RetrievesTheEndWhoseLastFramesAreNearest) {
  SequenceIndex index(2, 3);  // 2 values per frame, 3 frames per item
  const float s = 1.0f / std::sqrt(2.0f);
  // Unit vectors at angles 0, 45, 90, 135, 180, 225 degrees; end 4 is frames (4, 3, 2).
  const std::vector<std::vector<float>> frames = {{1, 0},  {s, s},  {0, 1},
                                                  {-s, s}, {-1, 0}, {-s, -s}};
  for (const auto& f : frames) index.add_frame(f);
  index.make_retrievable(6);
  EXPECT_EQ(index.retrievable(), 6u);
  EXPECT_TRUE(index.nearest(1, 8).empty());  // no query frames yet
  for (const int q : {2, 3, 4}) index.push_query(frames[static_cast<std::size_t>(q)]);
  const std::vector<std::size_t> found = index.nearest(3, 8);
  ASSERT_EQ(found.size(), 3u);
  // Distances sum 1 - cos over the three frames: end 4: 0; ends 3 and 5: 3 (1 - cos 45) each.
  EXPECT_EQ(found[0], 4u);
  EXPECT_EQ(index.nearest(10, 16).size(), 6u);  // every end
}

// A graph saved after 2,000 ends and loaded into an index holding the same frames grows, over
// 1,000 more, into exactly the graph an uninterrupted index has (hnswlib's files equal byte for
// byte), because the level generator's state comes with it; loaded without that state, the new
// ends get other levels and the graph differs. A load that cannot fit leaves the index empty.
TEST(SequenceIndex, ASavedGraphLoadsAndGrowsAsTheUninterruptedOne) {
  test::TempDir dir("ratslam_sequence_index");
  std::mt19937 rng(31);
  std::normal_distribution<float> value(0.0f, 1.0f);
  std::vector<std::vector<float>> frames(3000, std::vector<float>(8));
  for (auto& f : frames) {
    float norm = 0.0f;
    for (float& v : f) {
      v = value(rng);
      norm += v * v;
    }
    for (float& v : f) v /= std::sqrt(norm);
  }
  const auto fill = [&](SequenceIndex& index, std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) index.add_frame(frames[i]);
  };
  const auto file_bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  SequenceIndex uninterrupted(8, 3);
  fill(uninterrupted, 0, 2000);
  uninterrupted.make_retrievable(2000);
  const SequenceIndex::GraphState state = uninterrupted.save_graph(dir.str("at2000"));
  EXPECT_EQ(state.retrievable, 2000u);
  EXPECT_GE(state.capacity, 2000u);

  SequenceIndex loaded(8, 3), no_generator(8, 3);
  fill(loaded, 0, 2000);
  fill(no_generator, 0, 2000);
  loaded.load_graph(dir.str("at2000"), state);
  EXPECT_EQ(loaded.retrievable(), 2000u);
  SequenceIndex::GraphState fresh = state;
  {
    std::ostringstream seeded;  // the generator as a new graph has it (hnswlib's seed 100)
    seeded << std::default_random_engine(100);
    fresh.level_generator = seeded.str();
  }
  no_generator.load_graph(dir.str("at2000"), fresh);

  for (SequenceIndex* index : {&uninterrupted, &loaded, &no_generator}) {
    fill(*index, 2000, 3000);
    index->make_retrievable(3000);
  }
  uninterrupted.save_graph(dir.str("a"));
  loaded.save_graph(dir.str("b"));
  no_generator.save_graph(dir.str("c"));
  EXPECT_EQ(file_bytes(dir.str("a")), file_bytes(dir.str("b")));
  EXPECT_NE(file_bytes(dir.str("a")), file_bytes(dir.str("c")));
  for (std::size_t q = 0; q < 40; ++q) {
    for (SequenceIndex* index : {&uninterrupted, &loaded}) {
      index->clear_queries();
      for (std::size_t f = 0; f < 3; ++f) index->push_query(frames[(q * 71 + f) % 3000]);
    }
    EXPECT_EQ(uninterrupted.nearest(20, 64), loaded.nearest(20, 64)) << "query " << q;
  }

  // Loads that cannot fit: the index is left with nothing retrievable, and builds as before.
  SequenceIndex few(8, 3);
  fill(few, 0, 1000);
  EXPECT_THROW(few.load_graph(dir.str("at2000"), state), std::invalid_argument);  // 2,000 ends
  SequenceIndex bad(8, 3);
  fill(bad, 0, 2000);
  {
    std::string bytes = file_bytes(dir.str("at2000"));
    bytes.resize(bytes.size() / 2);
    std::ofstream(dir.str("cut"), std::ios::binary) << bytes;
  }
  EXPECT_THROW(bad.load_graph(dir.str("cut"), state), std::runtime_error);
  EXPECT_THROW(bad.load_graph(dir.str("missing"), state), std::runtime_error);
  SequenceIndex::GraphState garbled = state;
  garbled.level_generator = "not a state";
  EXPECT_THROW(bad.load_graph(dir.str("at2000"), garbled), std::invalid_argument);
  EXPECT_EQ(bad.retrievable(), 0u);
  bad.make_retrievable(2000);
  bad.save_graph(dir.str("d"));
  EXPECT_EQ(file_bytes(dir.str("d")), file_bytes(dir.str("at2000")));
  EXPECT_THROW(loaded.load_graph(dir.str("at2000"), state), std::invalid_argument);  // not empty
  EXPECT_THROW(SequenceIndex(8, 3).save_graph(dir.str("e")), std::logic_error);
}

TEST(DescriptorDistance, EqualsTheColumnStoresDistance) {
  std::shared_ptr<engine::ComputeBackend> backend =
      engine::create_backend(engine::BackendKind::kCpu);
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> pixel(0, 255);
  for (const bool panoramic : {false, true}) {
    DescriptorLayout layout;
    layout.sad_shape = {12, 5, 3, 2, panoramic};
    DistanceColumnStore store(layout, backend);
    std::vector<FrameDescriptor> stored(7);
    for (FrameDescriptor& d : stored) {
      d.bytes.resize(layout.size());
      for (auto& b : d.bytes) b = static_cast<std::uint8_t>(pixel(rng));
      store.append(d);
    }
    FrameDescriptor query = stored[2];
    query.bytes[0] = static_cast<std::uint8_t>(255 - query.bytes[0]);
    std::vector<float> column(stored.size());
    store.column(query, column.data());
    for (std::size_t i = 0; i < stored.size(); ++i)
      EXPECT_EQ(descriptor_distance(layout, query.bytes.data(), stored[i].bytes.data()), column[i])
          << "panoramic " << panoramic << " entry " << i;
    // A stretch, as the indexed search asks for it: the column's values.
    const engine::StoreRange ranges[2] = {{2, 3}, {6, 1}};
    std::vector<float> stretch(4);
    store.distances(query.bytes.data(), ranges, 2, stretch.data());
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(stretch[i], column[2 + i]) << i;
    EXPECT_EQ(stretch[3], column[6]);
    const engine::StoreRange beyond{5, 4};
    EXPECT_THROW(store.distances(query.bytes.data(), &beyond, 1, stretch.data()),
                 std::out_of_range);
  }
  {  // floats: read back and compared on the host, the same values as the column's
    DescriptorLayout floats;
    floats.bytes = false;
    floats.dimension = 3;
    DistanceColumnStore store(floats, backend);
    std::vector<FrameDescriptor> stored(5);
    for (std::size_t k = 0; k < stored.size(); ++k) {
      stored[k].values = {static_cast<float>(k), 1.0f, -2.0f * static_cast<float>(k)};
      store.append(stored[k]);
    }
    const FrameDescriptor& query = stored[1];
    std::vector<float> column(stored.size()), stretch(3);
    store.column(query, column.data());
    const engine::StoreRange range{1, 3};
    store.distances(reinterpret_cast<const std::uint8_t*>(query.values.data()), &range, 1,
                    stretch.data());
    EXPECT_EQ(stretch[0], 0.0f);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(stretch[i], column[1 + i], 1e-5f) << i;
  }
  // Float vectors: the L2 distance (3-4-5).
  DescriptorLayout floats;
  floats.bytes = false;
  floats.dimension = 2;
  const float a[2] = {1.0f, 2.0f}, b[2] = {4.0f, 6.0f};
  EXPECT_FLOAT_EQ(descriptor_distance(floats, a, b), 5.0f);
}

TEST(SequenceParams, IndexedKeysAreValidated) {
  SequenceParams p;
  p.length = 10;
  p.exclude_recent = 10;
  EXPECT_FALSE(p.indexed());  // exhaustive is the default
  p.search = "fast";
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); }, {"sequence.search", "fast"});
  p.search = "indexed";
  p.index_candidates = 0;
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.index_candidates", "0"});
  p.index_candidates = 5;
  p.index_frames = 11;
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.index_frames", "11"});
  p.index_frames = 0;
  p.index_cell = 0;
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.index_cell", "0"});
  p.index_cell = 4;
  p.index_window = -1;
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.index_window", "-1"});
  p.index_window = 3;
  p.index_zscore_frames = -2;
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.index_zscore_frames", "-2"});
  p.index_zscore_frames = 50;
  p.index_localise_scan = "all";
  test::expect_error_mentioning<ParameterError>([&] { p.validate(); },
                                                {"sequence.index_localise_scan", "all"});
  p.index_localise_scan = "every";
  EXPECT_NO_THROW(p.validate());
  EXPECT_TRUE(p.indexed());
  EXPECT_EQ(p.frames_per_index_vector(), 10);
  // From an INI file: the keys are read, and a bad value names its key.
  const SystemConfig c = parse_ini_config(
      "[sequence]\nsearch=indexed\nindex_candidates=7\nindex_window=3\nindex_zscore_frames=9\n"
      "index_localise_scan=every\n",
      "test.ini", preset_config("gardens_point"));
  EXPECT_EQ(c.sequence.index_localise_scan, "every");
  EXPECT_EQ(preset_config("gardens_point").sequence.index_localise_scan, "candidates");
  EXPECT_TRUE(c.sequence.indexed());
  EXPECT_EQ(c.sequence.index_candidates, 7);
  EXPECT_EQ(c.sequence.index_window, 3);
  EXPECT_EQ(c.sequence.index_zscore_frames, 9);
  test::expect_error_mentioning<ConfigError>(
      [] {
        parse_ini_config("[sequence]\nsearch=sometimes\n", "test.ini",
                         preset_config("gardens_point"));
      },
      {"sequence.search", "sometimes"});
}

}  // namespace
}  // namespace ratslam::sequence_matching
