// tracker_app::ScanHistory: what the sensors saw at a past stamp.
#include "tracker_app/scan_history.h"

#include <gtest/gtest.h>

#include "common/time.h"

namespace laflector::tracker_app {
namespace {

constexpr int64_t kMs = 1000000;

/// A 180-degree scan, 0.5-degree beams, a wall at `wall_m`, and an object
/// at 2 m on bearings -5..+5 degrees when `object`.
std::shared_ptr<const sensors::Scan> scanAt(int64_t stamp_ns, float wall_m, bool object) {
  auto s = std::make_shared<sensors::Scan>();
  s->stamp_ns = stamp_ns;
  s->angle_min_rad = static_cast<float>(-geometry::kPi / 2);
  s->angle_increment_rad = static_cast<float>(geometry::kPi / 360);
  s->range_min_m = 0.05f;
  s->range_max_m = 8.0f;
  s->ranges_m.assign(361, wall_m);
  if (object)
    for (int i = 170; i <= 190; ++i) s->ranges_m[i] = 2.0f;
  return s;
}

PastScan past(int64_t stamp_ns, std::shared_ptr<const sensors::Scan> scan, int sensor = 0) {
  PastScan p;
  p.stamp_ns = stamp_ns;
  p.sensor = sensor;
  p.scan = std::move(scan);
  return p;
}

TEST(ScanHistoryTest, AnswersWithTheNewestScanOfItsTime) {
  ScanHistory h({geometry::Pose2()}, fusion::VisibilityOptions{}, 2.0);
  const Eigen::Vector2d behind(4.0, 0.0), beside(3.0, 2.0);
  EXPECT_FALSE(h.seenThrough(0, behind));  // no scan yet
  h.add(past(1 * kNsPerS, scanAt(1 * kNsPerS, 5.0f, true)));
  h.add(past(2 * kNsPerS, scanAt(2 * kNsPerS, 5.0f, false)));  // the object went away
  EXPECT_FALSE(h.seenThrough(kNsPerS / 2, behind));            // before the first scan
  EXPECT_FALSE(h.seenThrough(1500 * kMs, behind));        // the object in front of it then
  EXPECT_TRUE(h.seenThrough(1500 * kMs, beside));         // beams passed it for the wall
  EXPECT_TRUE(h.seenThrough(2 * kNsPerS, behind));             // nothing in front any more
  EXPECT_FALSE(h.seenThrough(2 * kNsPerS, {4.99, 0.0}));       // a beam ends on it
  EXPECT_FALSE(h.seenThrough(2 * kNsPerS, {-1.0, 0.0}));       // out of view
  // Forgets scans older than 2 s before the newest, keeping the one in force.
  for (int k = 3; k <= 10; ++k) h.add(past(k * kNsPerS, scanAt(k * kNsPerS, 5.0f, k % 2 == 1)));
  EXPECT_EQ(h.held(), 3u);  // 8 (in force from 8 s on), 9, 10
  EXPECT_FALSE(h.seenThrough(7500 * kMs, behind));  // forgotten: no answer
  EXPECT_TRUE(h.seenThrough(8500 * kMs, behind));
  EXPECT_FALSE(h.seenThrough(9500 * kMs, behind));
  // A late scan (older than the newest of its sensor) and unknown sensors are ignored.
  h.add(past(9500 * kMs, scanAt(9500 * kMs, 5.0f, false)));
  h.add(past(11 * kNsPerS, scanAt(11 * kNsPerS, 5.0f, false), 3));
  EXPECT_EQ(h.held(), 3u);
}

// Two sensors: a place one of them sees hidden is not seen through, whatever the other sees.
TEST(ScanHistoryTest, AnySensorThatHidesThePlaceDecides) {
  ScanHistory h({geometry::Pose2(), geometry::Pose2(8.0, 0.0, geometry::kPi)}, fusion::VisibilityOptions{}, 2.0);
  h.add(past(kNsPerS, scanAt(kNsPerS, 7.9f, true), 0));   // the object at x = 2 hides x = 4 from sensor 0
  h.add(past(kNsPerS, scanAt(kNsPerS, 7.9f, false), 1));  // sensor 1 sees x = 4 through
  EXPECT_FALSE(h.seenThrough(kNsPerS, {4.0, 0.0}));
  EXPECT_TRUE(h.seenThrough(kNsPerS, {4.0, 1.5}));
}

}  // namespace
}  // namespace laflector::tracker_app
