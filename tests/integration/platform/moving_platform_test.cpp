// A sensor on a moving platform, end to end through laflector-tracker: a
// robot drives an arc with wheel odometry (/odom at 50 Hz) and its laser
// mounted by /tf_static, a person walks ahead of it. Its poses come out at
// every scan stamp, and the person's track is in the site frame. A parked
// platform gives, byte for byte, the static site's tracks.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "common/csv.h"
#include "common/error.h"
#include "common/time.h"
#include "detection/synthetic_scene.h"
#include "mrpt_module/client.h"
#include "sensors/ros1_bag_writer.h"
#include "testing/test_util.h"
#include "tracker_app/offline.h"
#include "tracker_app/track_output.h"
#include "unit/platform/robot_scene.h"

namespace laflector {
namespace {

constexpr double kV = 0.4, kW = 0.06;        // the robot [m/s, rad/s]
constexpr double kDuration = 15.0;           // [s]
const geometry::Pose2 kMount(0.25, 0.05, 0.0);  // laser on the robot (only in /tf_static)
const Eigen::Vector2d kPerson0(3.0, 1.2), kPersonV(0.45, 0.1);

geometry::Pose2 robotAt(double t) {
  const double th = kW * t;
  return geometry::Pose2(kV / kW * std::sin(th), kV / kW * (1 - std::cos(th)), th);
}
Eigen::Vector2d personAt(double t) { return kPerson0 + kPersonV * t; }

/// The scene's bag: /odom 50 Hz, /front/scan 10 Hz (stamps not on the odometry's), /tf_static.
void writeRobotBag(const std::string& path) {
  sensors::Ros1BagWriter w(path);
  const int64_t t0 = 1000 * kNsPerS;
  w.writeTf("/tf_static", {{t0, "base_link", "front_laser", kMount}}, t0);
  std::mt19937 rng(7);
  detection::SyntheticLidar lidar = detection::SyntheticLidar::make(541, geometry::degToRad(270), 8.0);
  int odo_k = 0;
  for (int k = 0; k * 0.1 <= kDuration; ++k) {
    const double ts = 0.1 * k + 0.0137;
    while (0.02 * odo_k <= ts + 0.05) {
      sensors::OdometrySample o;
      o.stamp_ns = o.header_stamp_ns = t0 + secondsToNs(0.02 * odo_k);
      o.frame_id = "odom";
      o.child_frame_id = "base_link";
      o.T_odom_base = robotAt(0.02 * odo_k);
      o.vx_mps = kV;
      o.wz_radps = kW;
      w.writeOdometry("/odom", o);
      ++odo_k;
    }
    detection::SyntheticScene scene;
    scene.addLegs(personAt(ts), std::atan2(kPersonV.y(), kPersonV.x()));
    lidar.T_world_sensor = robotAt(ts) * kMount;
    w.write("/front/scan", detection::renderScan(scene, lidar, t0 + secondsToNs(ts), rng), "front_laser");
  }
}

struct PoseRow {
  double t, x, y, yaw;
};
std::vector<PoseRow> readPoses(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,x,y,yaw_rad");
  std::vector<PoseRow> rows;
  while (std::getline(in, line)) {
    PoseRow r{};
    EXPECT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &r.t, &r.x, &r.y, &r.yaw), 4) << line;
    rows.push_back(r);
  }
  return rows;
}

/// Mean distance of the longest track to the person [m], and that track's row count.
std::pair<double, std::size_t> personError(const std::string& tracks_csv) {
  std::map<int64_t, std::vector<tracker_app::TrackRow>> by_id;
  for (const auto& r : tracker_app::readTracksCsv(tracks_csv)) by_id[r.id].push_back(r);
  std::size_t best = 0;
  double err = 1e9;
  for (const auto& [id, rows] : by_id) {
    if (rows.size() <= best) continue;
    best = rows.size();
    double sum = 0;
    for (const auto& r : rows) sum += (Eigen::Vector2d(r.x, r.y) - personAt(r.t - 1000.0)).norm();
    err = sum / static_cast<double>(rows.size());
  }
  return {err, best};
}

class MovingPlatform : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::makeTempDir("moving_platform");
    bag_ = dir_ + "/robot.bag";
    writeRobotBag(bag_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& yaml) {
    std::ofstream(dir_ + "/" + name) << yaml;
    return dir_ + "/" + name;
  }
  std::string dir_, bag_;
};

