// ProgressBar: one self-overwriting status line (frames done, frames per second) for long runs.
// Silent when the stream is not a terminal, so logs and CI output stay clean. (Debian ships no
// maintained C++ progress-bar library, so this small one is ours.)
#pragma once

#include <chrono>
#include <cstdio>

namespace ratslam {

class ProgressBar {
 public:
  //! total < 0: unknown length (a video). Draws on `stream` only if it is a terminal.
  ProgressBar(long long total, std::FILE* stream = stderr);
  //! Marks `done` frames finished; redraws at most ~10 times a second.
  void update(long long done);
  //! Draws the final state and ends the line.
  void finish(long long done);
  //! Frames per second since construction.
  double rate(long long done) const;

 private:
  void draw(long long done);
  long long total_;
  std::FILE* stream_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace ratslam
