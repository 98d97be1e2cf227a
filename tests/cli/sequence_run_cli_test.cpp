// `ratslam run --sequence L` and `ratslam eval --sequence L` as a user runs them: a run stopped
// part way and resumed from its map store equals an uninterrupted one byte for byte; localise
// recognises a saved sequence map; eval sweeps the uniqueness threshold; bad [sequence] values
// and unsupported front ends are one-line errors naming the value.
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

constexpr int kFramesPerLap = 100;
constexpr int kFrames = 2 * kFramesPerLap;
constexpr int kInterruptedAfter = 140;  // inside the second lap, after it started recognising

class SequenceRunCli : public testing::Test {
 protected:
  void SetUp() override {
    ratslam::DemoRouteParams p;
    p.laps = 2;
    p.frames_per_lap = kFramesPerLap;
    p.image_width = 160;
    p.image_height = 60;
    const ratslam::DemoRoute route = ratslam::generate_demo_route(p, dir_.str("route"));
    odometry_ = route.odometry_csv;
    image_dir_ = route.image_dir;
    const std::vector<std::string> images =
        ratslam::test::write_stopped_run_inputs(route, kInterruptedAfter, dir_);
    ASSERT_EQ(images.size(), static_cast<std::size_t>(kFrames));
    // The loop ground truth as a pair list: each second-lap frame shows its first-lap place.
    std::ofstream pairs(dir_.str("pairs.csv"));
    pairs << "query_image,matching_image\n";
    for (int i = kFramesPerLap; i < kFrames; ++i)
      pairs << fs::path(images[i]).filename().string() << ','
            << fs::path(images[i - kFramesPerLap]).filename().string() << '\n';
  }

  std::string run_args(const std::string& list, const std::string& odometry, const std::string& out,
                       const std::string& extra = "") const {
    return "run --preset demo --sequence 10 --image-list " + dir_.str(list) + " --odometry " +
           odometry + " --no-progress --no-plots --backend cpu --out " + dir_.str(out) + extra;
  }

  TempDir dir_{"ratslam_sequence_cli"};
  std::string odometry_, image_dir_;
};

TEST_F(SequenceRunCli, AResumedRunEqualsAnUninterruptedOneAndLocaliseRecognisesIt) {
  const CommandResult reference = run_cli(run_args("all.txt", odometry_, "reference"), dir_);
  ASSERT_EQ(reference.status, 0) << reference.err;

  const std::string store = dir_.str("map.db");
  const std::string map_args = " --map " + store + " --map-save-interval 9";
  const CommandResult stopped =
      run_cli(run_args("first.txt", dir_.str("first.csv"), "partial") + map_args, dir_);
  ASSERT_EQ(stopped.status, 0) << stopped.err;
  // Another sequence length than the store's: refused, naming the key.
  const CommandResult other =
      run_cli("run --preset demo --sequence 12 --image-list " + dir_.str("all.txt") +
                  " --odometry " + odometry_ + " --no-progress --no-plots --backend cpu --out " +
                  dir_.str("other") + map_args + " --resume",
              dir_);
  EXPECT_EQ(other.status, 1);
  EXPECT_NE(other.err.find("length"), std::string::npos) << other.err;

  const CommandResult resumed =
      run_cli(run_args("all.txt", odometry_, "resumed") + map_args + " --resume", dir_);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  for (const char* file : {"experience_map.json", "experiences.csv", "links.csv", "frames.csv"})
    EXPECT_EQ(read_text(dir_.path() / "resumed" / file),
              read_text(dir_.path() / "reference" / file))
        << file;

  // The comparison covers sequence matches on both sides of the stop: the second lap is
  // recognised frame after frame (frames.csv's template ids repeat first-lap ones).
  const nlohmann::json summary =
      nlohmann::json::parse(read_text(dir_.path() / "reference" / "summary.json"));
  EXPECT_GE(summary.at("recognised_frames").get<int>(), kFramesPerLap - 10);

  const CommandResult localised =
      run_cli("localise --map " + store + " --images " + image_dir_ + " --odometry " + odometry_ +
                  " --no-progress --backend cpu --out " + dir_.str("loc"),
              dir_);
  ASSERT_EQ(localised.status, 0) << localised.err;
  const std::vector<std::string> rows =
      lines_of(read_text(dir_.path() / "loc" / "localisation.csv"));
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kFrames) + 1);
  std::size_t recognised = 0;
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (rows[i].find(",-1,") == std::string::npos) ++recognised;
  EXPECT_GE(recognised, static_cast<std::size_t>(kFrames) - 20);
}

