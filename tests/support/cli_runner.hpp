// run_cli: runs the built `ratslam` program (RATSLAM_CLI_PATH) with a shell argument string and
// returns its exit status and stderr, for the CLI tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "support/temp_dir.hpp"

namespace ratslam::test {

struct CommandResult {
  int status;       //!< exit status; -1 when the program did not exit normally
  std::string err;  //!< everything it wrote to stderr
};

//! stdout is discarded; stderr is captured through dir/stderr.txt.
inline CommandResult run_cli(const std::string& args, const TempDir& dir) {
  const std::string err_file = dir.str("stderr.txt");
  const std::string command =
      std::string(RATSLAM_CLI_PATH) + " " + args + " > /dev/null 2> " + err_file;
  const int raw = std::system(command.c_str());
  std::ifstream in(err_file);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ss.str()};
}

}  // namespace ratslam::test