TEST_F(MovingPlatform, PosesAtEveryScanAndTheTrackInTheSiteFrame) {
  const std::string site = write("robot.yaml",
                                 "platform: {odometry: /odom}\n"
                                 "sensors:\n  - name: front\n    topic: /front/scan\n");  // mount from /tf_static
  // The form outside tools run.
  const auto run = testing::runCommand(testing::binDir() + "/laflector-tracker --site " + site + " --input " + bag_ +
                                       " --tracks-csv " + dir_ + "/tracks.csv --platform-poses-csv " + dir_ +
                                       "/poses.csv --summary-json " + dir_ + "/summary.json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("mount from the recording's static transforms base_link -> front_laser"),
            std::string::npos)
      << run.output;
  const auto poses = readPoses(dir_ + "/poses.csv");
  ASSERT_EQ(poses.size(), 151u);  // every scan
  double max_err = 0, max_yaw = 0;
  for (const auto& p : poses) {
    const geometry::Pose2 truth = robotAt(p.t - 1000.0);
    max_err = std::max(max_err, std::hypot(p.x - truth.x, p.y - truth.y));
    max_yaw = std::max(max_yaw, std::abs(geometry::wrapAngle(p.yaw - truth.yaw)));
  }
  std::printf("platform pose error at the scan stamps: max %.5f m, %.5f deg\n", max_err, geometry::radToDeg(max_yaw));
  EXPECT_LT(max_err, 0.001);  // interpolated on SE(2) between 50 Hz samples (CSV rounding 0.05 mm)
  EXPECT_LT(geometry::radToDeg(max_yaw), 0.01);
  const std::string summary = testing::readFile(dir_ + "/summary.json");
  EXPECT_NE(summary.find("\"posed_scans\": 151"), std::string::npos) << summary;
  EXPECT_NE(summary.find("nav_msgs/Odometry on /odom"), std::string::npos) << summary;

  const auto [err, rows] = personError(dir_ + "/tracks.csv");
  std::printf("person: mean error %.3f m over %zu rows\n", err, rows);
  EXPECT_GT(rows, 100u);
  EXPECT_LT(err, 0.12);

  // The same scans with the laser taken as fixed where the robot started:
  // the person comes out where the robot's motion puts it, metres off.
  const std::string still = write("still.yaml",
                                  "sensors:\n  - name: front\n    topic: /front/scan\n"
                                  "    pose: {x: 0.25, y: 0.05, yaw_deg: 0}\n");
  tracker_app::OfflineOptions o;
  o.site_path = still;
  o.input = bag_;
  o.tracks_csv = dir_ + "/still.csv";
  o.quiet = true;
  o.progress = false;
  tracker_app::runOfflineFile(o);
  const auto [still_err, still_rows] = personError(dir_ + "/still.csv");
  std::printf("sensor taken as static: mean error %.3f m over %zu rows\n", still_err, still_rows);
  EXPECT_GT(still_err, 1.0);

  // --platform-poses-csv needs a platform.
  o.platform_poses_csv = dir_ + "/nope.csv";
  EXPECT_THROW(tracker_app::runOfflineFile(o), ConfigError);
}

/// Pixels of the tracks PNG's platform path colour (BGR 40, 40, 40, +-5).
int platformPathPixels(const std::string& png) {
  const cv::Mat img = mrpt_module::readImage(png, 1);
  EXPECT_FALSE(img.empty()) << png;
  int n = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
      if (std::abs(c[0] - 40) <= 5 && std::abs(c[1] - 40) <= 5 && std::abs(c[2] - 40) <= 5) ++n;
    }
  return n;
}

TEST_F(MovingPlatform, TheTracksPngDrawsThePlatformsPath) {
  const std::string site = write("robot.yaml", "platform: {odometry: /odom}\nsensors:\n  - name: front\n    topic: /front/scan\n");
  const auto run = testing::runCommand(testing::binDir() + "/laflector-tracker --site " + site + " --input " + bag_ +
                                       " --tracks-csv " + dir_ + "/tracks.csv --tracks-png " + dir_ + "/tracks.png --quiet");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string still = write("still.yaml",
                                  "sensors:\n  - name: front\n    topic: /front/scan\n    pose: {x: 0.25, y: 0.05, yaw_deg: 0}\n");
  const auto run_still = testing::runCommand(testing::binDir() + "/laflector-tracker --site " + still + " --input " + bag_ +
                                             " --tracks-csv " + dir_ + "/still.csv --tracks-png " + dir_ + "/still.png --quiet");
  ASSERT_EQ(run_still.exit_code, 0) << run_still.output;
  const int on_platform = platformPathPixels(dir_ + "/tracks.png"), static_site = platformPathPixels(dir_ + "/still.png");
  std::printf("platform path pixels: %d (platform site), %d (static site)\n", on_platform, static_site);
  EXPECT_GT(on_platform, 300);  // a 3 px line along the robot's drive
  EXPECT_EQ(static_site, 0);
}

TEST_F(MovingPlatform, InitialPosePlacesTheOdometryInTheSite) {
  const std::string site = write("robot.yaml",
                                 "platform:\n  odometry: /odom\n  initial_pose: {x: 10, y: 5, yaw_deg: 90}\n"
                                 "sensors:\n  - name: front\n    topic: /front/scan\n");
  tracker_app::OfflineOptions o;
  o.site_path = site;
  o.input = bag_;
  o.tracks_csv = dir_ + "/tracks.csv";
  o.platform_poses_csv = dir_ + "/poses.csv";
  o.quiet = true;
  o.progress = false;
  tracker_app::runOfflineFile(o);
  const auto poses = readPoses(dir_ + "/poses.csv");
  ASSERT_FALSE(poses.empty());
  const geometry::Pose2 start(10, 5, geometry::kPi / 2);
  for (const auto& p : poses) {
    const geometry::Pose2 truth = start * robotAt(p.t - 1000.0);
    ASSERT_LT(std::hypot(p.x - truth.x, p.y - truth.y), 0.001) << p.t;
  }
}

