/// @file readOdometry() of a rosbag2: nav_msgs/msg/Odometry or /tf
/// (tf2_msgs/msg/TFMessage) on the named topic, /tf_static, and the frame
/// of each LaserScan topic, CDR-decoded.

#include <sqlite3.h>

#include <map>
#include <set>

#include "common/error.h"
#include "sensors/odometry_readers.h"
#include "sensors/recording_sources.h"
#include "sensors/ros_laser_scan.h"
#include "sensors/scan_hygiene.h"

namespace laflector::sensors {

void readRos2Odometry(const std::string& path, const OdometryReadOptions& o, OdometryLog& log) {
  const std::string want = detail::stripSlashOdo(o.topic);
  detail::TfOdometry tf(o);
  bool odom_type = false, found = false;
  std::map<std::string, std::string> types;
  for (const auto& f : ros2DbFiles(path)) {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(ros2SqliteUri(f).c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) != SQLITE_OK) {
      const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
      sqlite3_close(db);
      throw InputError(f + ": cannot open the rosbag2 database (" + msg + ")");
    }
    struct Closer {
      sqlite3* db;
      ~Closer() { sqlite3_close(db); }
    } closer{db};
    auto prepare = [&](const std::string& sql) {
      sqlite3_stmt* st = nullptr;
      if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK)
        throw InputError(f + ": not a readable rosbag2 sqlite3 database (" + sqlite3_errmsg(db) + ")");
      return st;
    };
    enum Kind { kOdom, kTf, kStatic, kScan };
    std::map<int64_t, std::pair<Kind, std::string>> wanted;
    sqlite3_stmt* st = prepare("SELECT id, name, type, serialization_format FROM topics");
    while (sqlite3_step(st) == SQLITE_ROW) {
      const int64_t id = sqlite3_column_int64(st, 0);
      const auto* n = sqlite3_column_text(st, 1);
      const auto* t = sqlite3_column_text(st, 2);
      const auto* s = sqlite3_column_text(st, 3);
      const std::string name = n ? reinterpret_cast<const char*>(n) : "", type = t ? reinterpret_cast<const char*>(t) : "",
                        ser = s ? reinterpret_cast<const char*>(s) : "";
      const std::string stripped = detail::stripSlashOdo(name);
      types[stripped] = type;
      if (ser != "cdr") continue;
      if (type == kRos2TfType && stripped == "tf_static") wanted[id] = {kStatic, name};
      if (type == kRos2LaserScanType) wanted[id] = {kScan, name};
      if (!want.empty() && stripped == want) {
        if (type == kRos2OdometryType) wanted[id] = {kOdom, name}, odom_type = true, found = true;
        else if (type == kRos2TfType) wanted[id] = {kTf, name}, found = true;
      }
    }
    sqlite3_finalize(st);
    if (wanted.empty()) continue;
    std::string ids;
    for (const auto& [id, k] : wanted) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    st = prepare("SELECT timestamp, topic_id, data FROM messages WHERE topic_id IN (" + ids + ") ORDER BY timestamp, id");
    std::set<int64_t> framed;
    std::vector<FrameTransform> tfs;
    int rc;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      const int64_t t = sqlite3_column_int64(st, 0);
      const int64_t id = sqlite3_column_int64(st, 1);
      const auto* blob = static_cast<const uint8_t*>(sqlite3_column_blob(st, 2));
      const auto size = blob ? static_cast<std::size_t>(sqlite3_column_bytes(st, 2)) : 0;
      const auto& [kind, name] = wanted.at(id);
      const std::string where = "topic " + name + " message at " + std::to_string(t) + " ns";
      std::string error;
      if (kind == kScan) {
        if (framed.count(id)) continue;
        Scan s;
        LaserScanExtras extras;
        if (decodeCdrLaserScan(blob, size, s, extras, error)) {
          log.scan_frames.emplace_back(name, detail::stripSlashOdo(extras.frame_id));
          framed.insert(id);
        }
        continue;
      }
      if (kind == kOdom) {
        OdometrySample s;
        if (!decodeCdrOdometry(blob, size, s, error)) {
          log.skips.skip(skip_reason::kMalformed, where + ": " + error);
          continue;
        }
        s.record_stamp_ns = t;
        log.samples.push_back(std::move(s));
        continue;
      }
      if (!decodeCdrTf(blob, size, tfs, error)) {
        log.skips.skip(skip_reason::kMalformed, where + ": " + error);
        continue;
      }
      if (kind == kStatic) detail::keepStatic(log.static_transforms, tfs);
      else tf.add(tfs, t, log);
    }
    if (rc != SQLITE_DONE) log.skips.skip(skip_reason::kCorruptFile, f + ": reading stopped (" + sqlite3_errmsg(db) + ")");
    sqlite3_finalize(st);
  }
  if (!want.empty() && !found) {
    std::string have;
    for (const auto& [t, type] : types)
      if (type == kRos2OdometryType || detail::isTfType(type)) have += (have.empty() ? "" : ", ") + ("/" + t) + " (" + type + ")";
    throw InputError("ROS 2 bag " + path + ": no nav_msgs/msg/Odometry or tf2_msgs/msg/TFMessage topic '" + o.topic +
                     "' (platform.odometry); odometry topics in it: " + (have.empty() ? "none" : have));
  }
  log.source = want.empty() ? "static transforms of ROS 2 bag " + path
               : (odom_type ? "nav_msgs/msg/Odometry on /" : "tf " + tf.odom() + " -> platform on /") + want +
                     " of ROS 2 bag " + path;
}

}  // namespace laflector::sensors
