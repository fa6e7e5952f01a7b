#pragma once
/// @file Every place scans come from (recordings, LCM, live drivers) is a
/// ScanSource yielding the one Scan model.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/skip_counter.h"
#include "sensors/scan.h"

namespace laflector::sensors {

enum class RecordingFormat { kUnknown, kRos1Bag, kRos2Bag, kMrptRawlog, kLcmLog };

/// "ros1-bag", "ros2-bag", "rawlog", "lcm-log", "unknown".
std::string formatName(RecordingFormat f);
/// Detects the format from the path (a folder with metadata.yaml is a ROS 2
/// bag) and the file's first bytes; kUnknown when it is none of them.
RecordingFormat detectFormat(const std::string& path);

struct SourceOptions {
  Clock clock = Clock::kHeaderStamp;  ///< which stamp becomes Scan::stamp_ns
  /// Topics/channels to read (leading '/' optional); empty = every scan topic.
  std::vector<std::string> topics;
  bool quiet = false;                 ///< no skip log lines (still counted)
};

/// Facts about one topic of a recording, known before reading (where the
/// format has an index) or after reading.
struct TopicInfo {
  std::string topic;
  std::string type;    ///< e.g. "sensor_msgs/LaserScan"
  int64_t messages = -1;  ///< -1 if unknown before reading
};

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  /// Next scan in time order of the recording; false at the end. Bad messages
  /// are skipped and counted in skips(); a broken file throws InputError.
  virtual bool next(Scan& out) = 0;
  /// Human-readable description, e.g. "ROS 1 bag /path/x.bag".
  virtual std::string describe() const = 0;
  /// Scan topics in the recording (may be empty for live sources).
  virtual std::vector<TopicInfo> topics() const { return {}; }
  /// Fraction of the input consumed in [0, 1], for progress bars; -1 if unknown.
  virtual double progress() const { return -1.0; }
  const SkipCounter& skips() const { return skips_; }
  SkipCounter& skips() { return skips_; }
  /// The part of skips() attributed to one topic (for per-sensor summaries);
  /// skips of the file as a whole (truncation) are only in skips().
  const std::map<std::string, int64_t>& skipsByTopic() const { return topic_skips_; }

 protected:
  /// Counts one skip in skips() and against `topic`.
  void skipTopic(const std::string& topic, const std::string& reason, const std::string& detail) {
    skips_.skip(reason, detail);
    ++topic_skips_[topic];
  }

  SkipCounter skips_;
  std::map<std::string, int64_t> topic_skips_;
};

/// Opens any supported recording; throws InputError naming the path when it
/// cannot (missing, unknown format, corrupt header).
std::unique_ptr<ScanSource> openRecording(const std::string& path, const SourceOptions& options = {});

/// Every scan of a recording, in its order (openRecording, read to the end).
std::vector<Scan> readAllScans(const std::string& path, const SourceOptions& options = {});
/// Every scan `source` has left, in its order; what it skips stays counted in
/// source.skips().
std::vector<Scan> readAllScans(ScanSource& source);

}  // namespace laflector::sensors