TEST_F(MovingPlatform, OdometryTopicMissingIsAClearError) {
  const std::string site = write("robot.yaml", "platform: {odometry: /wheel_odom}\nsensors:\n  - name: front\n    topic: /front/scan\n");
  const auto run = testing::runCommand(testing::binDir() + "/laflector-tracker --site " + site + " --input " + bag_ +
                                       " --tracks-csv " + dir_ + "/tracks.csv");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("/wheel_odom"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("/odom (nav_msgs/Odometry)"), std::string::npos) << run.output;
}

// Issue 14: two_lasers_walkers declared as a parked platform with two lasers
// gives the same tracks as the static site.
TEST(ParkedPlatform, TwoLasersAsAParkedPlatformGiveTheStaticSitesTracksByteForByte) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/two_lasers_walkers.bag");
  const std::string dir = testing::makeTempDir("parked_platform");
  const std::string sensors =
      "sensors:\n  - name: front_laser\n    topic: front_laser_link\n    pose: {x: 0.35, y: 0.0, yaw_deg: 0}\n"
      "  - name: back_laser\n    topic: back_laser_link\n    pose: {x: -0.35, y: 0.0, yaw_deg: 180}\n";
  std::ofstream(dir + "/static.yaml") << sensors;
  std::ofstream(dir + "/parked.yaml") << "platform: {}\n" << sensors;
  auto track = [&](const std::string& name, const std::string& poses) {
    tracker_app::OfflineOptions o;
    o.site_path = dir + "/" + name + ".yaml";
    o.input = bag;
    o.tracks_csv = dir + "/" + name + ".csv";
    o.platform_poses_csv = poses;
    o.quiet = true;
    o.progress = false;
    return tracker_app::runOfflineFile(o);
  };
  const auto a = track("static", "");
  const auto b = track("parked", dir + "/poses.csv");
  const std::string ta = testing::readFile(dir + "/static.csv"), tb = testing::readFile(dir + "/parked.csv");
  EXPECT_GT(a.unique_tracks, 0);
  EXPECT_EQ(a.unique_tracks, b.unique_tracks);
  EXPECT_GT(ta.size(), 1000u);
  EXPECT_TRUE(ta == tb) << "the parked platform's tracks differ from the static site's";
  const auto poses = readPoses(dir + "/poses.csv");
  EXPECT_EQ(static_cast<int64_t>(poses.size()), b.scans);
  for (const auto& p : poses) ASSERT_EQ(p.x, 0.0);
  std::filesystem::remove_all(dir);
}

// Issue 14 part 6: a moving sensor in a static site (no platform:) is found
// (its background never settles, scan matching finds motion), said on
// stderr and in the summary, and gives no tracks.
TEST(MovingSensorInAStaticSite, PersonFollowingOutdoorIsReportedAndGivesNoTracks) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/person_following_outdoor.bag.zip");
  const std::string dir = testing::makeTempDir("moving_sensor_static_site");
  std::ofstream(dir + "/site.yaml") << "sensors:\n  - name: laser\n";
  const auto run = testing::runCommand(testing::binDir() + "/laflector-tracker --site " + dir + "/site.yaml --input " +
                                       bag + " --tracks-csv " + dir + "/tracks.csv --summary-json " + dir +
                                       "/summary.json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("sensor laser is moving: declare a platform"), std::string::npos) << run.output;
  const std::string summary = testing::readFile(dir + "/summary.json");
  EXPECT_NE(summary.find("\"moving_sensors\": [\"sensor laser is moving"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"unique_tracks\": 0,"), std::string::npos) << summary;
  std::filesystem::remove_all(dir);
}

TEST_F(MovingPlatform, ARobotInAFurnishedRoomDeclaredStaticIsReported) {
  // The robot of robot_scene.h drives through its room; the site calls the laser static.
  const auto r = platform::testscene::driveThrough(platform::testscene::furnishedRoom(), 6.0, kMount);
  {
    sensors::Ros1BagWriter w(dir_ + "/room.bag");
    for (const auto& s : r.scans) w.write("/front/scan", s, "front_laser");
  }
  const std::string site = write("room.yaml", "sensors:\n  - name: front\n    topic: /front/scan\n");
  tracker_app::OfflineOptions o;
  o.site_path = site;
  o.input = dir_ + "/room.bag";
  o.tracks_csv = dir_ + "/room.csv";
  o.quiet = true;
  o.progress = false;
  const auto res = tracker_app::runOfflineFile(o);
  ASSERT_EQ(res.moving_sensors.size(), 1u);
  EXPECT_NE(res.moving_sensors[0].find("sensor front is moving: declare a platform"), std::string::npos);
  EXPECT_EQ(res.unique_tracks, 0);
  EXPECT_EQ(res.scans, 0);
}

}  // namespace
}  // namespace laflector
