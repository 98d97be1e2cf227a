// AtomicFile: an output file written under a temporary name and renamed into place on commit,
// so a crash or an error never leaves a half-written file that looks complete.
#pragma once

#include <fstream>
#include <string>

namespace ratslam {

class AtomicFile {
 public:
  //! Opens `path + ".partial"` for writing. Throws std::runtime_error if it cannot.
  explicit AtomicFile(std::string path);
  //! Removes the temporary file unless commit() succeeded.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  //! Flushes, closes and renames onto the final path. Throws std::runtime_error on failure.
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

//! Writes `contents` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace ratslam
