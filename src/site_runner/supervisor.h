#pragma once
/// @file Keeps a set of child processes up: starts each, restarts one that
/// dies with exponential backoff (reported on the log and in the status),
/// and stops them all cleanly (SIGTERM, then SIGKILL after a grace period).
/// Children get their own process group and SIGTERM when the supervisor
/// itself dies (PR_SET_PDEATHSIG), so none is left orphaned.

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "site_runner/site_plan.h"

namespace laflector::site_runner {

struct SupervisorOptions {
  double restart_initial_s = 0.25;  ///< first backoff after a child dies
  double restart_max_s = 30.0;      ///< backoff cap (doubles each time it dies again soon)
  double stable_s = 10.0;           ///< a child up this long is healthy again: backoff back to initial
  double stop_grace_s = 5.0;        ///< SIGTERM, then SIGKILL after this long
  double status_interval_s = 10.0;  ///< a status line this often (0 = only on changes)
  std::string log_dir;              ///< each child's stdout/stderr appended to <log_dir>/<name>.log; "" = inherited
  std::string status_file;          ///< JSON status rewritten on every change and every second; "" = none
};

struct ChildStatus {
  std::string name;
  enum class State { kRunning, kWaiting, kDone } state = State::kWaiting;
  pid_t pid = -1;           ///< while running
  int restarts = 0;         ///< starts after the first
  double up_s = 0;          ///< time since the current start (running)
  std::string last_exit;    ///< "exit 1", "signal 9 (Killed)", ...
};

class Supervisor {
 public:
  Supervisor(std::vector<ChildSpec> children, SupervisorOptions options, std::ostream& log);
  ~Supervisor();  ///< stops whatever still runs
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Starts every child, then supervises until `stop` is set, `duration_s`
  /// (> 0) passes, or every child is done; then stops them all. Returns 0,
  /// or 1 when a child could not be kept up (never: it keeps trying).
  int run(const std::atomic<bool>& stop, double duration_s = 0.0);
  std::vector<ChildStatus> status() const;
  /// "node_a up 12 s, tracker up 3 s (restarts 1), report ended" on one line.
  std::string statusLine() const;

 private:
  struct Child;
  void start(Child& c);
  void reap(Child& c, int wait_status);
  void stopAll();
  void writeStatusFile() const;

  std::vector<Child> children_;
  SupervisorOptions options_;
  std::ostream& log_;
};

}  // namespace laflector::site_runner
