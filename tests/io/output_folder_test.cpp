// OutputFolder: earlier outputs refused or replaced, path problems named, and nothing new left
// behind by a command that fails (io/output_folder.hpp).
#include "io/output_folder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/frame_source.hpp"
#include "support/expect_error.hpp"
#include "support/temp_dir.hpp"

namespace ratslam {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

const std::vector<std::string> kOutputs{"frames.csv", "summary.json", "pr_*.csv", "runs"};

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x";
}

TEST(OutputFolder, NewFolderIsMadeAndRemovedAgainWhenTheCommandFails) {
  TempDir dir;
  const fs::path out = dir.path() / "a" / "b";
  {
    OutputFolder folder(out.string(), kOutputs, false);
    EXPECT_TRUE(fs::is_directory(out));
    touch(out / "frames.csv.partial");
    touch(out / "pr_raw.csv");
  }  // not committed
  EXPECT_FALSE(fs::exists(out));
  {
    OutputFolder folder(out.string(), kOutputs, false);
    touch(out / "frames.csv");
    folder.commit();
  }
  EXPECT_TRUE(fs::exists(out / "frames.csv"));
}

TEST(OutputFolder, EarlierOutputsAreRefusedNamingThem) {
  TempDir dir;
  touch(dir.path() / "frames.csv");
  touch(dir.path() / "pr_gist.csv");
  touch(dir.path() / "notes.txt");
  test::expect_error_mentioning<InputError>(
      [&] { OutputFolder(dir.str(), kOutputs, false); },
      {dir.str(), "earlier run's outputs (frames.csv, pr_gist.csv)", "--overwrite"});
  EXPECT_TRUE(fs::exists(dir.path() / "frames.csv"));  // nothing removed
  // A folder holding only other files is fine, and they stay when the command fails.
  TempDir other;
  touch(other.path() / "notes.txt");
  { OutputFolder folder(other.str(), kOutputs, false); }
  EXPECT_TRUE(fs::exists(other.path() / "notes.txt"));
}

TEST(OutputFolder, OverwriteRemovesExactlyTheCommandsOutputs) {
  TempDir dir;
  for (const char* name : {"frames.csv", "summary.json.partial", "pr_a.csv", "runs/raw/map.png",
                           "notes.txt", "pr_a.txt", "frames.csv.bak"})
    touch(dir.path() / name);
  OutputFolder folder(dir.str(), kOutputs, true);
  EXPECT_EQ(OutputFolder::matching(dir.path(), kOutputs).size(), 0u);
  for (const char* kept : {"notes.txt", "pr_a.txt", "frames.csv.bak"})
    EXPECT_TRUE(fs::exists(dir.path() / kept)) << kept;
  folder.commit();
}

TEST(OutputFolder, PathProblemsAreOneLineNamingThePath) {
  TempDir dir;
  touch(dir.path() / "a_file");
  test::expect_error_mentioning<InputError>(
      [&] { OutputFolder(dir.str("a_file"), kOutputs, false); },
      {"a_file", "is a file, not a folder"});
  test::expect_error_mentioning<InputError>(
      [&] { OutputFolder((dir.path() / "a_file" / "out").string(), kOutputs, false); },
      {"a_file/out", "'" + dir.str("a_file") + "' is a file, not a folder"});
  test::expect_error_mentioning<InputError>([&] { OutputFolder("", kOutputs, false); },
                                            {"no output folder"});
}

}  // namespace
}  // namespace ratslam
