// RatslamChild: `ratslam` started as a child process (not through a shell), so that a test can
// talk to it over DDS while it runs, send it SIGTERM, and kill it if it overruns its time.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace ratslam::test {

class RatslamChild {
 public:
  //! Starts RATSLAM_CLI_PATH with `args`; stdout is discarded, stderr goes to `err_file`.
  RatslamChild(const std::vector<std::string>& args, std::string err_file)
      : err_file_(std::move(err_file)) {
    pid_ = fork();
    if (pid_ == 0) {
      const int err = open(err_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int null = open("/dev/null", O_WRONLY);
      dup2(err, 2);
      dup2(null, 1);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(RATSLAM_CLI_PATH));
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(RATSLAM_CLI_PATH, argv.data());
      _exit(127);
    }
  }
  ~RatslamChild() {
    if (pid_ > 0 && !status_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  RatslamChild(const RatslamChild&) = delete;
  RatslamChild& operator=(const RatslamChild&) = delete;

  //! True once the child has exited (exit_status() then holds its status).
  bool exited() {
    if (status_) return true;
    int raw = 0;
    if (waitpid(pid_, &raw, WNOHANG) != pid_) return false;
    status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return true;
  }
  //! Waits for the exit; kills the child after `timeout` (status -1 then).
  int wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!exited()) {
      if (std::chrono::steady_clock::now() > end) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        status_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return *status_;
  }
  void terminate() { kill(pid_, SIGTERM); }
  pid_t pid() const { return pid_; }
  int exit_status() const { return status_ ? *status_ : -2; }
  std::string err() const {
    std::ifstream in(err_file_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  std::string err_file_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

}  // namespace ratslam::test
