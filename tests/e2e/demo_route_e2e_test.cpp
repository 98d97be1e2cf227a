// End to end on the generated two-lap route: the second lap must re-recognise the first lap's
// places, close loops, and the relaxed map must bring lap 2 back onto lap 1.
#include <gtest/gtest.h>

#include <cmath>

#include "config/ini_config.hpp"
#include "pipeline/place_recognition_check.hpp"
#include "pipeline/sequence_runner.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam {
namespace {

TEST(DemoRouteEndToEnd, SecondLapRecognisesFirstLapAndClosesLoops) {
  test::TempDir dir;
  DemoRouteParams params;  // the defaults `ratslam demo` uses
  const DemoRoute route = generate_demo_route(params, dir.str("route"));
  SequenceInput input;
  input.image_folders = {route.image_dir};
  input.odometry_csv = route.odometry_csv;
  RunOptions options;
  options.out_dir = dir.str("out");
  options.progress = false;
  options.keep_results = true;
  const RunSummary s = run_sequence(preset_config("demo"), input, options);

  ASSERT_EQ(s.frames, static_cast<std::size_t>(params.laps * params.frames_per_lap));
  const PlaceRecognitionCount count =
      count_lap_recognitions(s.results, static_cast<std::size_t>(params.frames_per_lap), 3);
  // The route and the run are deterministic (and the same on every backend), so the counts are
  // exact: what `ratslam demo` prints ("480 frames: 169 templates, 172 experiences, 173 links,
  // 2 loop-closure links; 240 of 240 frames recognised a first-lap template, 240 of them at the
  // right place"). A change to any of them is a change of behaviour to look at, not noise.
  // Every frame of lap 2 matches lap 1's template of its place.
  EXPECT_EQ(count.frames, 240u);
  EXPECT_EQ(count.recognised, 240u);
  EXPECT_EQ(count.correct, 240u);
  // Lap 2 closes onto lap 1, and the count is of links, not of frames that switched experience:
  // every link is either the one that came with a new experience or a loop closure.
  EXPECT_EQ(s.loop_closures, 2u);
  EXPECT_EQ(s.experiences, 172u);
  EXPECT_EQ(s.links, 173u);
  EXPECT_EQ(s.loop_closures + s.experiences - 1, s.links);
  // Lap 2 reuses lap 1's templates: 169 templates for 480 frames.
  EXPECT_EQ(s.templates, 169u);
}

}  // namespace
}  // namespace ratslam
