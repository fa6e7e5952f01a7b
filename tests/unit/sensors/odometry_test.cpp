// Odometry wire formats (ROS 1, CDR, LCM) and readOdometry() over bags and
// LCM logs written with the project's own writers and the real LCM log writer.

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>
#include <sqlite3.h>

#include <fstream>

#include "common/error.h"
#include "recording_fixtures.h"
#include "sensors/lcm_odometry_codec.h"
#include "sensors/lcm_scan_codec.h"
#include "sensors/ros_laser_scan.h"
#include "sensors/odometry.h"
#include "sensors/ros1_bag_writer.h"
#include "testing/test_util.h"

namespace laflector::sensors {
namespace {

OdometrySample sample(int64_t stamp_ns, double x, double y, double yaw) {
  OdometrySample s;
  s.stamp_ns = s.header_stamp_ns = stamp_ns;
  s.record_stamp_ns = stamp_ns + 2000000;
  s.frame_id = "odom";
  s.child_frame_id = "base_link";
  s.T_odom_base = geometry::Pose2(x, y, yaw);
  s.vx_mps = 0.5;
  s.vy_mps = -0.01;
  s.wz_radps = 0.2;
  s.covariance << 0.01, 0.002, 0.0, 0.002, 0.02, 0.0, 0.0, 0.0, 0.003;
  return s;
}

void expectSame(const OdometrySample& a, const OdometrySample& b) {
  EXPECT_EQ(a.header_stamp_ns, b.header_stamp_ns);
  EXPECT_EQ(a.frame_id, b.frame_id);
  EXPECT_EQ(a.child_frame_id, b.child_frame_id);
  EXPECT_NEAR(a.T_odom_base.x, b.T_odom_base.x, 1e-12);
  EXPECT_NEAR(a.T_odom_base.y, b.T_odom_base.y, 1e-12);
  EXPECT_NEAR(a.T_odom_base.yaw, b.T_odom_base.yaw, 1e-12);
  EXPECT_DOUBLE_EQ(a.vx_mps, b.vx_mps);
  EXPECT_DOUBLE_EQ(a.vy_mps, b.vy_mps);
  EXPECT_DOUBLE_EQ(a.wz_radps, b.wz_radps);
  EXPECT_TRUE(a.covariance.isApprox(b.covariance));
}

TEST(OdometryWire, QuaternionYaw) {
  for (double yaw : {0.0, 0.3, -2.0, 3.1, -3.1}) {
    EXPECT_NEAR(yawOfQuaternion(0, 0, std::sin(yaw / 2), std::cos(yaw / 2)), yaw, 1e-12) << yaw;
    // Not normalised: the same yaw.
    EXPECT_NEAR(yawOfQuaternion(0, 0, 3 * std::sin(yaw / 2), 3 * std::cos(yaw / 2)), yaw, 1e-12) << yaw;
  }
}

TEST(OdometryWire, Ros1AndCdrRoundTrip) {
  const OdometrySample s = sample(1234567890123LL, 1.5, -2.25, 2.9);
  OdometrySample back;
  std::string error;
  const auto ros1 = encodeRos1Odometry(s, 7);
  ASSERT_TRUE(decodeRos1Odometry(ros1.data(), ros1.size(), back, error)) << error;
  expectSame(s, back);
  const auto cdr = encodeCdrOdometry(s);
  ASSERT_TRUE(decodeCdrOdometry(cdr.data(), cdr.size(), back, error)) << error;
  expectSame(s, back);
  // nav_msgs/Odometry is 3 x u32 + 2 strings + 85 doubles in ROS 1.
  EXPECT_EQ(ros1.size(), 12 + 4 + 4 + 4 + 9 + 85 * 8u);
}

TEST(OdometryWire, CutAndNonFiniteMessagesAreErrorsNotCrashes) {
  const auto ros1 = encodeRos1Odometry(sample(1, 0, 0, 0), 0);
  OdometrySample back;
  std::string error;
  for (std::size_t n : {std::size_t{0}, std::size_t{5}, std::size_t{30}, ros1.size() - 1}) {
    EXPECT_FALSE(decodeRos1Odometry(ros1.data(), n, back, error)) << n;
    EXPECT_FALSE(error.empty());
  }
  OdometrySample bad = sample(1, std::nan(""), 0, 0);
  bad.T_odom_base.x = std::nan("");
  const auto nan_bytes = encodeRos1Odometry(bad, 0);
  EXPECT_FALSE(decodeRos1Odometry(nan_bytes.data(), nan_bytes.size(), back, error));
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
  const auto cdr = encodeCdrOdometry(sample(1, 0, 0, 0));
  EXPECT_FALSE(decodeCdrOdometry(cdr.data(), cdr.size() / 2, back, error));
}

TEST(OdometryWire, TfRoundTripStripsLeadingSlashes) {
  std::vector<FrameTransform> tfs(2);
  tfs[0] = {5000, "/odom", "base_link", geometry::Pose2(1, 2, 0.5)};
  tfs[1] = {5000, "base_link", "/laser", geometry::Pose2(0.3, 0, -1.0)};
  std::vector<FrameTransform> back;
  std::string error;
  for (bool cdr : {false, true}) {
    const auto bytes = cdr ? encodeCdrTf(tfs) : encodeRos1Tf(tfs);
    ASSERT_TRUE(cdr ? decodeCdrTf(bytes.data(), bytes.size(), back, error)
                    : decodeRos1Tf(bytes.data(), bytes.size(), back, error))
        << error;
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0].parent, "odom");
    EXPECT_EQ(back[1].child, "laser");
    EXPECT_NEAR(back[1].T_parent_child.yaw, -1.0, 1e-12);
    EXPECT_EQ(back[0].stamp_ns, 5000);
    EXPECT_FALSE(cdr ? decodeCdrTf(bytes.data(), bytes.size() - 3, back, error)
                     : decodeRos1Tf(bytes.data(), bytes.size() - 3, back, error));
  }
}

