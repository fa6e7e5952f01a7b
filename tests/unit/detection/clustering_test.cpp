// Clustering and the heuristic on hand-made scans with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "detection/clustering.h"
#include "detection/person_detector.h"
#include "detection/synthetic_scene.h"

namespace laflector::detection {
namespace {

std::vector<uint8_t> allMoving(const sensors::Scan& s) { return std::vector<uint8_t>(s.size(), 1); }

TEST(Clustering, SplitDistanceGrowsWithRange) {
  const ClusterOptions o;
  const double dtheta = 3.14159265 / 359.0;
  EXPECT_NEAR(splitDistance(o, 0.0, dtheta, 0), o.split_base_m, 1e-12);
  EXPECT_NEAR(splitDistance(o, 8.0, dtheta, 0) - splitDistance(o, 1.0, dtheta, 0),
              o.split_beam_factor * 7.0 * dtheta, 1e-12);
  EXPECT_NEAR(splitDistance(o, 4.0, -dtheta, 1), o.split_base_m + o.split_beam_factor * 4.0 * dtheta * 2, 1e-12);
}

TEST(Clustering, FarSparseSurfaceStaysOneClusterNearJumpSplits) {
  // A 1.2 m board at 8 m with every other beam missing (dark stripes): the
  // points are 0.14 m apart, more than the base split distance, yet one object.
  SyntheticScene far;
  far.walls.push_back({{8.0, -0.6}, {8.0, 0.6}});
  SyntheticLidar lidar = SyntheticLidar::make(360, 3.14159265, 12.0);
  lidar.noise_sigma_m = 0.0;
  std::mt19937 rng(1);
  auto scan = renderScan(far, lidar, 1, rng);
  int returns = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (scan.isReturn(i) && (returns++ % 2)) scan.ranges_m[i] = 0.0f;
  }
  ClusterOptions o;
  o.min_points = 1;
  EXPECT_EQ(clusterScan(scan, allMoving(scan), o).size(), 1u);
  ClusterOptions fixed = o;
  fixed.split_beam_factor = 0.0;  // LaFlector's fixed split distance breaks it up
  EXPECT_GT(clusterScan(scan, allMoving(scan), fixed).size(), 3u);

  // Near: two boxes 0.2 m apart in depth, adjacent in angle: two clusters.
  SyntheticScene near;
  near.walls.push_back({{1.0, -0.3}, {1.0, 0.0}});
  near.walls.push_back({{1.2, 0.0}, {1.2, 0.3}});
  auto scan2 = renderScan(near, lidar, 1, rng);
  const auto c2 = clusterScan(scan2, allMoving(scan2), o);
  ASSERT_EQ(c2.size(), 2u);
  EXPECT_NEAR(c2[0].centroid.x(), 1.0, 0.01);
  EXPECT_NEAR(c2[1].centroid.x(), 1.2, 0.01);
}

TEST(Clustering, MinWidthDropsClustersNarrowerInBeamsThanASurfaceAtTheirRange) {
  // 0.35 deg beams (person_following_outdoor's scanner): a 3-point cluster
  // 1 m away spans 1.8 cm, no leg; min_width_m 0.08 asks for
  // floor(0.08 / (1 * 0.0061)) = 13 points there and for 2 at 6.5 m.
  sensors::Scan s;
  const float dtheta = static_cast<float>(0.35 * 3.14159265 / 180.0);
  s.angle_min_rad = -0.5f;
  s.angle_increment_rad = dtheta;
  s.range_min_m = 0.02f;
  s.range_max_m = 10.0f;
  s.ranges_m.assign(200, 0.0f);
  for (int i = 10; i < 13; ++i) s.ranges_m[i] = 1.0f;    // 3 points at 1 m: speckle
  for (int i = 40; i < 55; ++i) s.ranges_m[i] = 1.0f;    // 15 points at 1 m: a leg 9 cm wide
  for (int i = 100; i < 102; ++i) s.ranges_m[i] = 6.5f;  // 2 points at 6.5 m: a leg there
  ClusterOptions o;
  EXPECT_EQ(clusterScan(s, allMoving(s), o).size(), 3u);  // off by default
  o.min_width_m = 0.08;
  const auto c = clusterScan(s, allMoving(s), o);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].npoints(), 15);
  EXPECT_EQ(c[1].npoints(), 2);
  o.min_width_m = -0.1;
  EXPECT_THROW(o.validate("x"), ConfigError);
}

