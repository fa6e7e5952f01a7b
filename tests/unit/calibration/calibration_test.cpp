#include <cmath>
#include <memory>
#include <iostream>
#include <limits>
#include <random>

#include <ceres/cost_function.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include "calibration/bump_check.h"
#include "calibration/calibrator.h"
#include "calibration/correlative_search.h"
#include "calibration/cost_functions.h"
#include "calibration/likelihood_field.h"
#include "calibration/people.h"
#include "synthetic_site.h"

namespace laflector::calibration {
namespace {

using geometry::degToRad;
using geometry::Pose2;
using geometry::radToDeg;

// Relative error of `est` against `truth`, both expressed relative to sensor 0.
void relativeError(const std::vector<Pose2>& est, const std::vector<Pose2>& truth, int k, double& dt_m,
                   double& dyaw_deg) {
  const Pose2 e = est[0].inverse() * est[k];
  const Pose2 t = truth[0].inverse() * truth[k];
  dt_m = std::hypot(e.x - t.x, e.y - t.y);
  dyaw_deg = std::abs(radToDeg(geometry::wrapAngle(e.yaw - t.yaw)));
}

TEST(AngleManifold, PlusMinusInvariants) {
  std::unique_ptr<ceres::Manifold> m(angleManifold());
  ASSERT_EQ(m->AmbientSize(), 1);
  ASSERT_EQ(m->TangentSize(), 1);
  const double xs[] = {0.0, 1.0, -2.5, 3.1, -3.1, M_PI - 1e-9};
  const double ds[] = {0.0, 0.3, -0.7, 1.5, -2.9};
  for (double x : xs) {
    double y;
    const double zero = 0.0;
    ASSERT_TRUE(m->Plus(&x, &zero, &y));
    EXPECT_NEAR(geometry::wrapAngle(y - x), 0.0, 1e-12);  // Plus(x, 0) == x
    double mxx;
    ASSERT_TRUE(m->Minus(&x, &x, &mxx));
    EXPECT_NEAR(mxx, 0.0, 1e-12);  // Minus(x, x) == 0
    for (double d : ds) {
      double xp, back;
      ASSERT_TRUE(m->Plus(&x, &d, &xp));
      EXPECT_GE(xp, -M_PI);
      EXPECT_LT(xp, M_PI);
      ASSERT_TRUE(m->Minus(&xp, &x, &back));
      EXPECT_NEAR(back, d, 1e-12);  // Minus(Plus(x, d), x) == d for |d| < pi
      for (double y2 : xs) {
        double diff, again;
        ASSERT_TRUE(m->Minus(&y2, &x, &diff));
        ASSERT_TRUE(m->Plus(&x, &diff, &again));
        EXPECT_NEAR(geometry::wrapAngle(again - y2), 0.0, 1e-12);  // Plus(x, Minus(y, x)) == y
        EXPECT_LE(std::abs(diff), M_PI + 1e-12);
      }
    }
    double jp, jm;
    ASSERT_TRUE(m->PlusJacobian(&x, &jp));
    ASSERT_TRUE(m->MinusJacobian(&x, &jm));
    EXPECT_NEAR(jp, 1.0, 1e-12);
    EXPECT_NEAR(jm, 1.0, 1e-12);
  }
}

// Checks every Jacobian of `f` against central differences at `params`.
void expectJacobiansMatch(const ceres::CostFunction& f, std::vector<std::vector<double>> params, double tol) {
  const int nr = f.num_residuals();
  const auto& sizes = f.parameter_block_sizes();
  ASSERT_EQ(sizes.size(), params.size());
  std::vector<const double*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  std::vector<double> r(nr);
  std::vector<std::vector<double>> jac(sizes.size());
  std::vector<double*> jptrs;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    jac[b].resize(static_cast<std::size_t>(nr) * sizes[b]);
    jptrs.push_back(jac[b].data());
  }
  ASSERT_TRUE(f.Evaluate(ptrs.data(), r.data(), jptrs.data()));
  const double h = 1e-6;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    for (int k = 0; k < sizes[b]; ++k) {
      std::vector<double> rp(nr), rm(nr);
      const double keep = params[b][k];
      params[b][k] = keep + h;
      ASSERT_TRUE(f.Evaluate(ptrs.data(), rp.data(), nullptr));
      params[b][k] = keep - h;
      ASSERT_TRUE(f.Evaluate(ptrs.data(), rm.data(), nullptr));
      params[b][k] = keep;
      for (int i = 0; i < nr; ++i) {
        const double numeric = (rp[i] - rm[i]) / (2 * h);
        EXPECT_NEAR(jac[b][static_cast<std::size_t>(i) * sizes[b] + k], numeric, tol)
            << "block " << b << " param " << k << " residual " << i;
      }
    }
  }
}

