// run_cli: runs the built `ratslam` program (RATSLAM_CLI_PATH) with a shell argument string and
// returns its exit status and stderr (or its status and all output: run_cli_capturing), for the
// CLI tests; error_lines picks the failure lines out of stderr.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

struct CapturedRun {
  int status;          //!< pclose()'s status (0 for success)
  std::string output;  //!< stdout and stderr together
};

//! Runs `ratslam args` with stdout and stderr captured together.
inline CapturedRun run_cli_capturing(const std::string& args) {
  const std::string cmd = std::string(RATSLAM_CLI_PATH) + " " + args + " 2>&1";
  CapturedRun r{0, ""};
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) r.output += buf;
  r.status = pclose(pipe);
  return r;
}

//! The lines of a run's stderr that report a failure ("ratslam: error: ..."; the log's info
//! lines go to stderr too).
inline std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);)
    if (line.find("error") != std::string::npos) lines.push_back(line);
  return lines;
}

}  // namespace ratslam::test
