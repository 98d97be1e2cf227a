// The `ratslam` program as a user runs it: exit status, the one-line error, and no output file
// left behind as if complete when a run fails.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>

#include "support/cli_runner.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using ratslam::test::CommandResult;
using ratslam::test::run_cli;
using ratslam::test::TempDir;

namespace {

void write_images(const fs::path& folder, int count) {
  fs::create_directories(folder);
  for (int i = 0; i < count; ++i) {
    cv::Mat image(120, 160, CV_8UC3);
    cv::randu(image, 0, 255);
    cv::imwrite((folder / ("img_" + std::to_string(100 + i) + ".png")).string(), image);
  }
}

void expect_no_complete_outputs(const fs::path& out) {
  for (const char* name : {"frames.csv", "experience_map.json", "summary.json", "map.png",
                           "templates.png", "frames.csv.partial"})
    EXPECT_FALSE(fs::exists(out / name)) << name;
}

const char* kSmallConfig =
    "[ratslam]\ntemplate_x_size=20\ntemplate_y_size=5\nvt_shift_match=2\nvt_step_match=1\n";

}  // namespace

TEST(RatslamCli, HelpOnEverySubcommandExitsZero) {
  TempDir dir;
  EXPECT_EQ(run_cli("--help", dir).status, 0);
  EXPECT_EQ(run_cli("run --help", dir).status, 0);
  EXPECT_EQ(run_cli("demo --help", dir).status, 0);
}

TEST(RatslamCli, NoSubcommandIsAnError) {
  TempDir dir;
  EXPECT_NE(run_cli("", dir).status, 0);
}

TEST(RatslamCli, MissingImageFolderNamesThePath) {
  TempDir dir;
  const CommandResult r = run_cli(
      "run --preset demo --images " + dir.str("no_such_folder") + " --out " + dir.str("out"), dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("no_such_folder"), std::string::npos) << r.err;
  expect_no_complete_outputs(dir.path() / "out");
}

TEST(RatslamCli, UnreadableImageNamesTheFileAndLeavesNoOutput) {
  TempDir dir;
  write_images(dir.path() / "images", 6);
  std::ofstream(dir.path() / "images" / "img_103.png", std::ios::trunc) << "not a png at all";
  std::ofstream(dir.str("config.txt")) << kSmallConfig;
  const CommandResult r = run_cli("run --config " + dir.str("config.txt") + " --images " +
                                      dir.str("images") + " --out " + dir.str("out"),
                                  dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("img_103.png"), std::string::npos) << r.err;
  expect_no_complete_outputs(dir.path() / "out");
}

TEST(RatslamCli, BadConfigValueNamesTheKey) {
  TempDir dir;
  write_images(dir.path() / "images", 3);
  std::ofstream(dir.str("config.txt")) << kSmallConfig << "vt_step_match = 0\n";
  const CommandResult r = run_cli("run --config " + dir.str("config.txt") + " --images " +
                                      dir.str("images") + " --out " + dir.str("out"),
                                  dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("vt_step_match"), std::string::npos) << r.err;
  expect_no_complete_outputs(dir.path() / "out");
}

TEST(RatslamCli, UnknownConfigKeyNamesTheKey) {
  TempDir dir;
  write_images(dir.path() / "images", 3);
  std::ofstream(dir.str("config.txt")) << kSmallConfig << "vt_match_treshold = 0.1\n";
  const CommandResult r = run_cli("run --config " + dir.str("config.txt") + " --images " +
                                      dir.str("images") + " --out " + dir.str("out"),
                                  dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("vt_match_treshold"), std::string::npos) << r.err;
}

