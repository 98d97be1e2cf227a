// Issue 21: a revisit recognised by its sequence must land on the first traversal's
// experiences. A generated two-lap route whose single frames are ambiguous (a random walk over a
// few looks) but whose sequences are not, driven with drifting odometry on the second lap (scale
// and heading bias, as visual odometry drifts), through the raw front end with sequence view
// cells and the whole RatSlamSystem. Scored per frame with the eval's map-level rule
// (eval/map_localisation.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "config/system_config.hpp"
#include "eval/ground_truth.hpp"
#include "eval/map_localisation.hpp"
#include "pipeline/view_cells_factory.hpp"
#include "sequence_matching/block_look_frame.hpp"
#include "slam/system.hpp"
#include "store/map_store.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

constexpr int kPlaces = 150;  // places per lap, one metre apart on a circle
constexpr int kLooks = 12;    // distinct looks: every place has ~12 exact twins on the lap

SystemConfig route_config(const char* anchor, double vt_match_threshold) {
  SystemConfig c;
  c.view.template_x_size = 16;
  c.view.template_y_size = 8;
  c.view.vt_shift_match = 0;
  c.view.vt_step_match = 1;
  c.view.vt_match_threshold = vt_match_threshold;
  c.pose_cells.exp_anchor = anchor;
  c.sequence.length = 10;
  c.sequence.enhancement_radius = 5;
  c.sequence.uniqueness_radius = 5;
  c.sequence.exclude_recent = 30;
  c.sequence.uniqueness_threshold = 1.0;
  c.sequence.single_frame_loops = false;  // lap 1 makes no loop of its own from one frame
  return c;
}

struct RouteRun {
  eval::MapLocalisationScores scores;
  std::size_t view_cells = 0;
  std::size_t sequence_matches = 0;  // second-lap frames the sequence recognised
};

struct RouteFrame {
  cv::Mat image;
  Motion motion;
};

// Two laps; the second one's odometry reads 25 % long and turns 0.01 rad per frame too far.
std::vector<RouteFrame> route_frames() {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, kLooks - 1);
  std::vector<int> looks(kPlaces);
  for (int& l : looks) l = pick(rng);
  const double turn = 2.0 * 3.14159265358979 / kPlaces;  // one lap is one circle
  std::vector<RouteFrame> frames;
  for (int lap = 0; lap < 2; ++lap)
    for (int p = 0; p < kPlaces; ++p) {
      Motion m;
      m.dt = lap == 0 && p == 0 ? 0.0 : 1.0;
      m.vtrans = lap == 0 ? 1.0 : 1.25;
      m.vrot = lap == 0 ? turn : turn + 0.01;
      frames.push_back({test::block_look_frame(looks[p], lap, p), m});
    }
  return frames;
}

std::unique_ptr<RatSlamSystem> make_system(const SystemConfig& config) {
  auto backend =
      std::shared_ptr<engine::ComputeBackend>(engine::create_backend(engine::BackendKind::kCpu));
  return std::make_unique<RatSlamSystem>(config, make_view_cells("raw", config, backend), backend);
}

RouteRun run_route(const SystemConfig& config) {
  const std::unique_ptr<RatSlamSystem> owned = make_system(config);
  RatSlamSystem& system = *owned;
  std::vector<int> experience_of_frame;
  std::vector<std::size_t> segments;
  std::vector<long long> places;
  RouteRun run;
  const std::vector<RouteFrame> frames = route_frames();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const FrameResult r = system.step(frames[f].image, ChannelOrder::kBGR, frames[f].motion);
    const std::size_t lap = f / kPlaces;
    if (lap == 1 && r.view.sequence) ++run.sequence_matches;
    experience_of_frame.push_back(r.experience_id);
    segments.push_back(lap);
    places.push_back(static_cast<long long>(f % kPlaces));
  }
  const eval::LoopGroundTruth truth = eval::LoopGroundTruth::traversals(segments, places, 2);
  run.scores = eval::score_map_localisation(experience_of_frame, truth);
  run.view_cells = system.view_cells().size();
  std::size_t stale = 0;
  for (int f = 0; f < kPlaces; ++f) stale += f - run.scores.maker[f] > 3;
  std::printf(
      "%s: lap 1 frames on an experience made > 3 frames before: %zu; localised %.3f "
      "wrong %.3f new %.3f, %zu sequence matches, %zu view cells, %zu experiences\n",
      config.pose_cells.exp_anchor.c_str(), stale, run.scores.localised_fraction(),
      run.scores.wrong_fraction(), run.scores.new_fraction(), run.sequence_matches, run.view_cells,
      system.experience_map().experiences().size());
  return run;
}

