// The evidence grid on synthetic rooms with known geometry: a dark wall that
// returns in half the scans is static, the floor people walk over is not,
// nor a spot where someone stood after it had been seen free.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "common/strict_yaml.h"
#include "detection/synthetic_scene.h"
#include "mapping/evidence_grid.h"

namespace laflector::mapping {
namespace {

using detection::SyntheticLidar;
using detection::SyntheticScene;

constexpr int64_t kScanNs = 100'000'000;  // 10 Hz

struct Room {
  SyntheticScene scene = SyntheticScene::room(-1, -4, 8, 4);
  SyntheticLidar lidar = SyntheticLidar::make(720, 4.7, 15.0);
  BackgroundModel bg;
  EvidenceGridOptions options;
  std::mt19937 rng{5};
  Room() { options.update_period_s = 0.0; }

  // One scan of the room plus `extra` circles; the far wall (x = 8) is dark:
  // it returns only in even scans.
  sensors::Scan scan(int k, const std::vector<SyntheticScene::Circle>& extra = {}) {
    SyntheticScene s = scene;
    for (const auto& c : extra) s.circles.push_back(c);
    sensors::Scan sc = renderScan(s, lidar, (k + 1) * kScanNs, rng);
    if (k % 2 == 1)
      for (std::size_t i = 0; i < sc.size(); ++i)
        if (sc.isReturn(i) && sc.point(i).x() > 7.8) sc.ranges_m[i] = std::numeric_limits<float>::infinity();
    return sc;
  }
};

// "Never seen free" is a verdict only where the grid has looked (observed_min
// observations within observed_radius_m): not at a start, not in space no
// ray went near; on a wall once its neighbourhood has been observed, never on
// the floor rays pass through.
TEST(EvidenceGrid, NeverSeenFreeIsAVerdictOnlyWhereTheGridHasLooked) {
  Room room;
  room.options.beam_step = 8;
  EvidenceGrid grid(room.options);
  const Eigen::Vector2d wall(3.0, 4.0), floor(3.0, 0.0), outside(3.0, 7.0);
  EXPECT_FALSE(grid.neverSeenFree(wall));  // empty grid: no verdict anywhere
  EXPECT_FALSE(grid.observedEnough(wall));
  int first_verdict = -1;
  for (int k = 0; k < 20; ++k) {
    const sensors::Scan sc = room.scan(k);
    room.bg.update(sc);
    grid.insertScan(0, sc, geometry::Pose2(), &room.bg);
    if (first_verdict < 0 && grid.neverSeenFree(wall)) first_verdict = k;
  }
  // Within the first insertions of every 8th beam the wall point's 0.5 m
  // neighbourhood holds 10 observations.
  EXPECT_GE(first_verdict, 0);
  EXPECT_LE(first_verdict, 4);
  EXPECT_TRUE(grid.observedEnough(wall));
  EXPECT_TRUE(grid.neverSeenFree(wall));
  EXPECT_TRUE(grid.observedEnough(floor));
  EXPECT_FALSE(grid.neverSeenFree(floor));  // seen free
  EXPECT_FALSE(grid.observedEnough(outside));  // 3 m behind the wall: no ray went near
  EXPECT_FALSE(grid.neverSeenFree(outside));
  // A stricter verdict needs more observations.
  room.options.observed_min = 100000;
  EvidenceGrid strict(room.options);
  for (int k = 0; k < 20; ++k) strict.insertScan(0, room.scan(k), geometry::Pose2(), &room.bg);
  EXPECT_FALSE(strict.neverSeenFree(wall));
}

TEST(EvidenceGrid, ADarkWallThatReturnsInHalfTheScansIsStaticAndTheFloorIsFree) {
  Room room;
  EvidenceGrid grid(room.options);
  for (int k = 0; k < 100; ++k) {
    const sensors::Scan sc = room.scan(k);
    room.bg.update(sc);
    EXPECT_TRUE(grid.insertScan(0, sc, geometry::Pose2(), &room.bg));
  }
  EXPECT_EQ(grid.scansInserted(), 100);
  // The dark wall at x = 8, the bright ones at y = +-4 and x = -1.
  for (double y : {-3.0, -1.0, 0.0, 1.5, 3.0}) {
    const Eigen::Vector2d p(8.0, y);
    EXPECT_TRUE(grid.isStatic(p)) << "dark wall at y " << y << ": occ " << grid.occupiedHits(p + Eigen::Vector2d(-0.02, 0))
                                  << " free " << grid.freeHits(p + Eigen::Vector2d(-0.02, 0));
  }
  for (double x : {0.0, 3.0, 6.0}) {
    EXPECT_TRUE(grid.isStatic({x, 4.0})) << x;
    EXPECT_TRUE(grid.isStatic({x, -4.0})) << x;
  }
  // The floor: seen free, never static; in front of the dark wall too.
  for (const Eigen::Vector2d p : {Eigen::Vector2d(2, 0), Eigen::Vector2d(5, 2), Eigen::Vector2d(7.5, 0)}) {
    EXPECT_TRUE(grid.seenFree(p)) << p.transpose();
    EXPECT_FALSE(grid.isStatic(p)) << p.transpose();
    EXPECT_LT(grid.occupancy(p), 0.3) << p.transpose();
  }
  EXPECT_GT(grid.staticCells(), 150);
  // Outside: unknown, never seen free.
  EXPECT_FALSE(grid.seenFree({20.0, 0.0}));
  EXPECT_EQ(grid.occupancy({100.0, 0.0}), 0.5);
}

TEST(EvidenceGrid, WithoutAKnownSurfaceNoReturnBeamsClearNothing) {
  // A dark wall that never returned yet (no background model): its
  // no-return beams give no free evidence at all, so nothing behind the
  // floor's returns is claimed free.
  Room room;
  EvidenceGrid grid(room.options);
  for (int k = 1; k < 40; k += 2) grid.insertScan(0, room.scan(k), geometry::Pose2(), nullptr);
  EXPECT_FALSE(grid.seenFree({7.9, 0.0}));
  EXPECT_TRUE(grid.seenFree({2.0, 3.0}));  // rays to the bright walls
}

TEST(EvidenceGrid, PeopleWalkingOrStandingAfterTheFloorWasSeenFreeAreNotStatic) {
  Room room;
  EvidenceGrid grid(room.options);
  int k = 0;
  for (; k < 200; ++k) {  // empty room, 20 s
    const auto sc = room.scan(k);
    room.bg.update(sc);
    grid.insertScan(0, sc, geometry::Pose2(), &room.bg);
  }
  const Eigen::Vector2d standing(4.0, 1.0);
  for (int j = 0; j < 100; ++j, ++k) {  // one walks along y = -1, another stands at (4, 1) for 10 s
    const Eigen::Vector2d walker(1.0 + 0.06 * j, -1.0);
    const auto sc = room.scan(k, {{walker, 0.2}, {standing, 0.2}});
    room.bg.update(sc);
    grid.insertScan(0, sc, geometry::Pose2(), &room.bg);
  }
  for (double x = 1.0; x < 6.5; x += 0.5) EXPECT_FALSE(grid.isStatic({x, -1.0})) << "walker at " << x;
  const Eigen::Vector2d front = standing - 0.2 * standing.normalized();  // the surface the sensor sees
  EXPECT_GT(grid.occupiedHits(front + 0.02 * standing.normalized()), 20) << "the standing person's front is hit";
  EXPECT_FALSE(grid.isStatic(front));
  EXPECT_FALSE(grid.isStatic(standing));
}

TEST(EvidenceGrid, TheGridGrowsForASecondSensorAndKeepsTheFirstOnesEvidence) {
  Room room;
  EvidenceGrid grid(room.options);
  for (int k = 0; k < 40; ++k) {
    const auto sc = room.scan(k);
    room.bg.update(sc);
    grid.insertScan(0, sc, geometry::Pose2(), &room.bg);
  }
  const int nx = grid.sizeX();
  ASSERT_TRUE(grid.isStatic({3.0, 4.0}));
  // A second sensor 30 m away: the grid grows, the first one's cells stay.
  SyntheticLidar far = SyntheticLidar::make(360, 6.28, 5.0);
  far.T_world_sensor = geometry::Pose2(40.0, 0.0, 0.0);
  SyntheticScene pillar;
  pillar.circles.push_back({{42.0, 0.0}, 0.3});
  for (int k = 0; k < 20; ++k)
    grid.insertScan(1, renderScan(pillar, far, (k + 1) * kScanNs, room.rng), far.T_world_sensor, nullptr);
  EXPECT_GT(grid.sizeX(), nx + 250);
  EXPECT_TRUE(grid.isStatic({3.0, 4.0}));
  EXPECT_TRUE(grid.seenFree({2.0, 0.0}));
  EXPECT_TRUE(grid.isStatic({41.7, 0.0}));
  EXPECT_TRUE(grid.seenFree({41.0, 0.0}));
}

TEST(EvidenceGrid, UpdatePeriodDecimatesEachSensorOnItsOwn) {
  Room room;
  EvidenceGridOptions o;
  o.update_period_s = 0.25;
  EvidenceGrid grid(o);
  int inserted = 0;
  for (int k = 0; k < 20; ++k) inserted += grid.insertScan(0, room.scan(k), geometry::Pose2(), nullptr);
  EXPECT_EQ(inserted, 7);  // 10 Hz at 0.25 s: every third scan (0.3 s apart)
  EXPECT_TRUE(grid.insertScan(1, room.scan(19), geometry::Pose2(), nullptr));
}

TEST(EvidenceGrid, OptionsAreStrict) {
  StrictMap bad(YAML::Load("resolution_m: 0.05\nbeam_stepp: 2\n"), "x.yaml: evidence");
  EXPECT_THROW(EvidenceGridOptions::fromMap(bad), ConfigError);
  StrictMap range(YAML::Load("p_hit: 0.4\n"), "x.yaml: evidence");
  EXPECT_THROW(EvidenceGridOptions::fromMap(range), ConfigError);
  StrictMap ok(YAML::Load("resolution_m: 0.05\nbeam_step: 3\nenabled: false\n"), "x.yaml: evidence");
  const auto o = EvidenceGridOptions::fromMap(ok);
  EXPECT_EQ(o.beam_step, 3);
  EXPECT_FALSE(o.enabled);
  EXPECT_DOUBLE_EQ(o.resolution_m, 0.05);
}

}  // namespace
}  // namespace laflector::mapping
