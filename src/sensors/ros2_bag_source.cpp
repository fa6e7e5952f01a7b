/// @file ScanSource over a rosbag2 bag: sqlite3 .db3 files listed in
/// metadata.yaml, CDR-serialized sensor_msgs/msg/LaserScan on any topic, in
/// record-time order.

#include <sqlite3.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include "common/error.h"
#include "sensors/recording_sources.h"
#include "sensors/ros_laser_scan.h"
#include "sensors/scan_hygiene.h"
#include "site/site.h"

namespace laflector::sensors {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::string ros2SqliteUri(const std::string& path) {
  std::string uri = "file:";
  for (char c : fs::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#') {
      static const char* hex = "0123456789ABCDEF";
      uri += '%';
      uri += hex[(static_cast<unsigned char>(c) >> 4) & 15];
      uri += hex[static_cast<unsigned char>(c) & 15];
    } else {
      uri += c;
    }
  }
  return uri + "?immutable=1";
}

namespace {

struct Db {
  std::string path;
  sqlite3* db = nullptr;
  std::map<int64_t, std::string> scan_topic_by_id;
};

class Ros2BagSource : public ScanSource {
 public:
  Ros2BagSource(const std::string& path, const SourceOptions& options) : path_(path), hygiene_(options.clock) {
    skips_ = SkipCounter(path);
    skips_.setQuiet(options.quiet);
    std::vector<std::string> files = ros2DbFiles(path);
    std::map<std::string, int64_t> counts;
    std::vector<std::string> scan_topics;
    for (const auto& f : files) {
      Db d;
      d.path = f;
      if (sqlite3_open_v2(ros2SqliteUri(f).c_str(), &d.db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr) !=
          SQLITE_OK) {
        const std::string msg = d.db ? sqlite3_errmsg(d.db) : "out of memory";
        sqlite3_close(d.db);
        closeAll();
        throw InputError(f + ": cannot open the rosbag2 database (" + msg + ")");
      }
      dbs_.push_back(d);
      Db& db = dbs_.back();
      sqlite3_stmt* st = prepare(db, "SELECT id, name, type, serialization_format FROM topics");
      while (sqlite3_step(st) == SQLITE_ROW) {
        const int64_t id = sqlite3_column_int64(st, 0);
        const std::string name = text(st, 1), type = text(st, 2), ser = text(st, 3);
        if (type != kRos2LaserScanType) continue;
        if (ser != "cdr") {
          skips_.skip(skip_reason::kMalformed, f + ": topic " + name + " uses serialization '" + ser +
                                                   "', not cdr; its messages are not read");
          continue;
        }
        db.scan_topic_by_id[id] = name;
        if (!counts.count(name)) {
          counts[name] = 0;
          scan_topics.push_back(name);
        }
      }
      sqlite3_finalize(st);
      st = prepare(db, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
      int rc;
      while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
        const auto it = db.scan_topic_by_id.find(sqlite3_column_int64(st, 0));
        if (it != db.scan_topic_by_id.end()) counts[it->second] += sqlite3_column_int64(st, 1);
      }
      sqlite3_finalize(st);
      if (rc != SQLITE_DONE) {
        const std::string msg = sqlite3_errmsg(db.db);
        closeAll();
        throw InputError(f + ": the rosbag2 database is corrupt (" + msg + ")");
      }
    }
    try {
      selected_ = selectTopics(scan_topics, options.topics, "ROS 2 bag " + path);
    } catch (...) {
      closeAll();
      throw;
    }
    for (const auto& t : scan_topics) {
      topics_.push_back({t, kRos2LaserScanType, counts[t]});
      if (selected_.count(t)) total_ += counts[t];
    }
  }

  ~Ros2BagSource() override { closeAll(); }

