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
  // Most of lap 2 must match lap 1's templates, and nearly all of those at the right place.
  EXPECT_GE(count.recognised, count.frames / 2)
      << "recognised " << count.recognised << " of " << count.frames;
  EXPECT_GE(count.correct, count.recognised * 9 / 10)
      << count.correct << " correct of " << count.recognised;
  // Lap 2 closes onto lap 1, and the count is of links, not of frames that switched experience:
  // every link is either the one that came with a new experience or a loop closure.
  EXPECT_GE(s.loop_closures, 1u);
  EXPECT_EQ(s.loop_closures + s.experiences - 1, s.links);
  // Lap 2 reuses lap 1's templates, so far fewer templates than frames.
  EXPECT_LT(s.templates, static_cast<std::size_t>(params.frames_per_lap) * 3 / 2);
}

}  // namespace
}  // namespace ratslam