TEST(Clustering, NoReturnBeamsNeverBecomePoints) {
  sensors::Scan s;
  s.angle_min_rad = -0.5f;
  s.angle_increment_rad = 0.01f;
  s.range_min_m = 0.1f;
  s.range_max_m = 10.0f;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  s.ranges_m = {2.0f, 2.0f, nan, 2.0f, 0.0f, 2.0f, inf, 2.0f, -1.0f, 2.0f, 0.05f, 2.0f, 11.0f, 2.0f};
  const auto c = clusterScan(s, allMoving(s), ClusterOptions());
  ASSERT_EQ(c.size(), 1u) << "one gap beam is bridged";
  EXPECT_EQ(c[0].npoints(), 8);
  for (int b : c[0].beams) EXPECT_FLOAT_EQ(s.ranges_m[static_cast<std::size_t>(b)], 2.0f);
  for (const auto& p : c[0].points) EXPECT_NEAR(p.norm(), 2.0, 1e-5);
}

TEST(Clustering, StatisticsOfAKnownCluster) {
  sensors::Scan s;
  s.angle_min_rad = -0.1f;
  s.angle_increment_rad = 0.01f;
  s.range_max_m = 10.0f;
  // 21 beams on a flat board at x = 2 (y from about -0.2 to 0.2).
  for (int i = 0; i < 21; ++i) s.ranges_m.push_back(static_cast<float>(2.0 / std::cos(-0.1 + 0.01 * i)));
  const auto c = clusterScan(s, allMoving(s), ClusterOptions());
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].centroid.x(), 2.0, 1e-5);
  EXPECT_NEAR(c[0].centroid.y(), 0.0, 1e-5);
  EXPECT_NEAR(c[0].width_m, 2 * 2.0 * std::tan(0.1), 1e-4);
  EXPECT_NEAR(c[0].extent_m, c[0].width_m, 1e-4);
  EXPECT_NEAR(c[0].depth_m, 0.0, 1e-4);
  EXPECT_GT(c[0].covariance(1, 1), c[0].covariance(0, 0));
}

TEST(Heuristic, WidthVersusExpectedPointCount) {
  HeuristicDetector h;
  const double dtheta = 0.00873;  // 0.5 deg
  EXPECT_NEAR(HeuristicDetector::expectedPoints(0.4, 4.0, dtheta), 0.4 / (4.0 * dtheta) + 1.0, 1e-9);
  // A solid 0.4 m object at 4 m: about 12 points -> a torso.
  Cluster solid;
  for (int i = 0; i < 12; ++i) solid.points.push_back({4.0, -0.2 + i * 0.4 / 11});
  computeClusterStats(solid, 0.03);
  EXPECT_GT(h.torsoScore(solid, dtheta), 0.9);
  EXPECT_LT(h.legScore(solid, dtheta), 0.1) << "too wide for one leg";
  // 0.5 m with only 4 points (spurious returns scattered across): not solid.
  Cluster sparse;
  for (int i = 0; i < 4; ++i) sparse.points.push_back({4.0, -0.25 + i * 0.5 / 3});
  computeClusterStats(sparse, 0.03);
  EXPECT_LT(h.torsoScore(sparse, dtheta), 0.05);
  // A 1.5 m wall piece: too wide for a person.
  Cluster wall;
  for (int i = 0; i < 44; ++i) wall.points.push_back({4.0, -0.75 + i * 1.5 / 43});
  computeClusterStats(wall, 0.03);
  EXPECT_LT(h.torsoScore(wall, dtheta), 0.05);
}

TEST(Heuristic, UnknownDetectorNameIsAConfigErrorListingTheKnownOnes) {
  EXPECT_EQ(makePersonDetector("heuristic")->name(), "heuristic");
  EXPECT_EQ(makePersonDetector("cnn")->name(), "cnn");
  try {
    makePersonDetector("yolo");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("heuristic, trees, cnn"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace laflector::detection