  bool next(Scan& out) override {
    while (cur_ < dbs_.size()) {
      Db& db = dbs_[cur_];
      if (!stmt_) {
        std::string ids;
        for (const auto& [id, name] : db.scan_topic_by_id) {
          if (selected_.count(name)) ids += (ids.empty() ? "" : ",") + std::to_string(id);
        }
        if (ids.empty()) {
          ++cur_;
          continue;
        }
        stmt_ = prepare(db, "SELECT timestamp, topic_id, data FROM messages WHERE topic_id IN (" + ids +
                                ") ORDER BY timestamp, id");
      }
      const int rc = sqlite3_step(stmt_);
      if (rc != SQLITE_ROW) {
        if (rc != SQLITE_DONE) {
          skips_.skip(skip_reason::kCorruptFile,
                      db.path + ": reading stopped (" + std::string(sqlite3_errmsg(db.db)) + ")");
        }
        sqlite3_finalize(stmt_);
        stmt_ = nullptr;
        ++cur_;
        continue;
      }
      ++done_;
      const int64_t t = sqlite3_column_int64(stmt_, 0);
      const std::string& topic = db.scan_topic_by_id.at(sqlite3_column_int64(stmt_, 1));
      const auto* blob = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, 2));
      const auto n = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, 2));
      const std::string where = "topic " + topic + " message at " + std::to_string(t) + " ns";
      std::string error;
      if (!decodeCdrLaserScan(blob, blob ? n : 0, out, extras_, error)) {
        skipTopic(topic, skip_reason::kMalformed, where + ": " + error);
        continue;
      }
      out.topic = topic;
      out.sensor = site::sensorNameFromTopic(topic);
      out.record_stamp_ns = t;
      std::string reason, detail;
      if (!hygiene_.accept(out, reason, detail)) {
        skipTopic(topic, reason, where + ": " + detail);
        continue;
      }
      return true;
    }
    return false;
  }

  std::string describe() const override { return "ROS 2 bag " + path_; }
  std::vector<TopicInfo> topics() const override { return topics_; }
  double progress() const override {
    return total_ <= 0 ? 1.0 : std::min(1.0, static_cast<double>(done_) / static_cast<double>(total_));
  }

 private:
  static std::string text(sqlite3_stmt* st, int col) {
    const auto* p = sqlite3_column_text(st, col);
    return p ? reinterpret_cast<const char*>(p) : "";
  }

  sqlite3_stmt* prepare(Db& db, const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db.db, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      const std::string msg = sqlite3_errmsg(db.db);
      const std::string p = db.path;
      closeAll();
      throw InputError(p + ": not a readable rosbag2 sqlite3 database (" + msg + ")");
    }
    return st;
  }

  void closeAll() {
    if (stmt_) sqlite3_finalize(stmt_);
    stmt_ = nullptr;
    for (auto& d : dbs_) sqlite3_close(d.db);
    dbs_.clear();
  }

  std::string path_;
  std::vector<Db> dbs_;
  std::set<std::string> selected_;
  std::vector<TopicInfo> topics_;
  std::size_t cur_ = 0;
  sqlite3_stmt* stmt_ = nullptr;
  int64_t total_ = 0, done_ = 0;
  ScanHygiene hygiene_;
  LaserScanExtras extras_;
};

}  // namespace

/// The .db3 files of the bag, checking metadata.yaml where there is one.
std::vector<std::string> ros2DbFiles(const std::string& path) {
  std::error_code ec;
  fs::path dir = fs::is_directory(path, ec) ? fs::path(path) : fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const fs::path meta = dir / "metadata.yaml";
  std::vector<std::string> files;
  if (fs::exists(meta, ec)) {
    YAML::Node info;
    try {
      info = YAML::LoadFile(meta.string())["rosbag2_bagfile_information"];
    } catch (const YAML::Exception& e) {
      throw InputError(meta.string() + ": not valid YAML (" + e.what() + ")");
    }
    if (!info || !info.IsMap()) {
      throw InputError(meta.string() + ": no 'rosbag2_bagfile_information' mapping");
    }
    try {
      const std::string comp = info["compression_format"] ? info["compression_format"].as<std::string>() : "";
      if (!comp.empty()) {
        const std::string mode = info["compression_mode"] ? info["compression_mode"].as<std::string>() : "";
        throw InputError(meta.string() + ": compressed rosbag2 (compression_format '" + comp + "', mode '" +
                         mode + "') is not supported; decompress it first (ros2 bag decompress)");
      }
      const std::string storage =
          info["storage_identifier"] ? info["storage_identifier"].as<std::string>() : "sqlite3";
      if (storage != "sqlite3") {
        throw InputError(meta.string() + ": storage '" + storage + "' is not supported (only sqlite3)");
      }
      if (info["relative_file_paths"]) {
        for (const auto& n : info["relative_file_paths"]) files.push_back((dir / n.as<std::string>()).string());
      }
    } catch (const YAML::Exception& e) {
      throw InputError(meta.string() + ": unexpected content (" + e.what() + ")");
    }
    if (!fs::is_directory(path, ec)) files = {path};
  } else if (fs::is_directory(path, ec)) {
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".db3") files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
  } else {
    files = {path};
  }
  if (files.empty()) throw InputError(path + ": the ROS 2 bag lists no .db3 files");
  for (const auto& f : files) {
    if (!fs::is_regular_file(f, ec)) {
      throw InputError(f + ": missing (listed in " + meta.string() + ")");
    }
  }
  return files;
}

std::unique_ptr<ScanSource> openRos2Bag(const std::string& path, const SourceOptions& options) {
  return std::make_unique<Ros2BagSource>(path, options);
}

}  // namespace laflector::sensors
