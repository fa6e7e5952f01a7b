// The per-sensor pipeline on synthetic scenes: person detections where the
// people are, nothing elsewhere.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "common/error.h"
#include "detection/detection_pipeline.h"
#include "detection/synthetic_scene.h"
#include "testing/test_util.h"

namespace laflector::detection {
namespace {

struct Scene {
  SyntheticScene room = SyntheticScene::room(-1, -4, 8, 4);
  SyntheticLidar lidar = SyntheticLidar::make(360, 3.14159265, 12.0);
  std::mt19937 rng{7};
  int64_t t_ns = 0;
  sensors::Scan next(const SyntheticScene& s) {
    t_ns += 100'000'000;
    return renderScan(s, lidar, t_ns, rng);
  }
  /// Learns the empty room for `seconds`.
  void learn(DetectionPipeline& p, double seconds) {
    for (int k = 0; k < seconds * 10; ++k) p.process(next(room));
  }
};

/// Detections within `tol` of each of `truth` (one each, greedy).
int matched(const SensorDetections& d, const std::vector<Eigen::Vector2d>& truth, double tol) {
  int n = 0;
  for (const auto& t : truth) {
    for (const auto& det : d.detections) {
      if ((det.position_m - t).norm() < tol) {
        ++n;
        break;
      }
    }
  }
  return n;
}

TEST(Pipeline, PersonInFrontOfAWallTorsoHeight) {
  Scene s;
  DetectionPipeline p("synthetic", site::MountHeight::kTorso);
  s.learn(p, 10);
  SyntheticScene scene = s.room;
  scene.circles.push_back({{4.0, 1.0}, 0.2});
  const auto d = p.process(s.next(scene));
  ASSERT_EQ(d.detections.size(), 1u);
  EXPECT_LT((d.detections[0].position_m - Eigen::Vector2d(4.0, 1.0)).norm(), 0.1);
  EXPECT_GT(d.detections[0].likelihood, 0.8);
  EXPECT_EQ(d.sensor, "synthetic");
  EXPECT_EQ(d.stamp_ns, s.t_ns);
  for (const auto& q : p.movingPoints()) EXPECT_LT(std::abs((q - Eigen::Vector2d(4.0, 1.0)).norm() - 0.2), 0.05);
}

TEST(Pipeline, PersonTouchingAWall) {
  Scene s;
  DetectionPipeline p("synthetic", site::MountHeight::kTorso);
  s.learn(p, 10);
  SyntheticScene scene = s.room;
  const Eigen::Vector2d centre(7.8, 0.5);  // back against the wall at x = 8
  scene.circles.push_back({centre, 0.2});
  int hits = 0;
  for (int k = 0; k < 20; ++k) {
    const auto d = p.process(s.next(scene));
    hits += matched(d, {centre}, 0.15) == 1 && d.detections.size() == 1;
  }
  EXPECT_EQ(hits, 20);
}

TEST(Pipeline, LegsTouchingAWallLegHeight) {
  Scene s;
  DetectionPipeline p("synthetic", site::MountHeight::kLeg);
  s.learn(p, 10);
  SyntheticScene scene = s.room;
  // Heels 2 cm from the wall at y = 4, facing the sensor.
  const Eigen::Vector2d centre(3.0, 4.0 - 0.08);
  scene.addLegs(centre, -1.57, 0.22);
  int hits = 0;
  for (int k = 0; k < 20; ++k) hits += matched(p.process(s.next(scene)), {centre}, 0.15);
  EXPECT_GE(hits, 18);
}

TEST(Pipeline, TwoPeopleSideBySideAreTwoDetections) {
  for (auto mount : {site::MountHeight::kTorso, site::MountHeight::kLeg}) {
    Scene s;
    DetectionPipeline p("synthetic", mount);
    s.learn(p, 10);
    SyntheticScene scene = s.room;
    const Eigen::Vector2d a(3.5, 0.27), b(3.5, -0.27);  // shoulders 0.14 m apart
    if (mount == site::MountHeight::kTorso) {
      scene.circles.push_back({a, 0.2});
      scene.circles.push_back({b, 0.2});
    } else {
      scene.addLegs(a, 0.0, 0.2);
      scene.addLegs(b, 0.0, 0.2);
    }
    int ok = 0;
    for (int k = 0; k < 20; ++k) {
      const auto d = p.process(s.next(scene));
      ok += d.detections.size() == 2 && matched(d, {a, b}, 0.15) == 2;
    }
    EXPECT_EQ(ok, 20) << (mount == site::MountHeight::kTorso ? "torso" : "leg");
  }
}

TEST(Pipeline, ASurfaceCutByANearerClusterIsAttachedToIt) {
  // A body 3 m away and a flat board 0.5 m behind it to one side: the beams
  // past the body's edge end on the board (attached: no free space between,
  // the board's end hidden by the body); moved 0.1 m farther out, beams
  // between them reach the wall behind (free space: not attached).
  for (const double start_y : {0.1, 0.34}) {
    Scene s;
    DetectionPipeline p("synthetic", site::MountHeight::kTorso);
    s.learn(p, 10);
    SyntheticScene scene = s.room;
    scene.circles.push_back({{3.0, 0.0}, 0.2});
    scene.walls.push_back({{3.5, start_y}, {3.5, start_y + 0.3}});
    const auto d = p.process(s.next(scene));
    const Detection* board = nullptr;
    const Detection* body = nullptr;
    for (const auto& det : d.detections) {
      if (det.position_m.x() > 3.3) board = &det;
      if ((det.position_m - Eigen::Vector2d(3.0, 0.0)).norm() < 0.2) body = &det;
    }
    ASSERT_NE(board, nullptr) << start_y;
    ASSERT_NE(body, nullptr) << start_y;
    EXPECT_FALSE(body->attached) << "the nearer one is not cut by the board";
    if (start_y < 0.2) {
      EXPECT_TRUE(board->attached);
      EXPECT_LT((board->attached_to_m - Eigen::Vector2d(2.85, 0.0)).norm(), 0.15) << "the body's cluster";
    } else {
      EXPECT_FALSE(board->attached) << "the wall seen between them";
    }
  }
  // Off.
  DetectorOptions off;
  off.attached_gap_beams = -1;
  Scene s;
  DetectionPipeline p("synthetic", site::MountHeight::kTorso, off);
  s.learn(p, 10);
  SyntheticScene scene = s.room;
  scene.circles.push_back({{3.0, 0.0}, 0.2});
  scene.walls.push_back({{3.5, 0.1}, {3.5, 0.4}});
  for (const auto& det : p.process(s.next(scene)).detections) EXPECT_FALSE(det.attached);
}

TEST(Pipeline, PeopleFarAwayAreNotMerged) {
  // Two people 0.7 m apart at 7 m: the beam gap is 6 cm there; a fixed
  // 0.10 m split would still hold, but sparse far legs must not be lost.
  Scene s;
  DetectionPipeline p("synthetic", site::MountHeight::kLeg);
  s.room = SyntheticScene::room(-1, -5, 12, 5);
  s.learn(p, 10);
  SyntheticScene scene = s.room;
  const Eigen::Vector2d a(7.0, 0.35), b(7.0, -0.35);
  scene.addLegs(a);
  scene.addLegs(b);
  int ok = 0;
  for (int k = 0; k < 20; ++k) ok += matched(p.process(s.next(scene)), {a, b}, 0.15) == 2;
  EXPECT_GE(ok, 18);
}

TEST(Pipeline, WithoutBackgroundEveryReturnIsClassified) {
  // A moving platform: no background. The room walls are long clusters (not
  // people); the person in the middle of the room is found.
  Scene s;
  DetectorOptions o;
  o.use_background = false;
  DetectionPipeline p("synthetic", site::MountHeight::kTorso, o);
  EXPECT_EQ(p.background(), nullptr);
  SyntheticScene scene = s.room;
  scene.circles.push_back({{3.0, -1.0}, 0.2});
  const auto d = p.process(s.next(scene));
  EXPECT_EQ(matched(d, {{3.0, -1.0}}, 0.1), 1);
  int returns = 0;
  const auto scan = s.next(scene);
  for (std::size_t i = 0; i < scan.size(); ++i) returns += scan.isReturn(i);
  p.process(scan);
  EXPECT_EQ(static_cast<int>(p.movingPoints().size()), returns);
  for (const auto& det : d.detections) {
    if ((det.position_m - Eigen::Vector2d(3.0, -1.0)).norm() > 0.1) {
      EXPECT_LT(det.likelihood, 0.5);
    }
  }
}

// Returns in the last max(5 cm, 1 %) of the range flicker (a surface at the
// range limit returns in some scans only) and are never moving points; a
// person well inside the range is still seen.
TEST(Pipeline, ReturnsAtTheRangeLimitAreNeverMovingPoints) {
  auto run = [](const DetectorOptions& o, const Eigen::Vector2d& legs) {
    Scene s;
    s.lidar = SyntheticLidar::make(720, 3.14159265, 6.0);  // the far wall (x = 8 m) is out of range
    DetectionPipeline p("synthetic", site::MountHeight::kLeg, o);
    s.learn(p, 10);
    SyntheticScene scene = s.room;
    scene.addLegs(legs, 1.57);  // side by side across the beam
    int hits = 0;
    for (int k = 0; k < 20; ++k) hits += matched(p.process(s.next(scene)), {legs}, 0.25);
    return hits;
  };
  DetectorOptions defaults, off;
  off.range_limit_margin_m = 0.0;
  off.range_limit_margin_rel = 0.0;
  // Legs whose returns lie at 5.95-5.98 m, inside the last 6 cm of the range.
  EXPECT_EQ(run(off, {6.12, 0.0}), 20) << "without the margin they are detected";
  EXPECT_EQ(run(defaults, {6.12, 0.0}), 0) << "with it they are not";
  EXPECT_EQ(run(defaults, {5.5, 0.0}), 20) << "0.5 m short of the limit";
}

TEST(DetectorOptions, RangeLimitMarginOutOfRangeIsAConfigError) {
  DetectorOptions o;
  o.range_limit_margin_rel = 0.7;
  EXPECT_THROW(o.validate("test"), ConfigError);
  o.range_limit_margin_rel = 0.01;
  o.range_limit_margin_m = -1;
  EXPECT_THROW(o.validate("test"), ConfigError);
}

TEST(Pipeline, EmptyRoomGivesNoDetections) {
  Scene s;
  DetectionPipeline p("synthetic", site::MountHeight::kLeg);
  s.learn(p, 10);
  std::size_t n = 0;
  for (int k = 0; k < 100; ++k) n += p.process(s.next(s.room)).detections.size();
  EXPECT_EQ(n, 0u);
}

TEST(DetectorOptions, StrictYaml) {
  const std::string dir = testing::makeTempDir();
  std::ofstream(dir + "/ok.yaml") << "detector: heuristic\nbackground: {absorb_after_s: 60}\n"
                                     "cluster: {min_points: 2}\nheuristic: {leg_pair_max_m: 0.4}\n";
  std::ofstream(dir + "/typo.yaml") << "cluster: {min_pionts: 2}\n";
  std::ofstream(dir + "/name.yaml") << "detector: yolo\n";  // not a detector (cnn and trees are)
  const auto o = DetectorOptions::fromYaml(dir + "/ok.yaml");
  EXPECT_DOUBLE_EQ(o.background.absorb_after_s, 60.0);
  EXPECT_EQ(o.cluster.min_points, 2);
  EXPECT_DOUBLE_EQ(o.heuristic.leg_pair_max_m, 0.4);
  try {
    DetectorOptions::fromYaml(dir + "/typo.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("min_pionts"), std::string::npos);
  }
  EXPECT_THROW(DetectorOptions::fromYaml(dir + "/name.yaml"), ConfigError);
}

TEST(DetectorOptions, MovingSensorOptionsAreStrictAndTurnTheBackgroundOff) {
  const std::string dir = testing::makeTempDir();
  std::ofstream(dir + "/moving.yaml") << "detector: trees\nmoving: {map_static_radius_m: 0.2, evidence_beam_step: 1}\n";
  std::ofstream(dir + "/typo.yaml") << "moving: {map_radius: 0.2}\n";
  std::ofstream(dir + "/bad.yaml") << "moving: {evidence_beam_step: 0}\n";
  const auto o = DetectorOptions::fromYaml(dir + "/moving.yaml");
  EXPECT_DOUBLE_EQ(o.moving.map_static_radius_m, 0.2);
  try {
    DetectorOptions::fromYaml(dir + "/typo.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("map_radius"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DetectorOptions::fromYaml(dir + "/bad.yaml"), ConfigError);
  // On a platform: no per-beam background; the evidence grid fed every 0.1 s
  // and every beam, unless the site's map says what stays put.
  const DetectorOptions no_map = forMovingSensor(o, false);
  EXPECT_FALSE(no_map.use_background);
  EXPECT_TRUE(no_map.evidence.enabled);
  EXPECT_DOUBLE_EQ(no_map.evidence.update_period_s, 0.1);
  EXPECT_EQ(no_map.evidence.beam_step, 1);
  EXPECT_EQ(no_map.detector, "trees");
  EXPECT_FALSE(forMovingSensor(o, true).evidence.enabled);
  DetectorOptions with = o;
  with.moving.evidence_with_map = true;
  EXPECT_TRUE(forMovingSensor(with, true).evidence.enabled);
  // Clusters must cover the beams an 8 cm surface gives at their range
  // (static sensors: off, as before).
  EXPECT_DOUBLE_EQ(o.cluster.min_width_m, 0.0);
  EXPECT_DOUBLE_EQ(no_map.cluster.min_width_m, 0.08);
  std::ofstream(dir + "/width.yaml") << "moving: {cluster_min_width_m: 1.5}\n";
  EXPECT_THROW(DetectorOptions::fromYaml(dir + "/width.yaml"), ConfigError);
}

}  // namespace
}  // namespace laflector::detection
