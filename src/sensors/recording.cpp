/// @file Format detection and the openRecording() dispatch.

#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "sensors/lcm_log_events.h"
#include "sensors/recording_sources.h"
#include "sensors/scan_source.h"

namespace laflector::sensors {

namespace fs = std::filesystem;

std::string formatName(RecordingFormat f) {
  switch (f) {
    case RecordingFormat::kRos1Bag: return "ros1-bag";
    case RecordingFormat::kRos2Bag: return "ros2-bag";
    case RecordingFormat::kMrptRawlog: return "rawlog";
    case RecordingFormat::kLcmLog: return "lcm-log";
    case RecordingFormat::kUnknown: break;
  }
  return "unknown";
}

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

RecordingFormat detectFormat(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (fs::exists(fs::path(path) / "metadata.yaml", ec)) return RecordingFormat::kRos2Bag;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      if (e.path().extension() == ".db3") return RecordingFormat::kRos2Bag;
    }
    return RecordingFormat::kUnknown;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return RecordingFormat::kUnknown;
  unsigned char head[16] = {0};
  in.read(reinterpret_cast<char*>(head), sizeof(head));
  const std::size_t n = static_cast<std::size_t>(in.gcount());
  if (n >= 9 && std::memcmp(head, "#ROSBAG V", 9) == 0) return RecordingFormat::kRos1Bag;
  if (n >= 4 && head[0] == 'P' && head[1] == 'K' && head[2] == 3 && head[3] == 4) {
    return RecordingFormat::kRos1Bag;  // a zipped bag; the reader checks the entry
  }
  if (n >= 4 && ((uint32_t{head[0]} << 24) | (uint32_t{head[1]} << 16) | (uint32_t{head[2]} << 8) | head[3]) ==
                    kLcmLogSync) {
    return RecordingFormat::kLcmLog;
  }
  if (n >= 16 && std::memcmp(head, "SQLite format 3", 15) == 0) return RecordingFormat::kRos2Bag;
  // MRPT rawlogs are MRPT archives, usually gzip-compressed: go by the name.
  if (endsWith(path, ".rawlog") || endsWith(path, ".rawlog.gz")) return RecordingFormat::kMrptRawlog;
  return RecordingFormat::kUnknown;
}

std::unique_ptr<ScanSource> openRecording(const std::string& path, const SourceOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path + ": no such file or folder");
  switch (detectFormat(path)) {
    case RecordingFormat::kRos1Bag: return openRos1Bag(path, options);
    case RecordingFormat::kRos2Bag: return openRos2Bag(path, options);
    case RecordingFormat::kMrptRawlog: return openRawlog(path, options);
    case RecordingFormat::kLcmLog: return openLcmLog(path, options);
    case RecordingFormat::kUnknown: break;
  }
  throw InputError(path + ": unknown recording format (expected a ROS 1 bag, a ROS 2 bag folder, "
                          "an MRPT .rawlog or an LCM log)");
}

std::vector<Scan> readAllScans(ScanSource& source) {
  std::vector<Scan> out;
  Scan s;
  while (source.next(s)) out.push_back(s);
  return out;
}

std::vector<Scan> readAllScans(const std::string& path, const SourceOptions& options) {
  return readAllScans(*openRecording(path, options));
}

}  // namespace laflector::sensors
