// OutputFolder: the --out folder of one command. It refuses a folder that already holds an
// earlier run's outputs unless told to overwrite (and then removes exactly those), names every
// path problem in one line, and when the command fails removes what it wrote (and the folder, if
// it made it), so that old and new files never mix and a failed run leaves nothing new behind.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ratslam {

class OutputFolder {
 public:
  //! `outputs`: the names the command writes inside `path`, files or folders; one `*` stands for
  //! any text (e.g. "pr_*.csv"). Their ".partial" temporaries count too. Throws InputError
  //! (io/frame_source.hpp) for a path that is a file or lies under one, a folder that cannot be
  //! made or written, or (unless `overwrite`) a folder holding any of `outputs` already.
  OutputFolder(const std::string& path, std::vector<std::string> outputs, bool overwrite);
  //! Unless committed: removes every entry matching `outputs`, and the folder if this object
  //! made it and it is empty then.
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  //! The command completed: keep everything.
  void commit() { committed_ = true; }
  const std::filesystem::path& path() const { return path_; }

  //! The entries of `folder` matching `outputs` (names only, sorted).
  static std::vector<std::string> matching(const std::filesystem::path& folder,
                                           const std::vector<std::string>& outputs);

 private:
  std::filesystem::path path_;
  std::vector<std::string> outputs_;
  bool created_ = false;
  bool committed_ = false;
};

}  // namespace ratslam
