// What the `ratslam run --bag` tests of both bag kinds (tests/cli/run_bag_cli_test.cpp, ROS 1;
// run_rosbag2_cli_test.cpp, ROS 2) share: the demo route they write into their bags, the CSV of
// its odometry as the bag stamps it, and the checks that a bag run is the run of the same frames
// as an image folder.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "io/frame_source.hpp"
#include "io/odometry_csv.hpp"
#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"
#include "synth/demo_route.hpp"

namespace ratslam::test {

//! The file's bytes; a failed expectation when it cannot be read (so two missing outputs never
//! compare equal silently).
inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

//! The generated demo route in `dir`/route: two laps of 60 frames, enough for the second lap to
//! recognise the first and close loops; one odometry row per frame.
struct BagDemoRoute {
  std::string image_dir;
  std::vector<std::string> images;
  std::vector<OdometrySample> rows;
};

inline BagDemoRoute make_bag_demo_route(const TempDir& dir) {
  DemoRouteParams params;
  params.frames_per_lap = 60;
  const DemoRoute route = generate_demo_route(params, dir.str("route"));
  return {route.image_dir, list_image_folder(route.image_dir),
          load_odometry_csv(route.odometry_csv)};
}

//! The bag clock of frame `row`: one that does not start at 0.
inline double bag_stamp(const OdometrySample& row) { return 1000.0 + row.time; }

//! An odometry CSV for the comparison run, its header written; the caller adds one row a frame
//! with the stamp as the bag stores it, at full precision.
inline std::ofstream open_comparison_odometry_csv(const std::string& path) {
  std::ofstream csv(path);
  csv << "time,vtrans,vrot\n" << std::setprecision(std::numeric_limits<double>::max_digits10);
  return csv;
}

//! `ratslam run --preset demo --bag BAG` (the preset's topic root is "demo") gives frames.csv,
//! the experiences, links and map of the same frames run as IMAGE_DIR with ODOMETRY_CSV, byte
//! for byte; and the run did something: every frame, more than 60 links.
inline void expect_bag_run_equals_folder_run(const TempDir& dir, const std::string& bag,
                                             const std::string& image_dir,
                                             const std::string& odometry_csv, std::size_t frames) {
  const CommandResult bag_run =
      run_cli("run --preset demo --no-progress --bag " + bag + " --out " + dir.str("bag_out"), dir);
  ASSERT_EQ(bag_run.status, 0) << bag_run.err;
  EXPECT_NE(bag_run.err.find("/demo/camera/image/compressed"), std::string::npos) << bag_run.err;
  const CommandResult csv_run =
      run_cli("run --preset demo --no-progress --images " + image_dir + " --odometry " +
                  odometry_csv + " --out " + dir.str("csv_out"),
              dir);
  ASSERT_EQ(csv_run.status, 0) << csv_run.err;

  for (const char* name : {"frames.csv", "experiences.csv", "links.csv", "experience_map.json"})
    EXPECT_EQ(read_file(dir.str(std::string("bag_out/") + name)),
              read_file(dir.str(std::string("csv_out/") + name)))
        << name;
  const std::string frames_csv = read_file(dir.str("bag_out/frames.csv"));
  EXPECT_EQ(static_cast<std::size_t>(std::count(frames_csv.begin(), frames_csv.end(), '\n')),
            frames + 1);
  const std::string links = read_file(dir.str("bag_out/links.csv"));
  EXPECT_GT(std::count(links.begin(), links.end(), '\n'), 60);
}

//! `run --visual-odometry --bag BAG` gives the experiences of the same frames run as IMAGE_DIR
//! (visual odometry too); the outputs go to `dir`/<out>_bag and <out>_folder.
inline void expect_visual_odometry_bag_run_equals_folder_run(const TempDir& dir,
                                                             const std::string& bag,
                                                             const std::string& image_dir,
                                                             const std::string& out) {
  const CommandResult vo =
      run_cli("run --preset demo --no-progress --no-plots --visual-odometry --bag " + bag +
                  " --out " + dir.str(out + "_bag"),
              dir);
  ASSERT_EQ(vo.status, 0) << vo.err;
  const CommandResult folder = run_cli("run --preset demo --no-progress --no-plots --images " +
                                           image_dir + " --out " + dir.str(out + "_folder"),
                                       dir);
  ASSERT_EQ(folder.status, 0) << folder.err;
  EXPECT_EQ(read_file(dir.str(out + "_bag/experiences.csv")),
            read_file(dir.str(out + "_folder/experiences.csv")));
}

}  // namespace ratslam::test
