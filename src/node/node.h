#pragma once
/// @file laflector-node's whole job: one sensor (a live device or a recording)
/// -> its LCM channel SCAN_<name>, paced, with STATUS_<name> once a second and
/// reconnection when a live device goes away.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sensors/scan.h"
#include "sensors/scan_source.h"

namespace lcm {
class LCM;
}

namespace laflector::node {

struct NodeOptions {
  std::string sensor;         ///< sensor name, [a-z0-9_]+ (required)
  std::string lcm_url;        ///< empty = LCM_DEFAULT_URL, else LCM's default udpm (ttl=0)
  std::string channel;        ///< empty = "SCAN_" + sensor
  std::string status_channel; ///< empty = "STATUS_" + sensor
  /// Pacing of recordings by their stamps: 1 = real time, k = k times faster,
  /// 0 = as fast as possible. Live sources are published as they arrive.
  double speed = 1.0;
  double duration_s = 0.0;    ///< stop after this much wall time [s]; 0 = no limit
  int64_t max_scans = 0;      ///< stop after publishing this many scans; 0 = no limit
  double status_period_s = 1.0;  ///< STATUS_<name> period [s]
  /// Live device: when the source fails or stops delivering, reopen it with
  /// exponential backoff instead of ending.
  bool live = false;
  double reconnect_min_s = 0.2;  ///< first backoff [s]
  double reconnect_max_s = 5.0;  ///< backoff cap [s]
  /// Stamp scans with the wall clock at publish time instead of their own stamp.
  bool restamp = false;
  bool quiet = false;         ///< no per-event log lines on stderr
};

/// What happened in one run (also the content of the last STATUS_ message).
struct NodeStats {
  int64_t scans_published = 0;
  int64_t scans_dropped = 0;    ///< invalid scans, non-increasing stamps, source skips
  int64_t beams_no_return = 0;
  int64_t beams_invalid = 0;
  int64_t reconnects = 0;       ///< times a lost live device delivered scans again
  int64_t status_published = 0;
  std::string last_error;
  std::string ended_because;    ///< "end of input", "max scans", "duration", "stop requested"
};

/// Makes (or remakes, after a loss) the scan source. Throws when it cannot.
using SourceFactory = std::function<std::unique_ptr<sensors::ScanSource>()>;

/// Called after each scan is published on SCAN_<name>, with the scan as
/// published (sensor, seq and stamp set) and the node's LCM instance.
/// Hook for per-sensor detections (DETECTIONS_<name>).
using ScanHook = std::function<void(const sensors::Scan& scan, lcm::LCM& lcm)>;

/// What STATUS_<name> reports about the sensor's scans against its
/// reference background (laflector-node --bump-reference).
struct BackgroundCheck {
  double mismatch = -1.0;  ///< sensor_status_t.background_mismatch; -1 unknown
  bool bumped = false;     ///< state BUMPED (while it would otherwise be OK)
  std::string message;     ///< last_error while bumped
};

class Node {
 public:
  /// Throws ConfigError on bad options (sensor name, speed < 0) and
  /// InputError when the LCM URL cannot be opened.
  Node(NodeOptions options, SourceFactory factory);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  void addScanHook(ScanHook hook);
  /// Asked at every STATUS_<name> (from the thread that runs run()).
  void setBackgroundCheck(std::function<BackgroundCheck()> check);
  /// Runs until the input ends, a limit is reached or requestStop(); returns
  /// the totals. A recording that cannot be opened throws InputError.
  NodeStats run();
  /// Safe from any thread and from a signal handler.
  void requestStop() { stop_ = true; }
  lcm::LCM& lcm();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<bool> stop_{false};
};

/// SIGINT/SIGTERM set the flag that globalStopFlag() returns; Node::run()
/// watches it too.
void installStopSignals();
const std::atomic<bool>& globalStopFlag();

}  // namespace laflector::node