TEST(CostFunctions, PointToFieldResidualAndJacobians) {
  // One wall along y = 2 (sensor j frame).
  LikelihoodField field({}, {{Eigen::Vector2d(-5, 2), Eigen::Vector2d(5, 2)}}, {});
  const Eigen::Vector2d p_i(1.0, 0.5);
  const double sigma = 0.02;
  std::unique_ptr<ceres::CostFunction> f(pointToFieldCost(field, p_i, sigma));
  // Poses: i at (0.3, 1.0, 0.2), j at (0.1, -0.2, -0.1): residual = D(q)/sigma.
  const Pose2 Ti(0.3, 1.0, 0.2), Tj(0.1, -0.2, -0.1);
  const Eigen::Vector2d q = Tj.inverse() * (Ti * p_i);
  std::vector<std::vector<double>> params = {{Ti.x, Ti.y}, {Ti.yaw}, {Tj.x, Tj.y}, {Tj.yaw}};
  std::vector<const double*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  double r = 0.0;
  ASSERT_TRUE(f->Evaluate(ptrs.data(), &r, nullptr));
  EXPECT_NEAR(r * sigma, std::abs(q.y() - 2.0), 2e-3);
  expectJacobiansMatch(*f, params, 1e-4);
}

TEST(CostFunctions, CentroidPairResidualAndJacobians) {
  const Eigen::Vector2d a(2.0, 1.0), b(-1.0, 0.5);
  std::unique_ptr<ceres::CostFunction> f(centroidPairCost(a, b, 0.05));
  const Pose2 Ti(1.0, 2.0, 0.7), Tj(-0.5, 0.3, 2.0);
  std::vector<std::vector<double>> params = {{Ti.x, Ti.y}, {Ti.yaw}, {Tj.x, Tj.y}, {Tj.yaw}};
  std::vector<const double*> ptrs;
  for (auto& p : params) ptrs.push_back(p.data());
  double r[2];
  ASSERT_TRUE(f->Evaluate(ptrs.data(), r, nullptr));
  const Eigen::Vector2d expect = (Ti * a - Tj * b) / 0.05;
  EXPECT_NEAR(r[0], expect.x(), 1e-12);
  EXPECT_NEAR(r[1], expect.y(), 1e-12);
  expectJacobiansMatch(*f, params, 1e-6);
}

TEST(LikelihoodField, DistanceToSegment) {
  LikelihoodField field({}, {{Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0)}}, {});
  EXPECT_NEAR(field.distance({1.0, 0.2}), 0.2, 0.01);
  EXPECT_NEAR(field.distance({1.0, -0.1}), 0.1, 0.01);
  EXPECT_NEAR(field.distance({2.3, 0.0}), 0.3, 0.01);
  EXPECT_NEAR(field.distance({1.0, 0.9}), 0.5, 1e-9);  // truncated
  EXPECT_NEAR(field.distance({50.0, 0.0}), 0.5, 1e-9);  // outside the grid
}

TEST(StaticEnvironment, BeamAtHandlesNegativeIncrement) {
  StaticEnvironment env;
  env.angle_min_rad = degToRad(135.0);
  env.angle_increment_rad = -degToRad(0.5);
  env.static_range_m.assign(541, 1.0f);
  EXPECT_EQ(env.beamAt(degToRad(135.0)), 0);
  EXPECT_EQ(env.beamAt(degToRad(-135.0)), 540);
  EXPECT_EQ(env.beamAt(0.0), 270);
  EXPECT_EQ(env.beamAt(degToRad(180.0)), -1);
  StaticEnvironment pos = env;
  pos.angle_min_rad = -degToRad(135.0);
  pos.angle_increment_rad = degToRad(0.5);
  EXPECT_EQ(pos.beamAt(degToRad(-135.0)), 0);
  EXPECT_EQ(pos.beamAt(degToRad(90.0)), 450);
  EXPECT_EQ(pos.beamAt(degToRad(-170.0)), -1);
}

