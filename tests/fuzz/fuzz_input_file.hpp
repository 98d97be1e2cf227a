// A fuzz input written to a file, for readers that take a path. One file per process (libFuzzer
// runs inputs one after another in a process), removed at exit.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace ratslam::fuzz {

class FuzzInputFile {
 public:
  //! `extension` (".csv", ".bmp") selects the reader where the reader goes by extension.
  explicit FuzzInputFile(const std::string& extension)
      : path_((std::filesystem::temp_directory_path() /
               ("ratslam_fuzz_" + std::to_string(::getpid()) + extension))
                  .string()) {}
  ~FuzzInputFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  FuzzInputFile(const FuzzInputFile&) = delete;
  FuzzInputFile& operator=(const FuzzInputFile&) = delete;

  //! Replaces the file's contents with the bytes; aborts if it cannot (a broken harness must not
  //! look like a clean run).
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) std::abort();
    return path_;
  }

 private:
  std::string path_;
};

}  // namespace ratslam::fuzz