TEST(OdometryWire, LcmRoundTrip) {
  const OdometrySample s = sample(1700000000123456000LL, -4, 3, -1.2);
  const laflector_lcm::odometry_t m = toLcm(s);
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  laflector_lcm::odometry_t d{};
  std::string error;
  ASSERT_TRUE(decodeOdometryT(buf.data(), buf.size(), d, error)) << error;
  OdometrySample back;
  ASSERT_TRUE(fromLcm(d, back, error)) << error;
  expectSame(s, back);
  EXPECT_FALSE(decodeOdometryT(buf.data(), buf.size() - 1, d, error));
  d.yaw = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(fromLcm(d, back, error));
}

TEST(StaticTransforms, ChainsBothWays) {
  std::vector<FrameTransform> tfs;
  tfs.push_back({0, "base_link", "mount", geometry::Pose2(0.5, 0.0, geometry::kPi / 2)});
  tfs.push_back({0, "mount", "laser", geometry::Pose2(0.1, 0.0, 0.0)});
  tfs.push_back({0, "rear_laser", "base_link", geometry::Pose2(0.0, 0.0, geometry::kPi)});
  const auto T = lookupStatic(tfs, "base_link", "/laser");
  ASSERT_TRUE(T);
  EXPECT_NEAR(T->x, 0.5, 1e-12);
  EXPECT_NEAR(T->y, 0.1, 1e-12);
  EXPECT_NEAR(T->yaw, geometry::kPi / 2, 1e-12);
  const auto R = lookupStatic(tfs, "base_link", "rear_laser");  // stored child -> parent
  ASSERT_TRUE(R);
  EXPECT_NEAR(std::abs(R->yaw), geometry::kPi, 1e-12);
  EXPECT_FALSE(lookupStatic(tfs, "base_link", "camera"));
}

