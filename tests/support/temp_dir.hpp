// TempDir: a fresh folder under the system temp directory, removed with everything in it when
// the test ends.
#pragma once

#include <filesystem>
#include <random>
#include <string>

namespace ratslam::test {

class TempDir {
 public:
  explicit TempDir(const std::string& stem = "ratslam_test") {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / (stem + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string str(const std::string& child = "") const {
    return child.empty() ? path_.string() : (path_ / child).string();
  }

 private:
  std::filesystem::path path_;
};

}  // namespace ratslam::test
