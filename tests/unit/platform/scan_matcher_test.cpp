// Ego-motion by scan matching in a furnished room: alone (constant-velocity
// prior) and with drifting wheel odometry as the prior.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "platform/scan_matcher.h"
#include "robot_scene.h"

namespace laflector::platform {
namespace {

struct Errors {
  double median_m = 0, max_m = 0, median_deg = 0, max_deg = 0;
};

Errors errorsOf(const std::vector<geometry::Pose2>& est, const std::vector<geometry::Pose2>& truth) {
  std::vector<double> e, a;
  for (std::size_t i = 0; i < est.size(); ++i) {
    e.push_back(std::hypot(est[i].x - truth[i].x, est[i].y - truth[i].y));
    a.push_back(geometry::radToDeg(std::abs(geometry::wrapAngle(est[i].yaw - truth[i].yaw))));
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  return {median(e), *std::max_element(e.begin(), e.end()), median(a), *std::max_element(a.begin(), a.end())};
}

const geometry::Pose2 kMount(0.25, 0.0, 0.0);

std::vector<geometry::Pose2> runMatcher(const testscene::RobotRun& run, ScanMatchingPoseProvider& p) {
  std::vector<geometry::Pose2> est;
  for (const auto& s : run.scans) {
    p.addScan(0, s, kMount);
    const PlatformPose pose = p.poseAt(s.stamp_ns);
    EXPECT_TRUE(pose.usable());
    est.push_back(pose.T_site_platform);
  }
  return est;
}

TEST(ScanMatching, AloneFollowsTheRobotThroughAFurnishedRoom) {
  const auto run = testscene::driveThrough(testscene::furnishedRoom(), 20.0, kMount);
  ScanMatchingPoseProvider p({}, run.truth.front(), nullptr);
  const auto est = runMatcher(run, p);
  const Errors e = errorsOf(est, run.truth);
  if (std::getenv("PLATFORM_DEBUG"))
    for (std::size_t i = 0; i < est.size(); ++i)
      std::printf("%zu %.3f %.3f %.3f  truth %.3f %.3f %.3f  goodness %.2f matched %d\n", i, est[i].x, est[i].y, est[i].yaw,
                  run.truth[i].x, run.truth[i].y, run.truth[i].yaw, i < p.records().size() ? p.records()[i].goodness : -1.0,
                  i < p.records().size() ? static_cast<int>(p.records()[i].matched) : -1);
  std::vector<double> cpu;
  for (const auto& r : p.records()) cpu.push_back(r.cpu_ms);
  std::sort(cpu.begin(), cpu.end());
  std::printf("scan matching alone, 20 s (10 m): median %.3f m %.2f deg, max %.3f m %.2f deg; %lld matched, %lld not; "
              "CPU per scan median %.2f ms\n",
              e.median_m, e.median_deg, e.max_m, e.max_deg, static_cast<long long>(p.matched()),
              static_cast<long long>(p.rejected()), cpu[cpu.size() / 2]);
  EXPECT_LT(e.median_m, 0.10);
  EXPECT_LT(e.median_deg, 2.0);
  EXPECT_LT(e.max_m, 0.25);
  EXPECT_GT(p.matched(), static_cast<int64_t>(run.scans.size()) - 5);
}

TEST(ScanMatching, CorrectsDriftingWheelOdometry) {
  const auto run = testscene::driveThrough(testscene::furnishedRoom(), 20.0, kMount, 0.05, 0.03);
  // Odometry alone drifts.
  OdometryPoseProvider odo_only({}, run.truth.front(), "odometry");
  for (const auto& o : run.odometry) odo_only.addOdometry(o);
  std::vector<geometry::Pose2> odo_est;
  for (const auto& s : run.scans) odo_est.push_back(odo_only.poseAt(s.stamp_ns).T_site_platform);
  const Errors eo = errorsOf(odo_est, run.truth);

  auto odo = std::make_unique<OdometryPoseProvider>(OdometryInterpolationOptions{}, run.truth.front(), "odometry");
  for (const auto& o : run.odometry) odo->addOdometry(o);
  ScanMatchingPoseProvider p({}, run.truth.front(), std::move(odo));
  const auto est = runMatcher(run, p);
  const Errors e = errorsOf(est, run.truth);
  std::printf("odometry alone (5%% scale, 0.03 rad/s yaw bias): max %.3f m %.2f deg; with scan matching: median %.3f m "
              "%.2f deg, max %.3f m %.2f deg\n",
              eo.max_m, eo.max_deg, e.median_m, e.median_deg, e.max_m, e.max_deg);
  EXPECT_GT(eo.max_m, 0.4);
  EXPECT_LT(e.median_m, 0.05);
  EXPECT_LT(e.median_deg, 1.0);
  EXPECT_LT(e.max_m, 0.15);
}

TEST(ScanMatching, EmptyScansFollowThePriorAndAreCounted) {
  auto run = testscene::driveThrough(testscene::furnishedRoom(), 2.0, kMount);
  for (std::size_t i = 5; i < 10; ++i)
    std::fill(run.scans[i].ranges_m.begin(), run.scans[i].ranges_m.end(), std::numeric_limits<float>::infinity());
  ScanMatchingPoseProvider p({}, run.truth.front(), nullptr);
  const auto est = runMatcher(run, p);
  for (const auto& e : est) EXPECT_TRUE(std::isfinite(e.x) && std::isfinite(e.yaw));
  EXPECT_LT(errorsOf(est, run.truth).max_m, 0.2);
  EXPECT_GE(p.matched(), static_cast<int64_t>(run.scans.size()) - 6);
}

}  // namespace
}  // namespace laflector::platform
