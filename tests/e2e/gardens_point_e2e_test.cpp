// End to end on real data: Gardens Point Walking day_left followed by day_right as one stream
// (lateral viewpoint change). Frame k of day_right shows the place of frame k of day_left; count
// second-pass frames that recognised a first-pass template made within +-3 frames of k.
#include <gtest/gtest.h>

#include <filesystem>

#include "config/ini_config.hpp"
#include "pipeline/place_recognition_check.hpp"
#include "pipeline/sequence_runner.hpp"
#include "support/shared_data.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

const std::filesystem::path kData =
    std::filesystem::path(RATSLAM_SHARED_DATA_DIR) / "gardens_point_walking";

TEST(GardensPointEndToEnd, DayRightRecognisesDayLeftPlaces) {
  RATSLAM_SHARED_DATA_OR_SKIP(kData / "day_left");
  RATSLAM_SHARED_DATA_OR_SKIP(kData / "day_right");
  test::TempDir dir;
  SequenceInput input;
  input.image_folders = {(kData / "day_left").string(), (kData / "day_right").string()};
  RunOptions options;
  options.out_dir = dir.str("out");
  options.progress = false;
  options.keep_results = true;
  const RunSummary s = run_sequence(preset_config("gardens_point"), input, options);
  ASSERT_EQ(s.frames, 400u);
  const PlaceRecognitionCount count = count_lap_recognitions(s.results, 200, 3, false);
  std::cout << "day_right: " << count.recognised << " of " << count.frames
            << " frames recognised a day_left template, " << count.correct << " correct\n";
  // Measured with the preset: 68 correct of 79 recognised (docs/results.md).
  EXPECT_GE(count.correct, 55u);
  EXPECT_GE(count.correct * 100, count.recognised * 75);  // precision at least 0.75
}

}  // namespace
}  // namespace ratslam
