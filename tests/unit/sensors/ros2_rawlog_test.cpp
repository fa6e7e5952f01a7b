#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/error.h"
#include "recording_fixtures.h"
#include "sensors/rawlog.h"
#include "sensors/ros_laser_scan.h"
#include "sensors/scan_hygiene.h"
#include "sensors/scan_source.h"
#include "testing/test_util.h"

namespace laflector::sensors {
namespace {

using fixtures::makeScan;
namespace fs = std::filesystem;

struct Ros2Message {
  int64_t topic_id;
  int64_t timestamp;
  std::vector<uint8_t> data;
};

/// A rosbag2 folder (schema as rosbag2 writes it, version 6 metadata).
std::string writeRos2Bag(const std::string& dir, const std::vector<Ros2Message>& msgs,
                         const std::string& compression = "") {
  fs::create_directories(dir);
  const std::string db_path = dir + "/bag_0.db3";
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(db_path.c_str(), &db), SQLITE_OK);
  const char* schema =
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
      " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
      " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
      "INSERT INTO topics VALUES(1, '/scan', 'sensor_msgs/msg/LaserScan', 'cdr', '');"
      "INSERT INTO topics VALUES(2, '/tf', 'tf2_msgs/msg/TFMessage', 'cdr', '');"
      "INSERT INTO topics VALUES(3, 'rear/scan', 'sensor_msgs/msg/LaserScan', 'cdr', '');";
  EXPECT_EQ(sqlite3_exec(db, schema, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", -1, &st, nullptr);
  for (const auto& m : msgs) {
    sqlite3_bind_int64(st, 1, m.topic_id);
    sqlite3_bind_int64(st, 2, m.timestamp);
    sqlite3_bind_blob(st, 3, m.data.data(), static_cast<int>(m.data.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_reset(st);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  std::ofstream meta(dir + "/metadata.yaml");
  meta << "rosbag2_bagfile_information:\n  version: 6\n  storage_identifier: sqlite3\n"
       << "  compression_format: '" << compression << "'\n  compression_mode: '" << (compression.empty() ? "" : "FILE")
       << "'\n  relative_file_paths:\n  - bag_0.db3\n  message_count: " << msgs.size() << "\n";
  return dir;
}

TEST(Ros2Bag, CdrRoundTripExactInRecordTimeOrderAcrossTopics) {
  const std::string dir = testing::makeTempDir("ros2bag") + "/bag";
  std::vector<Ros2Message> msgs;
  std::vector<Scan> want;
  for (int k = 0; k < 12; ++k) {
    const int64_t t = 1700000000000000000LL + k * 50000000LL;
    Scan s = makeScan("scan", t, k, 30, k % 2 == 0);
    // Inserted out of time order on purpose: the reader orders by timestamp.
    msgs.push_back({k % 3 == 0 ? 3 : 1, t + 2000, encodeCdrLaserScan(s, "laser")});
    want.push_back(s);
  }
  msgs.push_back({2, 1700000000000000001LL, {0, 1, 0, 0, 1, 2, 3, 4}});
  std::swap(msgs[2], msgs[7]);
  writeRos2Bag(dir, msgs);
  EXPECT_EQ(detectFormat(dir), RecordingFormat::kRos2Bag);
  auto src = openRecording(dir);
  ASSERT_EQ(src->topics().size(), 2u);
  const auto got = readAllScans(*src);
  ASSERT_EQ(got.size(), 12u);
  EXPECT_EQ(src->skips().total(), 0);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].header_stamp_ns, want[i].header_stamp_ns);
    EXPECT_EQ(got[i].record_stamp_ns, want[i].header_stamp_ns + 2000);
    EXPECT_EQ(got[i].topic, i % 3 == 0 ? "rear/scan" : "/scan");
    EXPECT_EQ(got[i].sensor, i % 3 == 0 ? "rear_scan" : "scan");
    EXPECT_EQ(got[i].ranges_m, want[i].ranges_m);
    EXPECT_EQ(got[i].intensities, want[i].intensities);
    EXPECT_EQ(got[i].angle_increment_rad, want[i].angle_increment_rad);
    EXPECT_EQ(got[i].range_min_m, want[i].range_min_m);
  }
  SourceOptions opt;
  opt.topics = {"rear/scan"};
  opt.clock = Clock::kRecordTime;
  const auto rear = readAllScans(dir + "/bag_0.db3", opt);
  ASSERT_EQ(rear.size(), 4u);
  EXPECT_EQ(rear[1].stamp_ns, want[3].header_stamp_ns + 2000);
}

TEST(Ros2Bag, BadMessagesAreCountedSkips) {
  const std::string dir = testing::makeTempDir("ros2bag") + "/bag";
  std::vector<Ros2Message> msgs;
  int64_t t = 1700000000000000000LL;
  auto add = [&](const Scan& s) { msgs.push_back({1, t, encodeCdrLaserScan(s, "laser")}); t += 1000; };
  add(makeScan("scan", 1000, 0));
  Scan mismatch = makeScan("scan", 2000, 1);
  mismatch.intensities.resize(5);
  add(mismatch);  // ranges/intensities length mismatch
  std::vector<uint8_t> cut = encodeCdrLaserScan(makeScan("scan", 3000, 2), "laser");
  cut.resize(cut.size() - 30);
  msgs.push_back({1, t++, cut});  // ranges run past the message
  add(makeScan("scan", 3000, 3));
  add(makeScan("scan", 3000, 4));  // duplicated stamp
  add(makeScan("scan", 2500, 5));  // out of order
  Scan neg = makeScan("scan", 4000, 6);
  neg.ranges_m = {std::nanf(""), std::numeric_limits<float>::infinity(), 0.0f, -2.0f, 99.0f, 0.01f, 5.0f, 6.0f};
  neg.intensities.clear();
  add(neg);
  writeRos2Bag(dir, msgs);
  SourceOptions opt;
  opt.quiet = true;
  auto src = openRecording(dir, opt);
  const auto got = readAllScans(*src);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(src->skips().count(skip_reason::kLengthMismatch), 1);
  EXPECT_EQ(src->skips().count(skip_reason::kMalformed), 1);
  EXPECT_EQ(src->skips().count(skip_reason::kDuplicateStamp), 1);
  EXPECT_EQ(src->skips().count(skip_reason::kOutOfOrder), 1);
  EXPECT_EQ(src->skipsByTopic().at("/scan"), 4);
  const BeamCounts c = countBeams(got[2]);
  EXPECT_EQ(c.returns, 2);
  EXPECT_EQ(c.no_return, 5);
  EXPECT_EQ(c.invalid, 1);
}

TEST(Ros2Bag, MissingCorruptAndCompressedBagsAreClearErrors) {
  const std::string base = testing::makeTempDir("ros2bag");
  auto expectError = [](const std::string& path, const std::string& needle) {
    try {
      openRecording(path);
      ADD_FAILURE() << path << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::vector<Ros2Message> one = {{1, 5, encodeCdrLaserScan(makeScan("scan", 5, 0), "l")}};
  // Missing .db3.
  const std::string missing = writeRos2Bag(base + "/missing", one);
  fs::remove(missing + "/bag_0.db3");
  expectError(missing, "bag_0.db3: missing");
  // Corrupt .db3 (garbage bytes where the database was).
  const std::string corrupt = writeRos2Bag(base + "/corrupt", one);
  {
    std::ofstream f(corrupt + "/bag_0.db3", std::ios::trunc | std::ios::binary);
    f << std::string(8192, 'x');
  }
  expectError(corrupt, "bag_0.db3");
  // A database cut in half.
  const std::string half = writeRos2Bag(base + "/half", one);
  {
    auto b = fixtures::readBytes(half + "/bag_0.db3");
    fixtures::writeBytes(half + "/bag_0.db3", b, b.size() / 2);
  }
  try {
    auto src = openRecording(half);
    SourceOptions q;
    readAllScans(*src);
    EXPECT_LE(src->skips().total(), 1);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bag_0.db3"), std::string::npos) << e.what();
  }
  // Compressed bag.
  const std::string zstd = writeRos2Bag(base + "/zstd", one, "zstd");
  expectError(zstd, "compressed rosbag2");
  // Unknown topic.
  const std::string ok = writeRos2Bag(base + "/ok", one);
  SourceOptions opt;
  opt.topics = {"/front"};
  try {
    openRecording(ok, opt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'/front' not found; scan topics in it: /scan, rear/scan"),
              std::string::npos)
        << e.what();
  }
}

TEST(CdrLaserScan, DecoderRejectsEveryTruncation) {
  const std::vector<uint8_t> b = encodeCdrLaserScan(makeScan("x", 123456789, 3, 7), "frame");
  Scan s;
  LaserScanExtras ex;
  std::string err;
  ASSERT_TRUE(decodeCdrLaserScan(b.data(), b.size(), s, ex, err)) << err;
  EXPECT_EQ(ex.frame_id, "frame");
  EXPECT_EQ(s.header_stamp_ns, 123456789);
  for (std::size_t n = 0; n + 1 < b.size(); ++n) {
    // Up to 3 bytes of a final pad may be cut; anything more must fail.
    if (n + 4 > b.size()) continue;
    EXPECT_FALSE(decodeCdrLaserScan(b.data(), n, s, ex, err)) << n;
  }
}

// ---- MRPT rawlog ----

TEST(Rawlog, WriterThenReaderIsExactIncludingNegativeAndAsymmetricFans) {
  const std::string dir = testing::makeTempDir("rawlog");
  const std::string path = dir + "/x.rawlog";
  std::vector<Scan> want;
  for (int k = 0; k < 6; ++k) {
    Scan s = makeScan(k % 2 ? "back" : "front", 1600000000123456700LL + k * 100000000LL, k, 181, true);
    s.range_min_m = 0.0f;  // MRPT stores no range_min
    if (k % 2) {
      s.angle_min_rad = 2.356194496154785f;  // +135 deg, clockwise
      s.angle_increment_rad = -0.008726646192371845f;
    } else {
      s.angle_min_rad = -0.3f;  // asymmetric fan
      s.angle_increment_rad = 0.0061359f;
    }
    s.ranges_m[3] = std::numeric_limits<float>::infinity();
    s.ranges_m[4] = 0.0f;
    s.ranges_m[5] = std::nanf("");
    s.ranges_m[6] = 50.0f;  // beyond range_max
    want.push_back(s);
  }
  {
    RawlogWriter w(path);
    for (const auto& s : want) w.write(s);
  }
  EXPECT_EQ(detectFormat(path), RecordingFormat::kMrptRawlog);
  auto src = openRecording(path);
  ASSERT_EQ(src->topics().size(), 2u);
  const auto got = readAllScans(*src);
  ASSERT_EQ(got.size(), want.size());
  EXPECT_EQ(src->skips().total(), 0);
  for (std::size_t k = 0; k < got.size(); ++k) {
    const Scan& a = got[k];
    const Scan& b = want[k];
    EXPECT_EQ(a.topic, b.sensor);
    EXPECT_EQ(a.sensor, b.sensor);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_EQ(a.range_max_m, b.range_max_m);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(a.angle(i), b.angle(i), 1e-6) << k << " beam " << i;
      if (std::isnan(b.ranges_m[i])) {
        EXPECT_TRUE(std::isnan(a.ranges_m[i]));
      } else {
        EXPECT_EQ(a.ranges_m[i], b.ranges_m[i]) << k << " beam " << i;
      }
    }
    EXPECT_EQ(a.intensities, b.intensities);  // integers survive MRPT's int32 intensities
  }
  SourceOptions opt;
  opt.topics = {"back"};
  EXPECT_EQ(readAllScans(path, opt).size(), 3u);
  opt.topics = {"side"};
  EXPECT_THROW(openRecording(path, opt), InputError);
}

TEST(Rawlog, CorruptOrTruncatedRawlogKeepsWhatCameBefore) {
  const std::string dir = testing::makeTempDir("rawlog");
  const std::string path = dir + "/plain.rawlog";
  {
    RawlogWriter w(path, /*compress=*/false);
    for (int k = 0; k < 10; ++k) {
      Scan s = makeScan("front", 1000000000LL + k * 100000000LL, k, 100, false);
      s.range_min_m = 0.0f;
      w.write(s);
    }
  }
  const auto bytes = fixtures::readBytes(path);
  const std::string cut = dir + "/cut.rawlog";
  fixtures::writeBytes(cut, bytes, bytes.size() * 55 / 100);
  SourceOptions opt;
  opt.quiet = true;
  auto src = openRecording(cut, opt);
  const std::size_t n = readAllScans(*src).size();
  EXPECT_GE(n, 4u);
  EXPECT_LE(n, 6u);
  EXPECT_EQ(src->skips().total(), 1) << src->skips().summary();
  std::vector<uint8_t> bad = bytes;
  for (std::size_t i = bytes.size() / 2; i < bytes.size() / 2 + 16; ++i) bad[i] = 0xff;
  const std::string corrupt = dir + "/corrupt.rawlog";
  fixtures::writeBytes(corrupt, bad);
  auto src2 = openRecording(corrupt, opt);
  const std::size_t m = readAllScans(*src2).size();
  EXPECT_GE(m, 4u);  // the observations before the damage
  EXPECT_LT(m, 10u);
  EXPECT_EQ(src2->skips().count(skip_reason::kCorruptFile), 1);
}

}  // namespace
}  // namespace laflector::sensors
