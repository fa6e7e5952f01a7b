/// @file readOdometry(): a recording's odometry (nav_msgs/Odometry, /tf
/// odom -> base, laflector_lcm.odometry_t) and its static transforms.

#include <algorithm>
#include <map>
#include <set>

#include "common/error.h"
#include "common/time.h"
#include "sensors/byte_io.h"
#include "sensors/lcm_log_events.h"
#include "sensors/lcm_odometry_codec.h"
#include "sensors/odometry.h"
#include "sensors/odometry_readers.h"
#include "sensors/recording_sources.h"
#include "sensors/ros1_bag.h"
#include "sensors/ros_laser_scan.h"
#include "sensors/scan_hygiene.h"
#include "sensors/scan_source.h"
#include "sensors/zip_reader.h"

namespace laflector::sensors {
namespace {

using detail::isTfType;
using detail::keepStatic;
using detail::TfOdometry;

std::string stripSlash(std::string s) {
  while (!s.empty() && s.front() == '/') s.erase(s.begin());
  return s;
}

/// Stamps on the chosen clock, stamp order, duplicates counted and dropped,
/// velocities filled from the poses where the source has none.
void finish(OdometryLog& log, Clock clock) {
  for (auto& s : log.samples) {
    const int64_t primary = clock == Clock::kHeaderStamp ? s.header_stamp_ns : s.record_stamp_ns;
    const int64_t other = clock == Clock::kHeaderStamp ? s.record_stamp_ns : s.header_stamp_ns;
    s.stamp_ns = primary != 0 ? primary : other;
  }
  std::stable_sort(log.samples.begin(), log.samples.end(),
                   [](const OdometrySample& a, const OdometrySample& b) { return a.stamp_ns < b.stamp_ns; });
  std::vector<OdometrySample> kept;
  kept.reserve(log.samples.size());
  for (auto& s : log.samples) {
    if (!kept.empty() && kept.back().stamp_ns == s.stamp_ns) {
      log.skips.skip(skip_reason::kDuplicateStamp, "odometry at " + std::to_string(s.stamp_ns) + " ns");
      continue;
    }
    kept.push_back(std::move(s));
  }
  log.samples = std::move(kept);
}

void readRos1(const std::string& path, const OdometryReadOptions& o, OdometryLog& log) {
  detail::MappedFile file(path);
  const uint8_t* data = file.data();
  std::size_t size = file.size();
  std::vector<uint8_t> bytes;
  std::string name = path;
  if (size >= 4 && data[0] == 'P' && data[1] == 'K' && data[2] == 3 && data[3] == 4) {
    UnzipResult z = unzipEntry(data, size, path, ".bag");
    if (!z.problem.empty()) log.skips.skip(skip_reason::kTruncated, path + ": " + z.problem);
    bytes = std::move(z.bytes);
    data = bytes.data();
    size = bytes.size();
    name = path + ":" + z.entry_name;
  }
  ros1::Bag bag(data, size, name, log.skips);
  const std::string want = stripSlash(o.topic);
  std::set<uint32_t> odom_conns, tf_conns, static_conns, scan_conns;
  std::map<std::string, std::string> topic_types;
  for (const auto& [id, c] : bag.connections()) {
    const std::string t = stripSlash(c.topic);
    topic_types[t] = c.type;
    if (isTfType(c.type) && t == "tf_static") static_conns.insert(id);
    if (c.type == kRos1LaserScanType) scan_conns.insert(id);
    if (want.empty() || t != want) continue;
    if (c.type == kRos1OdometryType) odom_conns.insert(id);
    else if (isTfType(c.type)) tf_conns.insert(id);
  }
  if (!want.empty() && odom_conns.empty() && tf_conns.empty()) {
    std::string have;
    for (const auto& [t, type] : topic_types)
      if (type == kRos1OdometryType || isTfType(type)) have += (have.empty() ? "" : ", ") + ("/" + t) + " (" + type + ")";
    throw InputError("ROS 1 bag " + path + ": no nav_msgs/Odometry or tf2_msgs/TFMessage topic '" + o.topic +
                     "' (platform.odometry); odometry topics in it: " + (have.empty() ? "none" : have));
  }
  TfOdometry tf(o);
  std::set<uint32_t> framed;
  std::vector<FrameTransform> tfs;
  for (const auto& m : bag.messages()) {
    const bool is_odom = odom_conns.count(m.conn), is_tf = tf_conns.count(m.conn),
               is_static = static_conns.count(m.conn), is_scan = scan_conns.count(m.conn) && !framed.count(m.conn);
    if (!is_odom && !is_tf && !is_static && !is_scan) continue;
    const ros1::Connection& c = bag.connections().at(m.conn);
    const std::string where = "topic " + c.topic + " message at " + std::to_string(m.time_ns) + " ns";
    const uint8_t* d = nullptr;
    std::size_t n = 0;
    std::string error;
    if (!bag.messageData(m, d, n, error)) {
      log.skips.skip(skip_reason::kCorruptChunk, where + ": " + error);
      continue;
    }
    if (is_scan) {
      Scan s;
      LaserScanExtras extras;
      if (decodeRos1LaserScan(d, n, s, extras, error)) {
        log.scan_frames.emplace_back(c.topic, stripSlash(extras.frame_id));
        framed.insert(m.conn);
      }
      continue;
    }
    if (is_odom) {
      OdometrySample s;
      if (!decodeRos1Odometry(d, n, s, error)) {
        log.skips.skip(skip_reason::kMalformed, where + ": " + error);
        continue;
      }
      s.record_stamp_ns = m.time_ns;
      log.samples.push_back(std::move(s));
      continue;
    }
    if (!decodeRos1Tf(d, n, tfs, error)) {
      log.skips.skip(skip_reason::kMalformed, where + ": " + error);
      continue;
    }
    if (is_static) keepStatic(log.static_transforms, tfs);
    if (is_tf) tf.add(tfs, m.time_ns, log);
  }
  log.source = (odom_conns.empty() ? std::string("tf ") + tf.odom() + " -> platform on /" : "nav_msgs/Odometry on /") +
               want + " of ROS 1 bag " + path;
  if (want.empty()) log.source = "static transforms of ROS 1 bag " + path;
}

void readLcmLog(const std::string& path, const OdometryReadOptions& o, OdometryLog& log) {
  detail::MappedFile file(path);
  const std::string channel = o.topic;
  std::size_t pos = 0;
  LcmLogEvent ev;
  std::string problem;
  LcmLogStatus st;
  std::set<std::string> channels;
  bool found = false;
  laflector_lcm::odometry_t msg{};
  while ((st = nextLcmLogEvent(file.data(), file.size(), pos, ev, problem)) != LcmLogStatus::kEnd) {
    if (st == LcmLogStatus::kTruncated) {
      log.skips.skip(skip_reason::kTruncated, path + ": " + problem);
      continue;
    }
    if (st == LcmLogStatus::kCorrupt) {
      log.skips.skip(skip_reason::kCorruptFile, path + ": " + problem);
      continue;
    }
    channels.insert(ev.channel);
    if (channel.empty() || ev.channel != channel) continue;
    found = true;
    const std::string where = "channel " + ev.channel + " event " + std::to_string(ev.eventnum);
    std::string error;
    OdometrySample s;
    if (!decodeOdometryT(ev.data, ev.size, msg, error) || !fromLcm(msg, s, error)) {
      log.skips.skip(skip_reason::kMalformedLcm, where + ": " + error);
      continue;
    }
    s.record_stamp_ns = utimeToNs(ev.timestamp);
    log.samples.push_back(std::move(s));
  }
  if (!channel.empty() && !found) {
    std::string have;
    for (const auto& c : channels) have += (have.empty() ? "" : ", ") + c;
    throw InputError("LCM log " + path + ": no channel '" + channel +
                     "' of laflector_lcm.odometry_t (platform.odometry); channels in it: " +
                     (have.empty() ? "none" : have));
  }
  log.source = "laflector_lcm.odometry_t on " + channel + " of LCM log " + path;
}

}  // namespace

OdometryLog readOdometry(const std::string& path, const OdometryReadOptions& o) {
  OdometryLog log;
  log.skips = SkipCounter(path);
  log.skips.setQuiet(o.quiet);
  switch (detectFormat(path)) {
    case RecordingFormat::kRos1Bag: readRos1(path, o, log); break;
    case RecordingFormat::kLcmLog: readLcmLog(path, o, log); break;
    case RecordingFormat::kRos2Bag: readRos2Odometry(path, o, log); break;
    case RecordingFormat::kMrptRawlog:
      if (o.topic.empty()) return log;  // no static transforms in rawlogs
      readRawlogOdometry(path, o, log);
      break;
    case RecordingFormat::kUnknown:
      throw InputError(path + ": unknown recording format (no odometry read)");
  }
  finish(log, o.clock);
  if (!o.topic.empty() && log.samples.empty())
    throw InputError(log.source + ": no usable odometry sample (" + log.skips.summary() + ")");
  return log;
}

std::optional<geometry::Pose2> lookupStatic(const std::vector<FrameTransform>& tfs, const std::string& base_in,
                                            const std::string& frame_in) {
  const std::string base = stripSlash(base_in), frame = stripSlash(frame_in);
  // Breadth-first over the links, both directions: T_base_x for each frame reached.
  std::map<std::string, geometry::Pose2> reached{{base, geometry::Pose2()}};
  std::vector<std::string> todo{base};
  while (!todo.empty()) {
    const std::string at = todo.back();
    todo.pop_back();
    if (at == frame) return reached.at(at);
    for (const auto& t : tfs) {
      std::string next;
      geometry::Pose2 T;
      if (t.parent == at) {
        next = t.child;
        T = reached.at(at) * t.T_parent_child;
      } else if (t.child == at) {
        next = t.parent;
        T = reached.at(at) * t.T_parent_child.inverse();
      } else {
        continue;
      }
      if (reached.count(next)) continue;
      reached.emplace(next, T);
      todo.push_back(next);
    }
  }
  return std::nullopt;
}

}  // namespace laflector::sensors
