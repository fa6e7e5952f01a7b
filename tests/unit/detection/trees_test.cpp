// Cluster features (leg_detector style) and the random-trees detector.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "common/error.h"
#include "detection/cluster_features.h"
#include "detection/detection_pipeline.h"
#include "detection/synthetic_scene.h"
#include "detection/trees_detector.h"
#include "testing/test_util.h"

namespace laflector::detection {
namespace {

/// A scan with beams 0.25 deg apart; `ranges` fill beams from `first`, the
/// rest are no-returns.
sensors::Scan scanOf(const std::vector<float>& ranges, int beams = 720) {
  sensors::Scan s;
  s.sensor = "t";
  s.angle_min_rad = static_cast<float>(-M_PI / 2);
  s.angle_increment_rad = static_cast<float>(M_PI / 720);
  s.range_min_m = 0.05f;
  s.range_max_m = 20.0f;
  s.ranges_m.assign(static_cast<std::size_t>(beams), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < ranges.size() && i < s.ranges_m.size(); ++i) s.ranges_m[i] = ranges[i];
  return s;
}

Cluster clusterOfBeams(const sensors::Scan& s, int first, int last) {
  Cluster c;
  for (int i = first; i <= last; ++i) {
    c.beams.push_back(i);
    c.points.push_back(s.point(static_cast<std::size_t>(i)));
  }
  computeClusterStats(c, 0.03);
  return c;
}

TEST(ClusterFeatures, ArcOfALegAndAStraightWall) {
  // A leg: circle of radius 0.06 m centred 2.06 m straight ahead, seen by an
  // exact ray cast over beams 355..365 (0.25 deg), with a wall 3 m behind.
  SyntheticScene scene;
  scene.circles.push_back({{2.06, 0.0}, 0.06});
  SyntheticLidar lidar = SyntheticLidar::make(720, M_PI, 20.0);
  lidar.noise_sigma_m = 0.0;
  std::mt19937 rng(1);
  scene.walls.push_back({{5.0, -10.0}, {5.0, 10.0}});
  const sensors::Scan s = renderScan(scene, lidar, 1, rng);
  std::vector<uint8_t> all(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) all[i] = s.isReturn(i);
  const auto clusters = clusterScan(s, all, ClusterOptions{});
  const Cluster* leg = nullptr;
  for (const auto& c : clusters)
    if (c.centroid.norm() < 3.0) leg = &c;
  ASSERT_NE(leg, nullptr);
  const ClusterFeatures f = computeClusterFeatures(*leg, s);
  EXPECT_NEAR(f[kFeatRadius], 0.06, 0.005);
  EXPECT_LT(f[kFeatCircularity], 1e-6);
  EXPECT_NEAR(f[kFeatRange], 2.03, 0.03);
  EXPECT_NEAR(f[kFeatJumpPrev], 3.0, 0.1);  // to the wall behind
  EXPECT_NEAR(f[kFeatRangeStepNext], 3.0, 0.1);
  EXPECT_GT(f[kFeatMeanCurvature], 5.0);  // ~1/r on an arc
  EXPECT_NEAR(f[kFeatCountRatio], 1.0, 0.15);
  EXPECT_EQ(clusterFeatureNames().size(), static_cast<std::size_t>(kClusterFeatureCount));

  // The wall: a straight line, no curvature, radius at the cap.
  const Cluster* wall = nullptr;
  for (const auto& c : clusters)
    if (c.npoints() > 200) wall = &c;
  ASSERT_NE(wall, nullptr);
  const ClusterFeatures w = computeClusterFeatures(*wall, s);
  EXPECT_LT(w[kFeatLinearity], 1e-8);
  EXPECT_LT(w[kFeatMeanCurvature], 1e-3);
  EXPECT_GT(w[kFeatWidth], 5.0);
}

TEST(ClusterFeatures, NeighboursSkipTwoNoReturnsAtMost) {
  std::vector<float> r(20, 2.0f);
  r[5] = r[6] = std::numeric_limits<float>::quiet_NaN();  // two no-returns before beam 7
  r[13] = r[14] = r[15] = std::numeric_limits<float>::quiet_NaN();  // three after beam 12
  const sensors::Scan s = scanOf(r);
  const ClusterFeatures f = computeClusterFeatures(clusterOfBeams(s, 7, 12), s);
  EXPECT_NEAR(f[kFeatJumpPrev], (s.point(4) - s.point(7)).norm(), 1e-5);
  EXPECT_NEAR(f[kFeatRangeStepPrev], 0.0, 1e-5);
  EXPECT_FLOAT_EQ(f[kFeatJumpNext], kFeatureNoNeighbourM);
  EXPECT_FLOAT_EQ(f[kFeatNumPoints], 6.0f);
}

/// Training rows from synthetic rooms: legs positive, everything else negative.
void syntheticData(std::vector<ClusterFeatures>& x, std::vector<int>& y, int scenes, uint64_t seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> ux(1.0, 7.0), uy(-3.0, 3.0), uh(0.0, 3.14);
  const SyntheticLidar lidar = SyntheticLidar::make(360, M_PI, 12.0);
  for (int k = 0; k < scenes; ++k) {
    SyntheticScene scene = SyntheticScene::room(-1, -4, 8, 4);
    scene.walls.push_back({{3.0, -3.5}, {4.0, -2.5}});  // a cupboard edge
    const Eigen::Vector2d person(ux(rng), uy(rng));
    scene.addLegs(person, uh(rng));
    const sensors::Scan s = renderScan(scene, lidar, k + 1, rng);
    std::vector<uint8_t> all(s.size(), 0);
    for (std::size_t i = 0; i < s.size(); ++i) all[i] = s.isReturn(i);
    for (const auto& c : clusterScan(s, all, ClusterOptions{})) {
      x.push_back(computeClusterFeatures(c, s));
      y.push_back((c.centroid - person).norm() < 0.35 ? 1 : 0);
    }
  }
}

TEST(TreesDetector, TrainSaveLoadAndDetectLegs) {
  std::vector<ClusterFeatures> x;
  std::vector<int> y;
  syntheticData(x, y, 150, 3);
  const std::string dir = testing::makeTempDir();
  TreesTrainOptions to;
  to.max_trees = 20;
  const auto sum = trainTreesModel(x, y, to, dir + "/m.yml.gz");
  EXPECT_GT(sum.positives, 150u);
  EXPECT_GT(sum.negatives, 150u);
  EXPECT_LT(sum.train_error, 0.02);

  LearnedDetectorOptions lo;
  lo.model = dir + "/m.yml.gz";
  DetectorOptions o;
  o.detector = "trees";
  o.use_background = false;
  o.learned = lo;
  DetectionPipeline p("synthetic", site::MountHeight::kLeg, o);
  EXPECT_EQ(p.personDetector().name(), "trees");
  // Held-out scenes (another seed): one person each.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> ux(1.5, 6.5), uy(-2.5, 2.5);
  const SyntheticLidar lidar = SyntheticLidar::make(360, M_PI, 12.0);
  int found = 0, false_pos = 0;
  for (int k = 0; k < 40; ++k) {
    SyntheticScene scene = SyntheticScene::room(-1, -4, 8, 4);
    scene.walls.push_back({{3.0, -3.5}, {4.0, -2.5}});
    const Eigen::Vector2d person(ux(rng), uy(rng));
    scene.addLegs(person, 0.3 * k);
    const auto d = p.process(renderScan(scene, lidar, 1000 + k, rng));
    for (const auto& det : d.detections) {
      if ((det.position_m - person).norm() < 0.2) ++found;
      else ++false_pos;
    }
  }
  EXPECT_GE(found, 38);
  EXPECT_LE(false_pos, 2);
}

TEST(TreesDetector, MissingCorruptOrMismatchedModelIsAConfigErrorNamingTheFile) {
  const std::string dir = testing::makeTempDir();
  auto message = [](const std::string& path) {
    LearnedDetectorOptions o;
    o.model = path;
    try {
      TreesDetector d(o);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = message(dir + "/none.yml");
  EXPECT_NE(missing.find(dir + "/none.yml"), std::string::npos) << missing;
  EXPECT_NE(missing.find("not found"), std::string::npos) << missing;
  std::ofstream(dir + "/garbage.yml") << "%YAML:1.0\nthis: [is not, a forest\n";
  const std::string corrupt = message(dir + "/garbage.yml");
  EXPECT_NE(corrupt.find(dir + "/garbage.yml"), std::string::npos) << corrupt;
  std::ofstream(dir + "/empty.yml") << "";
  EXPECT_NE(message(dir + "/empty.yml").find(dir + "/empty.yml"), std::string::npos);
  std::ofstream(dir + "/binary.yml.gz") << std::string("\x1f\x8b\x08\x00garbage", 12);
  EXPECT_NE(message(dir + "/binary.yml.gz").find("binary.yml.gz"), std::string::npos);
}

TEST(TreesDetector, ShippedModelLoads) {
  const std::string path = defaultModelPath("trees");
  EXPECT_EQ(path, testing::sourceDir() + "/maps/models/trees_legs.yml.gz");
  const auto d = makePersonDetector("trees", {}, {});
  EXPECT_EQ(d->name(), "trees");
}

}  // namespace
}  // namespace laflector::detection
