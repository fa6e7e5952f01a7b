#pragma once
/// @file A background process for tests that run several apps at once (a
/// tracker, nodes, lcm-logger): started in its own process group, so that
/// stopping it also stops whatever its shell started; stopped (SIGKILL to the
/// group) by the destructor whatever happened to the test.

#include <sys/types.h>

#include <string>

namespace laflector::testing {

class BackgroundProcess {
 public:
  /// Runs `command` with /bin/sh -c, stdout and stderr into `log_path`.
  /// Throws std::runtime_error when it cannot be started.
  BackgroundProcess(const std::string& command, const std::string& log_path);
  ~BackgroundProcess();
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  /// Waits up to timeout_s for the exit; its exit code, 128 + signal when a
  /// signal ended it, or -1 when it still runs.
  int wait(double timeout_s);
  /// Sends `sig` to the whole group, then waits up to grace_s; SIGKILL after
  /// that. Returns the exit code as wait() does.
  int stop(int sig, double grace_s = 5.0);
  /// What the process wrote so far.
  std::string output() const;

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
  bool reaped_ = false;
  std::string log_path_;
};

}  // namespace laflector::testing