// `[sequence] search = indexed`: the index is not stored; the resumed run rebuilds it from the
// stored descriptors and must decide as the uninterrupted run did, byte for byte.
TEST_F(SequenceRunCli, AnIndexedRunResumesFromItsStoreAsAnUninterruptedOne) {
  const std::string indexed = " --set sequence.search=indexed";
  const CommandResult reference =
      run_cli(run_args("all.txt", odometry_, "reference", indexed), dir_);
  ASSERT_EQ(reference.status, 0) << reference.err;
  const std::string map_args = " --map " + dir_.str("indexed.db") + " --map-save-interval 9";
  const CommandResult stopped =
      run_cli(run_args("first.txt", dir_.str("first.csv"), "partial", indexed) + map_args, dir_);
  ASSERT_EQ(stopped.status, 0) << stopped.err;
  // The search setting is part of the stored configuration.
  const CommandResult exhaustive =
      run_cli(run_args("all.txt", odometry_, "other") + map_args + " --resume", dir_);
  EXPECT_EQ(exhaustive.status, 1);
  EXPECT_NE(exhaustive.err.find("search"), std::string::npos) << exhaustive.err;
  const CommandResult resumed =
      run_cli(run_args("all.txt", odometry_, "resumed", indexed) + map_args + " --resume", dir_);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  for (const char* file : {"experience_map.json", "experiences.csv", "links.csv", "frames.csv"})
    EXPECT_EQ(read_text(dir_.path() / "resumed" / file),
              read_text(dir_.path() / "reference" / file))
        << file;
  const nlohmann::json summary =
      nlohmann::json::parse(read_text(dir_.path() / "reference" / "summary.json"));
  EXPECT_GE(summary.at("recognised_frames").get<int>(), kFramesPerLap - 10);
}

TEST_F(SequenceRunCli, EvalSweepsTheUniquenessThreshold) {
  const CommandResult r =
      run_cli("eval --images " + image_dir_ + " --ground-truth " + dir_.str("pairs.csv") +
                  " --tolerance 3 --preset demo --sequence 10 --thresholds 0:2:11 --out " +
                  dir_.str("eval"),
              dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json summary =
      nlohmann::json::parse(read_text(dir_.path() / "eval" / "summary.json"));
  const nlohmann::json& config = summary.at("configs").at(0);
  EXPECT_EQ(config.at("name").get<std::string>(), "raw_seq10_demo");
  EXPECT_EQ(config.at("sequence_length").get<int>(), 10);
  EXPECT_EQ(config.at("curve").size(), 11u);
  EXPECT_GE(config.at("best_f1").get<double>(), 0.8);
  // The full run at the best threshold reproduced the replay (eval checks it) and wrote its map.
  EXPECT_EQ(config.at("run_dir").get<std::string>(), "runs/raw_seq10_demo");
  EXPECT_TRUE(fs::exists(dir_.path() / "eval" / "runs" / "raw_seq10_demo" / "frames.csv"));
}

// [sequence] map_uniqueness_threshold above every match's uniqueness: the view-level sweep is the
// same (it scores recognitions), and the full run, whose views the front end alone decides,
// still passes eval's check against the replay (at the higher threshold) and writes its map.
TEST_F(SequenceRunCli, EvalFullRunHonoursTheMapUniquenessThreshold) {
  const std::string args = "eval --images " + image_dir_ + " --ground-truth " +
                           dir_.str("pairs.csv") +
                           " --tolerance 3 --preset demo --sequence 10 --thresholds 0:2:11 --out ";
  const CommandResult plain = run_cli(args + dir_.str("plain"), dir_);
  ASSERT_EQ(plain.status, 0) << plain.err;
  const CommandResult gated =
      run_cli(args + dir_.str("gated") + " --set sequence.map_uniqueness_threshold=1000", dir_);
  ASSERT_EQ(gated.status, 0) << gated.err;
  const nlohmann::json a =
      nlohmann::json::parse(read_text(dir_.path() / "plain" / "summary.json")).at("configs").at(0);
  const nlohmann::json b =
      nlohmann::json::parse(read_text(dir_.path() / "gated" / "summary.json")).at("configs").at(0);
  EXPECT_EQ(a.at("curve"), b.at("curve"));
  EXPECT_EQ(b.at("run_dir").get<std::string>(), "runs/raw_seq10_demo");
  // Nothing was handed on, so the gated run's frames differ from the plain run's.
  EXPECT_NE(read_text(dir_.path() / "plain" / "runs" / "raw_seq10_demo" / "frames.csv"),
            read_text(dir_.path() / "gated" / "runs" / "raw_seq10_demo" / "frames.csv"));
}

TEST_F(SequenceRunCli, BadSequenceSettingsAreOneLineErrors) {
  std::ofstream(dir_.str("bad.ini"))
      << "[ratslam]\ntemplate_x_size=60\ntemplate_y_size=10\nvt_shift_match=5\n"
      << "[sequence]\nlength=10\nspeed_min=1.5\nspeed_max=1.0\n";
  const CommandResult bad =
      run_cli("run --config " + dir_.str("bad.ini") + " --images " + image_dir_ + " --odometry " +
                  odometry_ + " --no-progress --out " + dir_.str("bad"),
              dir_);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("sequence.speed_max"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;

  const CommandResult semantic =
      run_cli("run --preset demo --frontend semantic --sequence 10 --images " + image_dir_ +
                  " --odometry " + odometry_ + " --no-progress --out " + dir_.str("sem"),
              dir_);
  EXPECT_EQ(semantic.status, 1);
  EXPECT_NE(semantic.err.find("--sequence"), std::string::npos) << semantic.err;
  EXPECT_NE(semantic.err.find("semantic"), std::string::npos) << semantic.err;
}

}  // namespace