// A beam that returns nothing in most scans is open floor out to the
// sensor's range (people there must be seen); one that returns something
// unstable is unknown; a wall is free up to the wall.
TEST(StaticEnvironment, OpenBeamsAreFreeOutToTheSensorsRange) {
  std::vector<sensors::Scan> scans;
  for (int k = 0; k < 20; ++k) {
    sensors::Scan s;
    s.sensor = "s";
    s.stamp_ns = k * 100'000'000LL;
    s.angle_min_rad = 0.0f;
    s.angle_increment_rad = static_cast<float>(degToRad(1.0));
    s.range_min_m = 0.1f;
    s.range_max_m = 12.0f;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // beam 0: a wall at 3 m; 1: nothing (NaN); 2: nothing (beyond range_max);
    // 3: nothing in 3 of 20 scans, else a wall at 5 m; 4: jumping returns;
    // 5: an invalid (negative) value, never open.
    s.ranges_m = {3.0f, nan, 30.0f, k < 3 ? nan : 5.0f, k % 3 == 0 ? 2.0f : (k % 3 == 1 ? 4.5f : 7.0f), -1.0f};
    scans.push_back(s);
  }
  const StaticEnvironment env = buildStaticEnvironment(scans);
  ASSERT_EQ(env.open_beam.size(), 6u);
  EXPECT_NEAR(env.freeRangeAt(degToRad(0.0)), 3.0, 1e-4);
  EXPECT_DOUBLE_EQ(env.freeRangeAt(degToRad(1.0)), 12.0);
  EXPECT_DOUBLE_EQ(env.freeRangeAt(degToRad(2.0)), 12.0);
  EXPECT_NEAR(env.freeRangeAt(degToRad(3.0)), 5.0, 1e-4);
  EXPECT_TRUE(std::isnan(env.freeRangeAt(degToRad(4.0))));
  EXPECT_TRUE(std::isnan(env.freeRangeAt(degToRad(5.0))));
  EXPECT_TRUE(std::isnan(env.freeRangeAt(degToRad(40.0))));  // outside the field of view
  // Without the open-beam record (a background loaded from a file): unknown.
  StaticEnvironment loaded = env;
  loaded.open_beam.clear();
  EXPECT_TRUE(std::isnan(loaded.freeRangeAt(degToRad(1.0))));
}

SensorModel modelFrom(const testsite::World& w, const testsite::SimSensor& s, double duration_s, uint32_t seed,
                      const CalibrationOptions& o = {}) {
  SensorRecording rec{s.name, w.record(s, duration_s, seed)};
  return buildSensorModel(rec, o);
}

TEST(CorrelativeSearch, RecoversKnownOffsetInSyntheticRoom) {
  const testsite::World w = testsite::officeRoom();
  testsite::SimSensor a{"a", Pose2(2.0, 1.5, degToRad(30.0))};
  testsite::SimSensor b{"b", Pose2(7.5, 5.0, degToRad(-120.0))};
  b.negative_increment = true;
  const SensorModel ma = modelFrom(w, a, 2.0, 1), mb = modelFrom(w, b, 2.0, 2);
  const PairMatch m = correlativeSearch(ma.env, ma.field, mb.env, mb.field);
  const Pose2 truth = a.T_site_sensor.inverse() * b.T_site_sensor;
  EXPECT_LT(std::hypot(m.T_ref_src.x - truth.x, m.T_ref_src.y - truth.y), 0.05);
  EXPECT_LT(std::abs(radToDeg(geometry::wrapAngle(m.T_ref_src.yaw - truth.yaw))), 0.5);
  EXPECT_FALSE(m.ambiguous);
  EXPECT_GT(m.match_fraction, 0.5);
  EXPECT_GT(m.score, matchScore(ma.env, ma.field, mb.env, mb.field, Pose2(truth.x + 0.3, truth.y, truth.yaw)));
}