class OdometryFiles : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::makeTempDir("odometry_reader"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(OdometryFiles, Ros1BagOdomTfStaticTransformsAndScanFrames) {
  const std::string bag = dir_ + "/robot.bag";
  {
    Ros1BagWriter w(bag);
    w.writeTf("/tf_static", {{0, "base_link", "laser_front", geometry::Pose2(0.3, 0.0, 0.0)}}, 1000);
    for (int k = 0; k < 20; ++k) {
      const int64_t t = 1000000000LL + k * 20000000LL;
      // Written out of stamp order in pairs: the reader sorts by stamp.
      w.writeOdometry("/odom", sample(k % 2 ? t - 20000000LL : t + 20000000LL, 0.01 * k, 0, 0.0));
      w.writeTf("/tf", {{t, "odom", "base_link", geometry::Pose2(0.02 * k, 0.0, 0.01 * k)},
                        {t, "base_link", "wheel", geometry::Pose2(0, 0.2, 0)}},
                t);
      if (k % 5 == 0) w.write("/front/scan", fixtures::makeScan("front", t, k), "laser_front");
    }
    w.writeOdometry("/odom", sample(1000000000LL, 9, 9, 0));  // a duplicated stamp
  }
  OdometryReadOptions o;
  o.topic = "/odom";
  o.quiet = true;
  OdometryLog log = readOdometry(bag, o);
  ASSERT_EQ(log.samples.size(), 20u);
  for (std::size_t i = 1; i < log.samples.size(); ++i) EXPECT_LT(log.samples[i - 1].stamp_ns, log.samples[i].stamp_ns);
  EXPECT_EQ(log.skips.count("duplicated stamp"), 1);
  EXPECT_NE(log.source.find("nav_msgs/Odometry on /odom"), std::string::npos) << log.source;
  ASSERT_EQ(log.static_transforms.size(), 1u);
  EXPECT_EQ(log.static_transforms[0].child, "laser_front");
  ASSERT_EQ(log.scan_frames.size(), 1u);
  EXPECT_EQ(log.scan_frames[0].second, "laser_front");

  o.topic = "tf";  // odom -> the first child of odom (base_link), not base_link -> wheel
  log = readOdometry(bag, o);
  ASSERT_EQ(log.samples.size(), 20u);
  EXPECT_EQ(log.samples[3].child_frame_id, "base_link");
  EXPECT_NEAR(log.samples[3].T_odom_base.x, 0.06, 1e-12);
  EXPECT_NEAR(log.samples[3].T_odom_base.yaw, 0.03, 1e-12);

  // Record time instead of the header stamp.
  o.topic = "/odom";
  o.clock = Clock::kRecordTime;
  log = readOdometry(bag, o);
  EXPECT_EQ(log.samples.front().stamp_ns, log.samples.front().record_stamp_ns);

  o.topic = "/wheel_odom";
  try {
    readOdometry(bag, o);
    FAIL() << "a missing odometry topic must be an error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/wheel_odom"), std::string::npos) << m;
    EXPECT_NE(m.find("/odom (nav_msgs/Odometry)"), std::string::npos) << m;
  }
}

TEST_F(OdometryFiles, LcmLogOdometryChannel) {
  const std::string path = dir_ + "/robot.lcmlog";
  {
    lcm::LogFile log(path, "w");
    int64_t n = 0;
    auto put = [&](const std::string& channel, const std::vector<uint8_t>& b, int64_t utime) {
      lcm::LogEvent ev;
      ev.eventnum = n++;
      ev.timestamp = utime;
      ev.channel = channel;
      ev.datalen = static_cast<int32_t>(b.size());
      ev.data = const_cast<uint8_t*>(b.data());
      log.writeEvent(&ev);
    };
    for (int k = 0; k < 10; ++k) {
      const int64_t t = 2000000000LL + k * 50000000LL;
      const auto m = toLcm(sample(t, 0.1 * k, 0.0, 0.0));
      std::vector<uint8_t> b(static_cast<std::size_t>(m.getEncodedSize()));
      m.encode(b.data(), 0, static_cast<int>(b.size()));
      put(kOdometryChannel, b, t / 1000);
      const auto sm = toLcm(fixtures::makeScan("a", t, k));
      std::vector<uint8_t> sb(static_cast<std::size_t>(sm.getEncodedSize()));
      sm.encode(sb.data(), 0, static_cast<int>(sb.size()));
      put("SCAN_a", sb, t / 1000);
    }
    put(kOdometryChannel, {1, 2, 3}, 1);  // garbage on the channel: counted
  }
  OdometryReadOptions o;
  o.topic = "ODOMETRY";
  o.quiet = true;
  const OdometryLog log = readOdometry(path, o);
  ASSERT_EQ(log.samples.size(), 10u);
  EXPECT_NEAR(log.samples[9].T_odom_base.x, 0.9, 1e-12);
  EXPECT_EQ(log.skips.count("malformed LCM event"), 1);
  o.topic = "ODOM";
  EXPECT_THROW(readOdometry(path, o), InputError);
}

