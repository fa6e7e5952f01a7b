// Ego-motion by scan matching in a furnished room: alone (constant-velocity
// prior) and with drifting wheel odometry as the prior.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/time.h"
#include "platform/platform_poses.h"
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
  // Measured 0.2 cm / 0.01 deg median, 1.0 cm max (recent keyframes only,
  // map_cell_m 0: 1.1 cm / 0.17 deg, 1.9 cm max).
  EXPECT_LT(e.median_m, 0.01);
  EXPECT_LT(e.median_deg, 0.1);
  EXPECT_LT(e.max_m, 0.03);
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
  // Measured 0.3 cm / 0.01 deg median, 1.0 cm max (map_cell_m 0: 1.7 cm /
  // 0.30 deg, 2.8 cm max).
  EXPECT_GT(eo.max_m, 0.4);
  EXPECT_LT(e.median_m, 0.01);
  EXPECT_LT(e.median_deg, 0.1);
  EXPECT_LT(e.max_m, 0.03);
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

TEST(ScanMatching, NoStructureForASecondIsPoorNeverOkAtTheOrigin) {
  // 3 s in the furnished room, then 3 s of scans without one return (an
  // open field past the laser's range), then the room again.
  auto run = testscene::driveThrough(testscene::furnishedRoom(), 9.0, kMount);
  const int64_t t0 = run.scans.front().stamp_ns;
  for (auto& sc : run.scans)
    if (sc.stamp_ns - t0 >= secondsToNs(3.0) && sc.stamp_ns - t0 < secondsToNs(6.0))
      std::fill(sc.ranges_m.begin(), sc.ranges_m.end(), std::numeric_limits<float>::infinity());
  ScanMatchingPoseProvider p({}, run.truth.front(), nullptr);
  EgoMotionWatch watch;
  std::vector<std::string> said;
  int poor_before = 0, poor_in = 0, poor_after = 0, in = 0;
  double step_ok = 0, step_poor = 0;
  for (const auto& sc : run.scans) {
    p.addScan(0, sc, kMount);
    const PlatformPose pose = p.poseAt(sc.stamp_ns);
    EXPECT_TRUE(pose.usable());  // placed: the tracking goes on, in the platform's own frame
    const std::string say = watch.add(pose);
    if (!say.empty()) said.push_back(say);
    const double t = nsToSeconds(sc.stamp_ns - t0);
    const bool poor = pose.status == PoseStatus::kPoor;
    if (t < 3.0) poor_before += poor;
    else if (t < 6.0) {
      ++in;
      poor_in += poor;
      if (t > 4.1) EXPECT_TRUE(poor) << t;  // more than 1 s (poor_after_s) without a trusted match
      if (t > 5.0) step_poor = pose.step_covariance(0, 0);
    } else if (t > 6.5) poor_after += poor;
    if (t > 1.0 && t < 2.0) step_ok = pose.step_covariance(0, 0);
  }
  EXPECT_EQ(poor_before, 0);
  EXPECT_GE(poor_in, in / 2);
  EXPECT_EQ(poor_after, 0);  // measured again once the room is back
  // A trusted match: 2 cm per step; the prior alone: 0.5 m/s over the step.
  EXPECT_NEAR(std::sqrt(step_ok), 0.02, 1e-9);
  EXPECT_GT(std::sqrt(step_poor), 0.04);
  ASSERT_EQ(said.size(), 2u);
  EXPECT_NE(said[0].find("ego-motion poor since t="), std::string::npos) << said[0];
  EXPECT_NE(said[1].find("measured again"), std::string::npos) << said[1];
  EXPECT_EQ(watch.poorSpells(), 1);
  EXPECT_GT(watch.poorSeconds(), 1.0);
  EXPECT_LT(watch.poorSeconds(), 2.5);
  // Quality per second: 0 (nothing measured) in the blind seconds, high in the room.
  const auto* q = p.qualitySeconds();
  ASSERT_NE(q, nullptr);
  ASSERT_GE(q->size(), 8u);
  EXPECT_GT((*q)[1].quality, 0.45);
  EXPECT_FALSE((*q)[1].lost);
  EXPECT_DOUBLE_EQ((*q)[4].quality, 0.0);
  EXPECT_TRUE((*q)[5].lost);
  EXPECT_GT(q->back().quality, 0.45);
}

TEST(ScanMatching, WithOdometryAPriorIsNeverPoor) {
  auto run = testscene::driveThrough(testscene::furnishedRoom(), 4.0, kMount);
  for (auto& sc : run.scans) std::fill(sc.ranges_m.begin(), sc.ranges_m.end(), std::numeric_limits<float>::infinity());
  auto odo = std::make_unique<OdometryPoseProvider>(OdometryInterpolationOptions{}, run.truth.front(), "odometry");
  for (const auto& o : run.odometry) odo->addOdometry(o);
  ScanMatchingPoseProvider p({}, run.truth.front(), std::move(odo));
  for (const auto& sc : run.scans) {
    p.addScan(0, sc, kMount);
    EXPECT_EQ(p.poseAt(sc.stamp_ns).status, PoseStatus::kOk);
  }
}

}  // namespace
}  // namespace laflector::platform