// Walkers crossing an open hall: no static surface in common at all.
testsite::World openHall() {
  testsite::World w;
  testsite::Walker p1{{{-3, -2}, {3, 1}, {2, 3}, {-2, 0}}, 1.1, 0.18, 0.0};
  testsite::Walker p2{{{2, -3}, {-1, 3}, {-3, 1}}, 0.9, 0.2, 1.0};
  w.walkers = {p1, p2};
  return w;
}

TEST(People, PeopleTermAloneRecoversRelativePose) {
  const testsite::World w = openHall();
  testsite::SimSensor a{"a", Pose2(-4.0, 0.0, degToRad(10.0))};
  testsite::SimSensor b{"b", Pose2(4.0, 1.0, degToRad(170.0))};
  a.fov_deg = b.fov_deg = 180.0;
  a.beams = b.beams = 361;
  b.time_offset_s = 0.037;  // unsynchronised sensors
  CalibrationOptions o;
  std::vector<std::unique_ptr<SensorModel>> models;
  models.push_back(std::make_unique<SensorModel>(modelFrom(w, a, 40.0, 3, o)));
  models.push_back(std::make_unique<SensorModel>(modelFrom(w, b, 40.0, 4, o)));
  ASSERT_TRUE(models[0]->env.points.empty());
  ASSERT_GE(models[0]->tracks.size(), 2u);
  const Pose2 truth = a.T_site_sensor.inverse() * b.T_site_sensor;

  // RANSAC on time-aligned pairs, without any prior.
  const auto pairs = timeAlignedPairs(models[0]->tracks, models[1]->tracks, o.people);
  const PeopleMatch pm = matchPeople(pairs, o.people);
  ASSERT_TRUE(pm.valid);
  EXPECT_LT(std::hypot(pm.T_i_j.x - truth.x, pm.T_i_j.y - truth.y), 0.05);
  EXPECT_LT(std::abs(radToDeg(geometry::wrapAngle(pm.T_i_j.yaw - truth.yaw))), 0.5);

  // The full pipeline, people term only.
  const CalibrationResult r = calibrateModels(models, o);
  double dt, dyaw;
  relativeError(r.T_site_sensor, {a.T_site_sensor, b.T_site_sensor}, 1, dt, dyaw);
  EXPECT_LT(dt, 0.03);
  EXPECT_LT(dyaw, 0.3);
  EXPECT_EQ(r.quality[1].initial_from, "people");
  EXPECT_GT(r.quality[1].people_pairs, 100);
  EXPECT_TRUE(r.usable);
}

TEST(Calibrate, ThreeSensorsInSyntheticRoom) {
  testsite::World w = testsite::officeRoom();
  w.walkers.push_back({{{1, 1}, {8, 2}, {8, 6}, {2, 6}}, 1.0, 0.18, 0.0});
  std::vector<testsite::SimSensor> ss = {{"a", Pose2(1.0, 1.0, degToRad(45.0))},
                                         {"b", Pose2(9.0, 6.0, degToRad(-135.0))},
                                         {"c", Pose2(5.0, 3.0, degToRad(100.0))}};
  ss[2].negative_increment = true;
  std::vector<SensorRecording> recs;
  std::vector<Pose2> truth;
  for (std::size_t k = 0; k < ss.size(); ++k) {
    recs.push_back({ss[k].name, w.record(ss[k], 10.0, 10 + static_cast<uint32_t>(k))});
    truth.push_back(ss[k].T_site_sensor);
  }
  CalibrationOptions o;
  o.pinned_pose = truth[0];
  const CalibrationResult r = calibrate(recs, o);
  ASSERT_EQ(r.T_site_sensor.size(), 3u);
  EXPECT_TRUE(r.usable);
  for (int k = 1; k < 3; ++k) {
    double dt, dyaw;
    relativeError(r.T_site_sensor, truth, k, dt, dyaw);
    EXPECT_LT(dt, 0.02) << k;
    EXPECT_LT(dyaw, 0.3) << k;
    // Pinned at its true pose, so absolute poses match too.
    EXPECT_LT(std::hypot(r.T_site_sensor[k].x - truth[k].x, r.T_site_sensor[k].y - truth[k].y), 0.02);
    EXPECT_TRUE(r.quality[k].well_constrained) << r.quality[k].warning;
    EXPECT_LT(r.quality[k].residual_rms_m, 0.02);
    EXPECT_GT(r.quality[k].overlap_fraction, 0.3);
  }
  EXPECT_TRUE(r.quality[0].pinned);
}