TEST_F(OdometryFiles, Ros2BagOdometryStaticTransformsAndScanFrames) {
  const std::string dir = dir_ + "/ros2";
  std::filesystem::create_directories(dir);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/bag_0.db3").c_str(), &db), SQLITE_OK);
  const char* schema =
      "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
      " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
      " timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
      "INSERT INTO topics VALUES(1, '/scan', 'sensor_msgs/msg/LaserScan', 'cdr', '');"
      "INSERT INTO topics VALUES(2, '/odom', 'nav_msgs/msg/Odometry', 'cdr', '');"
      "INSERT INTO topics VALUES(3, '/tf_static', 'tf2_msgs/msg/TFMessage', 'cdr', '');";
  ASSERT_EQ(sqlite3_exec(db, schema, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)", -1, &st, nullptr);
  auto put = [&](int64_t topic, int64_t t, const std::vector<uint8_t>& data) {
    sqlite3_bind_int64(st, 1, topic);
    sqlite3_bind_int64(st, 2, t);
    sqlite3_bind_blob(st, 3, data.data(), static_cast<int>(data.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(st), SQLITE_DONE);
    sqlite3_reset(st);
  };
  put(3, 5, encodeCdrTf({{5, "base_link", "laser", geometry::Pose2(0.2, -0.1, 0.5)}}));
  for (int k = 0; k < 12; ++k) {
    const int64_t t = 3000000000LL + k * 20000000LL;
    put(2, t + 1000, encodeCdrOdometry(sample(t, 0.02 * k, 0.01 * k, -0.03 * k)));
    if (k % 4 == 0) put(1, t, encodeCdrLaserScan(fixtures::makeScan("scan", t, k), "laser"));
  }
  put(2, 9, {0, 1, 0, 0, 7});  // a cut message: counted
  sqlite3_finalize(st);
  sqlite3_close(db);
  std::ofstream(dir + "/metadata.yaml") << "rosbag2_bagfile_information:\n  version: 6\n  storage_identifier: sqlite3\n"
                                           "  relative_file_paths:\n  - bag_0.db3\n";
  OdometryReadOptions o;
  o.topic = "/odom";
  o.quiet = true;
  const OdometryLog log = readOdometry(dir, o);
  ASSERT_EQ(log.samples.size(), 12u);
  EXPECT_NEAR(log.samples[5].T_odom_base.y, 0.05, 1e-12);
  EXPECT_NEAR(log.samples[5].T_odom_base.yaw, -0.15, 1e-12);
  EXPECT_EQ(log.samples[5].child_frame_id, "base_link");
  EXPECT_EQ(log.samples[5].record_stamp_ns, log.samples[5].header_stamp_ns + 1000);
  EXPECT_EQ(log.skips.count("malformed message"), 1);
  ASSERT_EQ(log.static_transforms.size(), 1u);
  EXPECT_NEAR(log.static_transforms[0].T_parent_child.yaw, 0.5, 1e-12);
  ASSERT_EQ(log.scan_frames.size(), 1u);
  EXPECT_EQ(log.scan_frames[0].second, "laser");
  o.topic = "/wheels";
  EXPECT_THROW(readOdometry(dir, o), InputError);
}

TEST_F(OdometryFiles, RawlogCObservationOdometry) {
  const std::string path = dir_ + "/robot.rawlog";
  {
    mrpt::io::CFileGZOutputStream f(path);
    auto arch = mrpt::serialization::archiveFrom(f);
    for (int k = 0; k < 10; ++k) {
      auto o = mrpt::obs::CObservationOdometry::Create();
      o->sensorLabel = "ODOMETRY";
      // MRPT clock: 100 ns ticks since 1601 (2020-01-01 + k * 0.1 s here).
      o->timestamp = mrpt::Clock::time_point(mrpt::Clock::duration(132223104000000000LL + k * 1000000LL));
      o->odometry = mrpt::poses::CPose2D(0.1 * k, 0.0, 0.02 * k);
      o->hasVelocities = true;
      o->velocityLocal = mrpt::math::TTwist2D(1.0, 0.0, 0.2);
      arch << *o;
    }
  }
  OdometryReadOptions o;
  o.topic = "ODOMETRY";
  o.quiet = true;
  const OdometryLog log = readOdometry(path, o);
  ASSERT_EQ(log.samples.size(), 10u);
  EXPECT_NEAR(log.samples[4].T_odom_base.x, 0.4, 1e-12);
  EXPECT_NEAR(log.samples[4].T_odom_base.yaw, 0.08, 1e-12);
  EXPECT_DOUBLE_EQ(log.samples[4].vx_mps, 1.0);
  EXPECT_EQ(log.samples[1].stamp_ns - log.samples[0].stamp_ns, 100000000);
  o.topic = "WHEELS";
  EXPECT_THROW(readOdometry(path, o), InputError);
}

}  // namespace
}  // namespace laflector::sensors