TEST(MapRevisit, SequenceAnchoredRevisitLandsOnTheFirstLapsExperiences) {
  const RouteRun anchored = run_route(route_config("reseat", 0.05));
  const RouteRun openratslam = run_route(route_config("template", 0.05));
  // The sequence recognises nearly all of lap 2 in both (the view cells do not see exp_anchor).
  EXPECT_EQ(anchored.sequence_matches, openratslam.sequence_matches);
  EXPECT_GE(anchored.sequence_matches, static_cast<std::size_t>(kPlaces * 0.75));
  EXPECT_EQ(anchored.scores.frames, static_cast<std::size_t>(kPlaces));
  EXPECT_GE(anchored.scores.localised_fraction(), 0.85);
  EXPECT_GE(anchored.scores.precision(), 0.97);
  // OpenRatSLAM's rule under the drift: the template's pose and the drifting packet disagree.
  EXPECT_LT(openratslam.scores.localised_fraction(), anchored.scores.localised_fraction() - 0.2);
  RecordProperty("anchored_localised", std::to_string(anchored.scores.localised_fraction()));
  RecordProperty("template_localised", std::to_string(openratslam.scores.localised_fraction()));
}

TEST(MapRevisit, CollapsedFrontEndStillPlacesSequenceMatches) {
  // A threshold no frame exceeds: one template for every frame, so template ids name no place.
  const RouteRun anchored = run_route(route_config("reseat", 10.0));
  const RouteRun openratslam = run_route(route_config("template", 10.0));
  EXPECT_EQ(anchored.view_cells, 1u);
  EXPECT_GE(anchored.sequence_matches, static_cast<std::size_t>(kPlaces * 0.75));
  EXPECT_GE(anchored.scores.localised_fraction(), 0.85);
  EXPECT_GE(anchored.scores.precision(), 0.97);
  EXPECT_LT(openratslam.scores.localised_fraction(), 0.5);
}

TEST(MapRevisit, InjectAnchorAlsoKeepsTheRevisit) {
  // Injected at the matched frame's experience, the packet moves there over a few frames and the
  // pose-cell rule then finds the experience: fewer frames than re-seating, more than OpenRatSLAM.
  const RouteRun inject = run_route(route_config("inject", 0.05));
  const RouteRun openratslam = run_route(route_config("template", 0.05));
  EXPECT_GE(inject.scores.localised_fraction(), 0.5);
  EXPECT_GE(inject.scores.localised_fraction(), openratslam.scores.localised_fraction() + 0.3);
  EXPECT_GE(inject.scores.precision(), 0.9);
}

// exp_anchor_uniqueness: a match less unique than that never jumps the robot to another place;
// it anchors only where it continues the place the robot is at.
TEST(MapRevisit, AJumpNeedsTheUniquenessAContinuationDoesNot) {
  SystemConfig no_jumps = route_config("reseat", 0.05);
  no_jumps.pose_cells.exp_anchor_uniqueness = 1e9;  // no match is that unique
  const RouteRun gated = run_route(no_jumps);
  const RouteRun openratslam = run_route(route_config("template", 0.05));
  // Measured: 0.687 against 0.093 (template) and 0.900 (every match may jump). Where the template's
  // rule happens to find the right experience, continuations keep it.
  EXPECT_GT(gated.scores.localised_fraction(), openratslam.scores.localised_fraction());
  EXPECT_LT(gated.scores.localised_fraction(),
            run_route(route_config("reseat", 0.05)).scores.localised_fraction());
}

// A run saved into a map store part way through lap 2 and restored from it anchors exactly as
// the uninterrupted run: the per-frame experiences come back from the store's frames table.
TEST(MapRevisit, ARestoredRunAnchorsAsTheUninterruptedOne) {
  const SystemConfig config = route_config("reseat", 0.05);
  const std::vector<RouteFrame> frames = route_frames();
  std::vector<FrameResult> whole;
  {
    const std::unique_ptr<RatSlamSystem> system = make_system(config);
    for (const RouteFrame& f : frames)
      whole.push_back(system->step(f.image, ChannelOrder::kBGR, f.motion));
  }
  test::TempDir dir;
  const std::string path = dir.str("route.db");
  const std::size_t cut = kPlaces + 40;
  {
    const std::unique_ptr<RatSlamSystem> system = make_system(config);
    store::MapStore map = store::MapStore::create(path, config, "raw");
    std::vector<store::StoredFrame> stored;
    for (std::size_t f = 0; f < cut; ++f) {
      store::StoredFrame s;
      s.result = system->step(frames[f].image, ChannelOrder::kBGR, frames[f].motion);
      s.name = "frame" + std::to_string(f);
      stored.push_back(s);
    }
    map.save(*system, stored, store::SequenceProgress{});
  }
  const std::unique_ptr<RatSlamSystem> resumed = make_system(config);
  store::MapStore::open(path, false).restore(*resumed);
  std::size_t anchored = 0;
  for (std::size_t f = cut; f < frames.size(); ++f) {
    const FrameResult r = resumed->step(frames[f].image, ChannelOrder::kBGR, frames[f].motion);
    EXPECT_EQ(r.experience_id, whole[f].experience_id) << "frame " << f;
    EXPECT_EQ(r.action.type, whole[f].action.type) << "frame " << f;
    anchored += r.view.sequence;
  }
  EXPECT_GT(anchored, 50u);  // the part after the cut is anchored, not just followed
}

}  // namespace
}  // namespace ratslam
