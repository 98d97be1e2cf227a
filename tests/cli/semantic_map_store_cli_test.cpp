// `ratslam run --frontend semantic --map`: a run stopped part way and continued with --resume
// writes byte for byte the outputs of an uninterrupted run (templates, labels, label totals,
// the detector's frame numbers and the objects on the map all come back from the store); a
// resume with other semantic settings is refused naming the setting; `ratslam localise` matches
// the route against the semantic map with the detector given again. Boxes come from a
// detections file the test writes, so no network or weights are needed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"
#include "support/stopped_run_inputs.hpp"
#include "support/temp_dir.hpp"
#include "support/text_file.hpp"
#include "synth/demo_route.hpp"

namespace fs = std::filesystem;
using ratslam::test::CommandResult;
using ratslam::test::run_cli;
using ratslam::test::TempDir;

using ratslam::test::lines_of;
using ratslam::test::read_text;

namespace {

constexpr int kFramesPerLap = 60;
constexpr int kFrames = 2 * kFramesPerLap;
constexpr int kInterruptedAfter = 50;  // frames in the first, stopped run

// Column `column` of every data row of a CSV.
std::vector<std::string> csv_column(const std::string& text, std::size_t column) {
  std::vector<std::string> values;
  const std::vector<std::string> lines = lines_of(text);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::stringstream row(lines[i]);
    std::string cell;
    for (std::size_t c = 0; c <= column && std::getline(row, cell, ','); ++c) {
    }
    values.push_back(cell);
  }
  return values;
}

class SemanticMapStoreCli : public testing::Test {
 protected:
  void SetUp() override {
    ratslam::DemoRouteParams p;
    p.laps = 2;
    p.frames_per_lap = kFramesPerLap;
    p.image_width = 160;
    p.image_height = 60;
    const ratslam::DemoRoute route = ratslam::generate_demo_route(p, dir_.str("route"));
    odometry_ = route.odometry_csv;

    ASSERT_EQ(ratslam::test::write_stopped_run_inputs(route, kInterruptedAfter, dir_).size(),
              static_cast<std::size_t>(kFrames));

    // The same objects at the same places on both laps: a door early in the lap, a tree later,
    // a bin now and then.
    std::ofstream boxes(dir_.str("boxes.csv"));
    boxes << "frame,label,x,y,width,height,score\n";
    for (int f = 0; f < kFrames; ++f) {
      const int place = f % kFramesPerLap;
      if (place < 20) boxes << f << ",door,40,20,16,20,0.9\n";
      if (place >= 15 && place < 45) boxes << f << ",tree,120,40,20,24,0.7\n";
      if (place % 11 == 0) boxes << f << ",bin,90,15,8,8,0.5\n";
    }
  }

  std::string run_args(const std::string& list, const std::string& odometry,
                       const std::string& out) const {
    return "run --preset demo --image-list " + dir_.str(list) + " --odometry " + odometry +
           " --frontend semantic --detector file --detections " + dir_.str("boxes.csv") +
           " --no-progress --no-plots --backend cpu --out " + dir_.str(out);
  }

  TempDir dir_{"ratslam_semantic_store_cli"};
  std::string odometry_;
};

TEST_F(SemanticMapStoreCli, AResumedRunEqualsAnUninterruptedOneByteForByte) {
  const CommandResult reference = run_cli(run_args("all.txt", odometry_, "reference"), dir_);
  ASSERT_EQ(reference.status, 0) << reference.err;

  const std::string store = dir_.str("map.db");
  const std::string map_args = " --map " + store + " --map-save-interval 7";
  const CommandResult stopped =
      run_cli(run_args("first.txt", dir_.str("first.csv"), "partial") + map_args, dir_);
  ASSERT_EQ(stopped.status, 0) << stopped.err;

  // Other semantic settings than the store's: refused before anything is changed.
  const CommandResult other = run_cli(
      run_args("all.txt", odometry_, "other") + map_args + " --resume --semantic-alpha 0.5", dir_);
  EXPECT_EQ(other.status, 1);
  EXPECT_NE(other.err.find("semantic_alpha"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("in the store but 0.5 now"), std::string::npos) << other.err;

  const CommandResult resumed =
      run_cli(run_args("all.txt", odometry_, "resumed") + map_args + " --resume", dir_);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("after its 50 saved frames"), std::string::npos) << resumed.err;

  for (const char* file : {"experience_map.json", "experiences.csv", "links.csv", "frames.csv"})
    EXPECT_EQ(read_text(dir_.path() / "resumed" / file),
              read_text(dir_.path() / "reference" / file))
        << file;

  // What the comparison covers: objects on the map from both parts, and recognitions after the
  // resume (the second lap closes loops on templates made before it).
  std::ifstream json(dir_.path() / "reference" / "experience_map.json");
  const nlohmann::json map = nlohmann::json::parse(json);
  std::size_t objects_after = 0;
  for (const nlohmann::json& o : map.at("objects"))
    objects_after += o.at("frame").get<int>() >= kInterruptedAfter;
  EXPECT_GT(objects_after, 20u);
  EXPECT_GT(map.at("objects").size(), objects_after);
  const std::vector<std::string> is_new =
      csv_column(read_text(dir_.path() / "reference" / "frames.csv"), 3);
  ASSERT_EQ(is_new.size(), static_cast<std::size_t>(kFrames));
  const long recognised_after =
      std::count(is_new.begin() + kInterruptedAfter, is_new.end(), std::string("0"));
  EXPECT_GT(recognised_after, 10);

  // Localise in the semantic map, the detector's boxes given again for this sequence: every
  // frame that made a template finds it again (same pixels, same labels).
  const std::string localise = "localise --map " + store + " --image-list " + dir_.str("all.txt") +
                               " --odometry " + odometry_ + " --detector file --detections " +
                               dir_.str("boxes.csv") + " --no-progress --backend cpu --out " +
                               dir_.str("localised");
  const CommandResult localised = run_cli(localise, dir_);
  ASSERT_EQ(localised.status, 0) << localised.err;
  std::ifstream summary_file(dir_.path() / "localised" / "localisation_summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(summary.at("front_end"), "semantic");
  EXPECT_EQ(summary.at("frames"), kFrames);
  const long templates = std::count(is_new.begin(), is_new.end(), std::string("1"));
  EXPECT_GE(summary.at("recognised_frames").get<long>(), templates);

  // Another detector than the map's would not share its labels: refused, naming both.
  const CommandResult hog =
      run_cli("localise --map " + store + " --image-list " + dir_.str("all.txt") + " --odometry " +
                  odometry_ + " --detector hog --no-progress --out " + dir_.str("hog"),
              dir_);
  EXPECT_EQ(hog.status, 1);
  EXPECT_NE(hog.err.find("detector 'file'"), std::string::npos) << hog.err;
}

}  // namespace
