// Issue 14's platform pose targets on the simulated robot (laflector-sim
// --scenario robot): <= 5 cm / 1 deg median with odometry, <= 10 cm / 2 deg
// with scan matching alone. Runs 1 (one laser), 4 (front + rear) and 5
// (front + rear, clockwise: 6.8 cm with odometry before the persistent map)
// here; every run's figures: build/bench/bench_platform (docs/platform.md).

#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "platform/platform_poses.h"
#include "platform/pose_eval.h"
#include "sim/simulate.h"

namespace laflector {
namespace {

platform::PoseErrors drive(const sim::SimOutput& out, std::unique_ptr<platform::PoseProvider> provider) {
  std::vector<geometry::Pose2> mounts;
  for (const auto& s : out.site.sensors) mounts.push_back(s.poseOrIdentity());
  platform::PlatformPoser poser(mounts, std::move(provider));
  std::vector<platform::StampedPose> est, truth;
  for (const auto& t : out.platform_truth) truth.push_back({static_cast<double>(t.stamp_ns) * 1e-9, t.pose});
  const char* only = std::getenv("PLATFORM_ONLY_SENSOR");
  for (const auto& scan : out.scans) {
    if (only && scan.sensor != only) continue;
    int s = -1;
    for (std::size_t i = 0; i < out.site.sensors.size(); ++i)
      if (out.site.sensors[i].name == scan.sensor) s = static_cast<int>(i);
    if (poser.place(s, scan)) est.push_back({static_cast<double>(scan.stamp_ns) * 1e-9, poser.last().T_site_platform});
  }
  if (!only) EXPECT_EQ(est.size(), out.scans.size());
  return platform::poseErrors(est, truth);
}

std::unique_ptr<platform::OdometryPoseProvider> wheelOdometry(const sim::SimOutput& out) {
  auto odo = std::make_unique<platform::OdometryPoseProvider>(platform::OdometryInterpolationOptions{},
                                                              out.scenario.platform.poseAt(0), "sim odometry");
  for (const auto& o : out.odometry) {
    sensors::OdometrySample s;
    s.stamp_ns = s.header_stamp_ns = o.stamp_ns;
    s.T_odom_base = o.T_odom_base;
    s.vx_mps = o.vx_mps;
    s.wz_radps = o.wz_radps;
    odo->addOdometry(s);
  }
  return odo;
}

class RobotScenario : public ::testing::TestWithParam<int> {};

TEST_P(RobotScenario, PlatformPoseWithinTheTargets) {
  const sim::SimOutput out = sim::simulate(sim::makeScenario("robot", GetParam()));
  ASSERT_FALSE(out.odometry.empty());
  const platform::PoseErrors odo = drive(out, wheelOdometry(out));
  const platform::PoseErrors with = drive(out, std::make_unique<platform::ScanMatchingPoseProvider>(
                                                   platform::ScanMatchingOptions{}, out.scenario.platform.poseAt(0),
                                                   wheelOdometry(out)));
  const platform::PoseErrors alone = drive(out, std::make_unique<platform::ScanMatchingPoseProvider>(
                                                    platform::ScanMatchingOptions{}, out.scenario.platform.poseAt(0),
                                                    nullptr));
  std::printf("robot run %d, %zu scans: wheel odometry alone median %.3f m %.2f deg (max %.3f m); scan matching + "
              "odometry median %.3f m %.2f deg (max %.3f m); scan matching alone median %.3f m %.2f deg (max %.3f m)\n",
              GetParam(), out.scans.size(), odo.median_m, odo.median_deg, odo.max_m, with.median_m, with.median_deg,
              with.max_m, alone.median_m, alone.median_deg, alone.max_m);
  // Targets 5 cm / 1 deg and 10 cm / 2 deg; measured (persistent map,
  // ScanMatchingOptions::map_cell_m 0.03) 0.4-0.6 cm / 0.04-0.06 deg median
  // and 1.8-2.3 cm max on these runs, with and without odometry (before:
  // 3.1-6.8 cm median, 27 cm max).
  EXPECT_LE(with.median_m, 0.02);
  EXPECT_LE(with.median_deg, 0.2);
  EXPECT_LE(with.max_m, 0.06);
  EXPECT_LE(alone.median_m, 0.02);
  EXPECT_LE(alone.median_deg, 0.2);
  EXPECT_LE(alone.max_m, 0.06);
}

INSTANTIATE_TEST_SUITE_P(Runs, RobotScenario, ::testing::Values(1, 4, 5));

}  // namespace
}  // namespace laflector