TEST(RatslamCli, OdometryRowCountMustMatchFrames) {
  TempDir dir;
  write_images(dir.path() / "images", 4);
  std::ofstream(dir.str("config.txt")) << kSmallConfig;
  std::ofstream(dir.str("odom.csv")) << "time,vtrans,vrot\n0,0,0\n0.1,1,0\n0.2,1,0\n";
  const CommandResult r =
      run_cli("run --config " + dir.str("config.txt") + " --images " + dir.str("images") +
                  " --odometry " + dir.str("odom.csv") + " --out " + dir.str("out"),
              dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("3 rows"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("4 frames"), std::string::npos) << r.err;
  expect_no_complete_outputs(dir.path() / "out");
}

TEST(RatslamCli, RunWritesEveryOutputWithTheDocumentedColumns) {
  TempDir dir;
  write_images(dir.path() / "a", 3);
  write_images(dir.path() / "b", 2);
  std::ofstream(dir.str("config.txt")) << kSmallConfig;
  const CommandResult r =
      run_cli("run --no-progress --config " + dir.str("config.txt") + " --images " + dir.str("a") +
                  " --images " + dir.str("b") + " --out " + dir.str("out"),
              dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path out = dir.path() / "out";
  for (const char* name : {"frames.csv", "experience_map.json", "experiences.csv", "links.csv",
                           "map.png", "templates.png", "summary.json"})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  std::ifstream frames(out / "frames.csv");
  std::string header, line;
  std::getline(frames, header);
  EXPECT_EQ(header.rfind("frame,time,template_id,template_new,match_error,experience_id,pc_x,pc_y,"
                         "pc_th,map_x,map_y,map_th",
                         0),
            0u)
      << header;
  int rows = 0;
  while (std::getline(frames, line)) ++rows;
  EXPECT_EQ(rows, 5);  // both folders are one stream
}

TEST(RatslamCli, DemoRunsAndReportsRecognitions) {
  TempDir dir;
  const CommandResult r =
      run_cli("demo --no-progress --frames-per-lap 60 --out " + dir.str("demo"), dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "demo" / "map.png"));
  EXPECT_TRUE(fs::exists(dir.path() / "demo" / "frames.csv"));
  EXPECT_NE(r.err.find("recognised a first-lap template"), std::string::npos) << r.err;
}

TEST(RatslamCli, ConfigPrintsAPresetAsIniThatReadsBack) {
  TempDir dir;
  using ratslam::test::run_cli_capturing;
  const auto list = run_cli_capturing("config --list");
  ASSERT_EQ(list.status, 0) << list.output;
  EXPECT_NE(list.output.find("gardens_point\n"), std::string::npos) << list.output;
  const auto r = run_cli_capturing("config --preset demo --set ratslam.vt_match_threshold=0.125");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.rfind("# demo\n", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("vt_match_threshold=0.125\n"), std::string::npos) << r.output;
  // The printed file is a config: printing it again gives the same keys and values.
  std::ofstream(dir.str("demo.ini")) << r.output;
  const auto again = run_cli_capturing("config --config " + dir.str("demo.ini"));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_EQ(again.output.substr(again.output.find('\n')), r.output.substr(r.output.find('\n')));
  EXPECT_NE(run_cli("config", dir).status, 0);
}

TEST(RatslamCli, SetAndDeviceErrorsNameTheValue) {
  TempDir dir;
  write_images(dir.path() / "images", 3);
  CommandResult r = run_cli("run --preset demo --set ratslam.vt_match_treshold=0.1 --images " +
                                dir.str("images") + " --out " + dir.str("out"),
                            dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--set ratslam.vt_match_treshold=0.1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key"), std::string::npos) << r.err;
  expect_no_complete_outputs(dir.path() / "out");
  r = run_cli("run --preset demo --backend cpu --device 0 --images " + dir.str("images") +
                  " --out " + dir.str("out"),
              dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("--device 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--backend cpu"), std::string::npos) << r.err;
  // A crop that does not fit names the INI keys, not a class.
  r = run_cli("run --preset stlucia --images " + dir.str("images") + " --out " + dir.str("out"),
              dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("[visual_odometry] vtrans_image_x_min = 195 lies outside the image width "
                       "of 160 px"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--no-crop"), std::string::npos) << r.err;
  // With no --config or --preset, the default (general) takes images of any size.
  r = run_cli(
      "run --images " + dir.str("images") + " --out " + dir.str("default") + " --no-progress", dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir.path() / "default" / "frames.csv"));
  // --no-crop on run (it was eval's only) takes the whole image, and --set tunes the rest.
  r = run_cli(
      "run --preset stlucia --no-crop --set ratslam.template_x_size=20 --set "
      "ratslam.template_y_size=5 --set ratslam.vt_shift_match=2 --images " +
          dir.str("images") + " --out " + dir.str("out") + " --no-progress",
      dir);
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(RatslamCli, OutputFolderOfAnEarlierRunIsRefusedUnlessOverwrite) {
  TempDir dir;
  write_images(dir.path() / "images", 4);
  std::ofstream(dir.str("config.txt")) << kSmallConfig;
  const std::string args = "run --config " + dir.str("config.txt") + " --images " +
                           dir.str("images") + " --no-progress --out " + dir.str("out");
  ASSERT_EQ(run_cli(args, dir).status, 0);
  std::ofstream(dir.path() / "out" / "notes.txt") << "mine";
  const auto modified = fs::last_write_time(dir.path() / "out" / "frames.csv");
  CommandResult r = run_cli(args, dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("holds an earlier run's outputs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frames.csv"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(dir.path() / "out" / "frames.csv"), modified);  // untouched
  // A file of an earlier, longer run that this run does not write is removed too.
  std::ofstream(dir.path() / "out" / "vt_id.dat") << "stale";
  r = run_cli(args + " --overwrite", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "vt_id.dat"));
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "notes.txt"));  // not a run's output: kept
  EXPECT_TRUE(fs::exists(dir.path() / "out" / "frames.csv"));
}

TEST(RatslamCli, FailedRunLeavesNoFolderAndPathErrorsNameThePath) {
  TempDir dir;
  write_images(dir.path() / "images", 3);
  std::ofstream(dir.path() / "images" / "img_101.png", std::ios::trunc) << "broken";
  std::ofstream(dir.str("config.txt")) << kSmallConfig;
  CommandResult r = run_cli("run --config " + dir.str("config.txt") + " --images " +
                                dir.str("images") + " --out " + dir.str("new/out"),
                            dir);
  EXPECT_NE(r.status, 0);
  EXPECT_FALSE(fs::exists(dir.path() / "new" / "out")) << "a failed run left its folder";
  std::ofstream(dir.str("a_file")) << "x";
  write_images(dir.path() / "good", 3);
  r = run_cli("run --config " + dir.str("config.txt") + " --images " + dir.str("good") + " --out " +
                  dir.str("a_file"),
              dir);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("'" + dir.str("a_file") + "' is a file, not a folder"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
}
