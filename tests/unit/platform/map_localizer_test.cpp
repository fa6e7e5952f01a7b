// Localization in the site map: tracking from a known start, global
// initialisation from an unknown one, quality per second, lost when the
// map does not explain the scans (never a silent guess), recovery.

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "platform/map_localizer.h"
#include "robot_scene.h"

namespace laflector::platform {
namespace {

const geometry::Pose2 kMount(0.25, 0.0, 0.0);

struct LocRun {
  double median_m = 0, max_m = 0, max_deg = 0;
  int usable = 0, lost = 0;
};

LocRun localize(const testscene::RobotRun& run, MapLocalizationProvider& p, std::size_t from = 0) {
  std::vector<double> e;
  LocRun r;
  for (std::size_t i = 0; i < run.scans.size(); ++i) {
    p.addScan(0, run.scans[i], kMount);
    const PlatformPose pose = p.poseAt(run.scans[i].stamp_ns);
    r.lost += pose.status == PoseStatus::kLost;
    if (!pose.usable()) continue;
    ++r.usable;
    if (i < from) continue;
    const double d = std::hypot(pose.T_site_platform.x - run.truth[i].x, pose.T_site_platform.y - run.truth[i].y);
    if (std::getenv("PLATFORM_DEBUG") && i % 20 == 0)
      std::printf("%zu err %.3f %.3f yaw %.3f\n", i, pose.T_site_platform.x - run.truth[i].x,
                  pose.T_site_platform.y - run.truth[i].y, run.truth[i].yaw);
    e.push_back(d);
    r.max_m = std::max(r.max_m, d);
    r.max_deg = std::max(r.max_deg, geometry::radToDeg(std::abs(geometry::wrapAngle(pose.T_site_platform.yaw - run.truth[i].yaw))));
  }
  if (!e.empty()) {
    std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
    r.median_m = e[e.size() / 2];
  }
  return r;
}

class MapLocalization : public ::testing::Test {
 protected:
  detection::SyntheticScene room = testscene::furnishedRoom();
  mapping::StaticMap map = testscene::roomMap(room, -3, -4, 11, 9);
};

TEST_F(MapLocalization, TracksFromAKnownStartWithDriftingOdometry) {
  const auto run = testscene::driveThrough(room, 20.0, kMount, 0.05, 0.03);
  auto odo = std::make_unique<OdometryPoseProvider>(OdometryInterpolationOptions{}, run.truth.front(), "odometry");
  for (const auto& o : run.odometry) odo->addOdometry(o);
  MapLocalizationProvider p(map, {}, run.truth.front(), std::move(odo));
  const LocRun r = localize(run, p);
  std::printf("map localization, known start, drifting odometry: median %.3f m, max %.3f m %.2f deg, %d/%zu usable\n",
              r.median_m, r.max_m, r.max_deg, r.usable, run.scans.size());
  EXPECT_EQ(r.usable, static_cast<int>(run.scans.size()));
  // The map's 5 cm cells: up to half a cell (2.5 cm in x and in y) of bias
  // where a wall runs along a cell boundary, as these walls do.
  EXPECT_LT(r.median_m, 0.05);
  EXPECT_LT(r.max_m, 0.10);
  EXPECT_LT(r.max_deg, 1.5);
  EXPECT_EQ(r.lost, 0);
  ASSERT_FALSE(p.qualityPerSecond().empty());
  for (const auto& q : p.qualityPerSecond()) {
    EXPECT_GT(q.quality, 0.8) << q.second;
    EXPECT_FALSE(q.lost);
  }
}

TEST_F(MapLocalization, GlobalInitialisationWhenTheStartIsUnknown) {
  const auto run = testscene::driveThrough(room, 6.0, kMount);
  MapLocalizationProvider p(map, {}, std::nullopt, nullptr);
  const LocRun r = localize(run, p, 3);
  std::printf("global initialisation: %lld searches, median %.3f m, max %.3f m %.2f deg after the first scans\n",
              static_cast<long long>(p.globalSearches()), r.median_m, r.max_m, r.max_deg);
  EXPECT_GE(p.globalSearches(), 1);
  EXPECT_GE(r.usable, static_cast<int>(run.scans.size()) - 2);
  EXPECT_LT(r.median_m, 0.05);
  EXPECT_LT(r.max_m, 0.15);
}

TEST_F(MapLocalization, AMapThatDoesNotExplainTheScansIsLostNotGuessed) {
  // The robot's map is of another room: 4 m shorter, the pillars elsewhere.
  detection::SyntheticScene other = detection::SyntheticScene::room(-2, -2.5, 6, 3.5);
  other.circles.push_back({Eigen::Vector2d(3, 1), 0.3});
  const mapping::StaticMap wrong = testscene::roomMap(other, -2, -2.5, 6, 3.5);
  const auto run = testscene::driveThrough(room, 8.0, kMount);
  auto odo = std::make_unique<OdometryPoseProvider>(OdometryInterpolationOptions{}, run.truth.front(), "odometry");
  for (const auto& o : run.odometry) odo->addOdometry(o);
  MapLocalizationProvider p(wrong, {}, run.truth.front(), std::move(odo));
  const LocRun r = localize(run, p);
  std::printf("wrong map: %d of %zu scans lost, %lld lost events\n", r.lost, run.scans.size(),
              static_cast<long long>(p.lostEvents()));
  EXPECT_GE(p.lostEvents(), 1);
  EXPECT_GT(r.lost, 30);
  bool some_lost_second = false;
  for (const auto& q : p.qualityPerSecond()) {
    some_lost_second |= q.lost;
    if (std::getenv("PLATFORM_DEBUG")) std::printf("second %lld quality %.2f lost %d\n", static_cast<long long>(q.second), q.quality, q.lost);
  }
  EXPECT_TRUE(some_lost_second);
}

TEST_F(MapLocalization, KidnappedRobotIsLostThenFoundAgain) {
  auto run = testscene::driveThrough(room, 12.0, kMount);
  // From scan 40 on the odometry-free prior is wrong by 1.5 m (the robot was carried away):
  // shift the first 40 scans' truth-consistent start and then teleport.
  MapLocalizationProvider p(map, {}, run.truth.front(), nullptr);
  int lost = 0, good_after = 0;
  for (std::size_t i = 0; i < run.scans.size(); ++i) {
    sensors::Scan s = run.scans[i];
    if (i >= 40) {
      // The scans of a robot 2 m further along y (rendered from there).
      std::mt19937 rng(5);
      detection::SyntheticLidar lidar = detection::SyntheticLidar::make(541, geometry::degToRad(270), 15.0);
      lidar.T_world_sensor = geometry::Pose2(run.truth[i].x, run.truth[i].y + 2.0, run.truth[i].yaw) * kMount;
      s = detection::renderScan(room, lidar, run.scans[i].stamp_ns, rng);
    }
    p.addScan(0, s, kMount);
    const PlatformPose pose = p.poseAt(s.stamp_ns);
    if (i >= 40) {
      lost += pose.status == PoseStatus::kLost;
      const double d = std::hypot(pose.T_site_platform.x - run.truth[i].x, pose.T_site_platform.y - run.truth[i].y - 2.0);
      if (pose.usable() && d < 0.1) ++good_after;
      if (std::getenv("PLATFORM_DEBUG"))
        std::printf("%zu d %.2f q %.2f status %s\n", i, d, pose.quality, poseStatusName(pose.status).c_str());
    }
  }
  std::printf("kidnapped: %d scans lost, %d scans localized again within 0.1 m (of %zu)\n", lost, good_after,
              run.scans.size() - 40);
  EXPECT_GT(good_after, 40);
}

}  // namespace
}  // namespace laflector::platform