TEST(Calibrate, CorridorIsReportedPoorlyConstrained) {
  testsite::World w;
  w.walls = {{{-20, -1}, {20, -1}}, {{-20, 1}, {20, 1}}};
  std::vector<testsite::SimSensor> ss = {{"a", Pose2(0.0, 0.0, 0.0)}, {"b", Pose2(3.0, 0.2, degToRad(180.0))}};
  for (auto& s : ss) s.range_max_m = 8.0;
  std::vector<SensorRecording> recs;
  for (std::size_t k = 0; k < ss.size(); ++k) recs.push_back({ss[k].name, w.record(ss[k], 1.0, 20 + static_cast<uint32_t>(k))});
  const CalibrationResult r = calibrate(recs);
  ASSERT_EQ(r.quality.size(), 2u);
  EXPECT_TRUE(r.quality[0].well_constrained);
  EXPECT_FALSE(r.quality[1].well_constrained);
  EXPECT_FALSE(r.quality[1].warning.empty());
  // The weak direction is the corridor's axis; the sigma along it is large.
  EXPECT_GT(std::abs(r.quality[1].weak_direction.x()), 0.95);
  EXPECT_GT(r.quality[1].sigma_xy_m, 0.05);
}

}  // namespace
}  // namespace laflector::calibration

namespace laflector::calibration {
namespace {

TEST(BumpCheck, DetectsBumpedSensorAndRecalibratesInPlace) {
  testsite::World w = testsite::officeRoom();
  w.walkers.push_back({{{1, 1}, {8, 2}, {8, 6}, {2, 6}}, 1.0, 0.18, 0.0});
  std::vector<testsite::SimSensor> ss = {{"a", Pose2(1.0, 1.0, degToRad(45.0))},
                                         {"b", Pose2(9.0, 6.0, degToRad(-135.0))},
                                         {"c", Pose2(5.0, 3.0, degToRad(100.0))}};
  std::vector<SensorRecording> recs;
  std::vector<Pose2> truth;
  for (std::size_t k = 0; k < ss.size(); ++k) {
    recs.push_back({ss[k].name, w.record(ss[k], 6.0, 30 + static_cast<uint32_t>(k))});
    truth.push_back(ss[k].T_site_sensor);
  }
  CalibrationOptions o;
  o.pinned_pose = truth[0];
  std::vector<std::unique_ptr<SensorModel>> models;
  const CalibrationResult r = calibrate(recs, o, &models);

  // Unmoved: the current scans match the background.
  const auto same = w.record(ss[2], 3.0, 40);
  const BumpCheckResult ok = checkBackground(models[2]->env, same);
  EXPECT_GE(ok.mismatch_fraction, 0.0);
  EXPECT_LT(ok.mismatch_fraction, 0.05);
  EXPECT_FALSE(ok.bumped);

  // Bumped by 0.15 m and 4 degrees.
  testsite::SimSensor moved = ss[2];
  moved.T_site_sensor = Pose2(5.1, 2.9, degToRad(104.0));
  const auto bumped_scans = w.record(moved, 6.0, 41);
  const BumpCheckResult bad = checkBackground(models[2]->env, bumped_scans);
  EXPECT_GT(bad.mismatch_fraction, 0.25);
  EXPECT_TRUE(bad.bumped);

  const CalibrationResult re = recalibrateSensor(models, r.T_site_sensor, 2, {"c", bumped_scans}, o);
  const Pose2 e = re.T_site_sensor[2];
  EXPECT_LT(std::hypot(e.x - moved.T_site_sensor.x, e.y - moved.T_site_sensor.y), 0.02);
  EXPECT_LT(std::abs(radToDeg(geometry::wrapAngle(e.yaw - moved.T_site_sensor.yaw))), 0.3);
  // The others did not move.
  EXPECT_NEAR(re.T_site_sensor[1].x, r.T_site_sensor[1].x, 1e-12);
  EXPECT_EQ(re.quality[2].initial_from, "recalibrated");
}

}  // namespace
}  // namespace laflector::calibration
