// The platform pose at a scan stamp: SE(2) interpolation of odometry,
// extrapolation limits, gaps, bad input, the site frame, mounts.

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/time.h"
#include "platform/platform_poses.h"
#include "platform/pose_provider.h"
#include "testing/test_util.h"

namespace laflector::platform {
namespace {

constexpr double kV = 0.6, kW = 0.4;  // a robot driving an arc [m/s, rad/s]

/// Exact pose on the arc at t (constant twist from the origin).
geometry::Pose2 arc(double t) {
  const double th = kW * t;
  return geometry::Pose2(kV / kW * std::sin(th), kV / kW * (1 - std::cos(th)), th);
}

sensors::OdometrySample odom(double t, bool with_twist = true) {
  sensors::OdometrySample s;
  s.stamp_ns = secondsToNs(t);
  s.T_odom_base = arc(t);
  if (with_twist) {
    s.vx_mps = kV;
    s.wz_radps = kW;
  }
  s.child_frame_id = "base_link";
  return s;
}

void expectNear(const geometry::Pose2& a, const geometry::Pose2& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(geometry::wrapAngle(a.yaw - b.yaw), 0.0, tol);
}

TEST(Interpolate, ConstantTwistIsExactOnSe2) {
  const geometry::Pose2 a = arc(1.0), b = arc(1.5);
  for (double f : {0.0, 0.25, 0.5, 0.9, 1.0}) expectNear(interpolate(a, b, f), arc(1.0 + 0.5 * f), 1e-12);
  // Straight lines and turning on the spot too.
  expectNear(interpolate(geometry::Pose2(0, 0, 0), geometry::Pose2(1, 0, 0), 0.3), geometry::Pose2(0.3, 0, 0), 1e-12);
  expectNear(interpolate(geometry::Pose2(1, 1, 0), geometry::Pose2(1, 1, 1), 0.5), geometry::Pose2(1, 1, 0.5), 1e-12);
}

TEST(OdometryPoseProvider, InterpolatesToAnyStampBetweenSamples) {
  OdometryPoseProvider p({}, std::nullopt, "test");
  for (int k = 0; k <= 100; ++k) p.addOdometry(odom(0.02 * k));  // 50 Hz for 2 s
  for (double t : {0.0, 0.013, 0.5, 1.0371, 1.999, 2.0}) {
    const PlatformPose pose = p.poseAt(secondsToNs(t));
    EXPECT_EQ(pose.status, PoseStatus::kOk) << t;
    expectNear(pose.T_site_platform, arc(t), 1e-9);
  }
}

TEST(OdometryPoseProvider, ExtrapolatesShortlyThenHasNoPose) {
  for (bool twist : {true, false}) {  // /tf carries no twist: the last two samples give it
    OdometryPoseProvider p({}, std::nullopt, "test");
    for (int k = 0; k <= 50; ++k) p.addOdometry(odom(0.02 * k, twist));
    PlatformPose pose = p.poseAt(secondsToNs(1.2));
    EXPECT_EQ(pose.status, PoseStatus::kExtrapolated);
    EXPECT_TRUE(pose.usable());
    expectNear(pose.T_site_platform, arc(1.2), 1e-9);
    EXPECT_EQ(p.poseAt(secondsToNs(1.3)).status, PoseStatus::kNoPose);  // > 0.25 s past the last
    EXPECT_FALSE(p.poseAt(secondsToNs(1.3)).usable());
    EXPECT_EQ(p.poseAt(secondsToNs(-0.1)).status, PoseStatus::kExtrapolated);
    EXPECT_EQ(p.poseAt(secondsToNs(-0.5)).status, PoseStatus::kNoPose);
  }
  OdometryPoseProvider empty({}, std::nullopt, "test");
  EXPECT_EQ(empty.poseAt(0).status, PoseStatus::kNoPose);
}

TEST(OdometryPoseProvider, AGapInTheOdometryIsNoPoseNotAGuess) {
  OdometryPoseProvider p({}, std::nullopt, "test");
  p.addOdometry(odom(0.0));
  p.addOdometry(odom(0.1));
  p.addOdometry(odom(2.0));  // 1.9 s without odometry
  EXPECT_EQ(p.poseAt(secondsToNs(0.05)).status, PoseStatus::kOk);
  EXPECT_EQ(p.poseAt(secondsToNs(1.0)).status, PoseStatus::kNoPose);
}

TEST(OdometryPoseProvider, OutOfOrderAndDuplicatedSamplesAreCountedAndDropped) {
  OdometryPoseProvider p({}, std::nullopt, "test");
  p.addOdometry(odom(0.0));
  p.addOdometry(odom(0.1));
  sensors::OdometrySample wrong = odom(0.05);
  wrong.T_odom_base = geometry::Pose2(100, 100, 0);
  p.addOdometry(wrong);
  p.addOdometry(odom(0.1));
  EXPECT_EQ(p.samples(), 2u);
  EXPECT_EQ(p.skips().total(), 2);
  expectNear(p.poseAt(secondsToNs(0.05)).T_site_platform, arc(0.05), 1e-9);
}

TEST(OdometryPoseProvider, InitialPosePutsTheFirstSampleThere) {
  const geometry::Pose2 start(10, -3, 2.0);
  OdometryPoseProvider p({}, start, "test");
  for (int k = 0; k <= 10; ++k) {
    sensors::OdometrySample s = odom(1.0 + 0.1 * k);  // odometry that does not start at its origin
    p.addOdometry(s);
  }
  expectNear(p.poseAt(secondsToNs(1.0)).T_site_platform, start, 1e-12);
  // The motion after it is the odometry's, turned into the site frame.
  const geometry::Pose2 expect = start * (arc(1.0).inverse() * arc(1.7));
  expectNear(p.poseAt(secondsToNs(1.7)).T_site_platform, expect, 1e-9);
}

TEST(OdometryPoseProvider, ForgetsOldSamplesButKeepsAnswering) {
  OdometryInterpolationOptions o;
  o.keep_s = 1.0;
  OdometryPoseProvider p(o, std::nullopt, "test");
  // 200 s at 100 Hz, asked for as it comes (live).
  for (int k = 0; k <= 20000; ++k) {
    p.addOdometry(odom(0.01 * k));
    if (k % 10 == 5) expectNear(p.poseAt(secondsToNs(0.01 * k - 0.005)).T_site_platform, arc(0.01 * k - 0.005), 1e-6);
  }
  EXPECT_LT(p.samples(), 8300u);
  // All of it fed first, then asked in stamp order (offline): nothing needed is forgotten.
  OdometryPoseProvider q(o, std::nullopt, "test");
  for (int k = 0; k <= 20000; ++k) q.addOdometry(odom(0.01 * k));
  for (double t : {0.003, 50.0, 199.955}) expectNear(q.poseAt(secondsToNs(t)).T_site_platform, arc(t), 1e-6);
}

TEST(PlatformPoser, SensorPoseIsPlatformPoseTimesMount) {
  auto provider = std::make_unique<OdometryPoseProvider>(OdometryInterpolationOptions{}, std::nullopt, "test");
  for (int k = 0; k <= 100; ++k) provider->addOdometry(odom(0.02 * k));
  const geometry::Pose2 front(0.3, 0.0, 0.0), back(-0.3, 0.1, geometry::kPi);
  PlatformPoser poser({front, back}, std::move(provider));
  sensors::Scan scan;
  scan.stamp_ns = secondsToNs(1.234);
  const auto Tb = poser.place(1, scan);
  ASSERT_TRUE(Tb);
  expectNear(*Tb, arc(1.234) * back, 1e-9);
  expectNear(poser.last().T_site_platform, arc(1.234), 1e-9);
  scan.stamp_ns = secondsToNs(5.0);
  EXPECT_FALSE(poser.place(0, scan));
  EXPECT_EQ(poser.noPose(), 1);
  EXPECT_EQ(poser.placed(), 1);
  EXPECT_FALSE(poser.place(2, scan));  // no such sensor
}

TEST(PlatformPoser, AParkedPlatformPlacesSensorsExactlyAtTheirMounts) {
  const geometry::Pose2 mount(0.123456789, -0.987654321, 3.0);
  PlatformPoser poser({mount}, std::make_unique<FixedPoseProvider>(geometry::Pose2()));
  sensors::Scan scan;
  const auto T = poser.place(0, scan);
  ASSERT_TRUE(T);
  EXPECT_EQ(T->x, mount.x);
  EXPECT_EQ(T->y, mount.y);
  EXPECT_EQ(T->yaw, mount.yaw);
}

TEST(Mounts, FromTheSiteElseStaticTransformsElseIdentity) {
  site::Site site = site::parseSite(R"(
platform: {odometry: /odom}
sensors:
  - name: front
    topic: /front/scan
    pose: {x: 0.4, y: 0, yaw_deg: 0}
  - name: back
    topic: /back/scan
  - name: top
    topic: /top/scan
)", "robot.yaml");
  sensors::OdometryLog log;
  log.samples.push_back(odom(0));
  log.static_transforms.push_back({0, "base_link", "back_laser", geometry::Pose2(-0.3, 0, geometry::kPi)});
  log.static_transforms.push_back({0, "base_link", "front_laser", geometry::Pose2(9, 9, 0)});
  log.scan_frames = {{"/front/scan", "front_laser"}, {"back/scan", "back_laser"}, {"/top/scan", "top_laser"}};
  std::vector<std::string> notes;
  const auto m = resolveMounts(site, log, &notes);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_DOUBLE_EQ(m[0].x, 0.4);  // the site file wins over the recording
  EXPECT_DOUBLE_EQ(m[1].x, -0.3);
  EXPECT_NEAR(std::abs(m[1].yaw), geometry::kPi, 1e-12);
  EXPECT_EQ(m[2].x, 0.0);
  ASSERT_EQ(notes.size(), 2u);
  EXPECT_NE(notes[0].find("back_laser"), std::string::npos) << notes[0];
  EXPECT_NE(notes[1].find("platform's origin"), std::string::npos) << notes[1];
}

TEST(PlatformPosesCsv, HeaderAndRows) {
  const std::string dir = testing::makeTempDir("platform_poses_csv");
  {
    PlatformPosesCsv csv(dir + "/poses.csv");
    csv.write(1500000000LL, geometry::Pose2(1.23456, -2, 0.5));
    csv.close();
    EXPECT_EQ(csv.rows(), 1);
  }
  EXPECT_EQ(testing::readFile(dir + "/poses.csv"), "t,x,y,yaw_rad\n1.500000,1.2346,-2.0000,0.500000\n");
  EXPECT_THROW(PlatformPosesCsv(dir + "/no/such/folder/poses.csv"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace laflector::platform
