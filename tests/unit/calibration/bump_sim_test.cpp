// Bump detection and in-place recalibration on simulated sites (src/sim):
// one sensor knocked by 10 cm / 3 deg mid-recording; the others and a busy
// hall with 30 people must not be flagged.

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <map>

#include <gtest/gtest.h>

#include "calibration/bump_check.h"
#include "common/error.h"
#include "mapping/background_model.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "testing/test_util.h"

namespace laflector::calibration {
namespace {

using geometry::degToRad;
using geometry::Pose2;
using geometry::radToDeg;

constexpr double kBumpT = 15.0;  // scenario time of the bump [s]

// Per sensor: the reference background learnt over the first `learn_s` of
// the recording (as laflector-calibrate learns it over its recording).
std::map<std::string, StaticEnvironment> references(const sim::SimOutput& out, double learn_s) {
  std::map<std::string, mapping::BackgroundModel> bg;
  const int64_t t0 = out.scenario.epoch_ns;
  for (const auto& s : out.scans) {
    if (s.stamp_ns - t0 > static_cast<int64_t>(learn_s * 1e9)) break;
    bg[s.sensor].update(s);
  }
  std::map<std::string, StaticEnvironment> refs;
  for (const auto& [name, m] : bg) refs[name] = staticEnvironmentFromBackground(m);
  return refs;
}

struct WatchFigures {
  double max_before = -1.0;       // largest windowed mismatch before the bump
  double max_after = -1.0;        // largest after it
  double bumped_after_s = -1.0;   // first BUMPED verdict, seconds after the bump
  double first_suspect_s = -1e9;  // first time excluded (scenario time)
  bool ever_excluded = false;
};

std::map<std::string, WatchFigures> watch(const sim::SimOutput& out, const std::map<std::string, StaticEnvironment>& refs,
                                          const BumpWatchOptions& o, double bump_t) {
  std::map<std::string, BumpWatch> w;
  for (const auto& [name, env] : refs) w.emplace(name, BumpWatch(env, o));
  std::map<std::string, WatchFigures> f;
  for (const auto& s : out.scans) {
    BumpWatch& bw = w.at(s.sensor);
    bw.add(s);
    WatchFigures& x = f[s.sensor];
    const double t = (s.stamp_ns - out.scenario.epoch_ns) * 1e-9;
    double& mx = t < bump_t ? x.max_before : x.max_after;
    mx = std::max(mx, bw.mismatch());
    if (!bw.useDetections() && !x.ever_excluded) {
      x.ever_excluded = true;
      x.first_suspect_s = t;
    }
    if (bw.state() == BumpState::kBumped && x.bumped_after_s < 0 && t >= bump_t) x.bumped_after_s = t - bump_t;
  }
  return f;
}

TEST(BumpSim, OnlyTheBumpedSensorIsFlaggedWithinSecondsOfTheBump) {
  const sim::Scenario sc = sim::makeScenario("multi", 1);
  sim::SimOptions so;
  so.duration_s = 30.0;
  so.bumps.push_back({"lab_se", kBumpT, Pose2(0.10, 0.0, degToRad(3.0))});
  so.write_bag = false;
  const sim::SimOutput out = sim::simulate(sc, so);
  // The true poses after the bump.
  const auto* before = out.site.findByName("lab_se");
  const auto* after = out.site_bumped.findByName("lab_se");
  ASSERT_TRUE(before && after);
  EXPECT_NEAR(std::hypot(after->pose->x - before->pose->x, after->pose->y - before->pose->y), 0.10, 1e-9);

  const auto refs = references(out, 10.0);
  ASSERT_EQ(refs.size(), 4u);
  const BumpWatchOptions o;
  const auto f = watch(out, refs, o, kBumpT);
  for (const auto& [name, x] : f) {
    std::printf("%-10s mismatch max before %.3f, after %.3f; BUMPED %.2f s after the bump\n", name.c_str(),
                x.max_before, x.max_after, x.bumped_after_s);
    EXPECT_GE(x.max_before, 0.0) << name;  // a verdict exists
    EXPECT_LT(x.max_before, o.check.threshold) << name;
    if (name == "lab_se") {
      EXPECT_GT(x.max_after, o.check.threshold);
      EXPECT_GE(x.bumped_after_s, o.hold_s);
      EXPECT_LT(x.bumped_after_s, o.hold_s + o.window_s + 1.0);
      EXPECT_GE(x.first_suspect_s, kBumpT);
    } else {
      EXPECT_LT(x.max_after, o.check.threshold) << name;
      EXPECT_FALSE(x.ever_excluded) << name;
    }
  }
}

TEST(BumpSim, NoFalseAlarmInACrowd) {
  // 30 people among four stands in a 20 x 15 m hall, six sensors.
  const sim::Scenario sc = sim::makeScenario("crowd", 1);
  sim::SimOptions so;
  so.duration_s = 40.0;
  so.write_bag = false;
  const sim::SimOutput out = sim::simulate(sc, so);
  const auto refs = references(out, 15.0);
  ASSERT_EQ(refs.size(), sc.sensors.size());
  const BumpWatchOptions o;
  const auto f = watch(out, refs, o, 1e9);
  for (const auto& [name, x] : f) {
    std::printf("crowd %-10s mismatch max %.3f\n", name.c_str(), x.max_before);
    EXPECT_LT(x.max_before, o.check.threshold) << name;
    EXPECT_FALSE(x.ever_excluded) << name;
  }
}

TEST(BumpSim, NoFalseAlarmWithDropoutsJitterTruncatedScansAndAStoppedSensor) {
  // `faults`: 2-3 % random no-returns, stamp jitter, truncated scans, 8 s of silence.
  const sim::Scenario sc = sim::makeScenario("faults", 1);
  sim::SimOptions so;
  so.write_bag = false;
  const sim::SimOutput out = sim::simulate(sc, so);
  const auto refs = references(out, 10.0);
  const BumpWatchOptions o;
  const auto f = watch(out, refs, o, 1e9);
  for (const auto& [name, x] : f) {
    std::printf("faults %-10s mismatch max %.3f\n", name.c_str(), x.max_before);
    EXPECT_GE(x.max_before, 0.0) << name;
    EXPECT_LT(x.max_before, 0.5 * o.check.threshold) << name;
    EXPECT_FALSE(x.ever_excluded) << name;
  }
}

}  // namespace
}  // namespace laflector::calibration

namespace laflector::calibration {
namespace {

TEST(BumpWatchOptions, ShippedDefaultsFileEqualsTheBuiltInDefaultsAndIsStrict) {
  const BumpWatchOptions d;
  const BumpWatchOptions f = BumpWatchOptions::fromYaml(testing::sourceDir() + "/maps/bump_default.yaml");
  EXPECT_EQ(f.check.match_tolerance_m, d.check.match_tolerance_m);
  EXPECT_EQ(f.check.threshold, d.check.threshold);
  EXPECT_EQ(f.check.min_beams, d.check.min_beams);
  EXPECT_EQ(f.window_s, d.window_s);
  EXPECT_EQ(f.hold_s, d.hold_s);
  EXPECT_EQ(f.exclude_bumped, d.exclude_bumped);
  EXPECT_EQ(f.auto_recalibrate, d.auto_recalibrate);
  EXPECT_EQ(f.recalibrate_collect_s, d.recalibrate_collect_s);
  EXPECT_EQ(f.recalibrate_max_residual_m, d.recalibrate_max_residual_m);
  EXPECT_EQ(f.recalibrate_min_overlap, d.recalibrate_min_overlap);
  const std::string bad = ::testing::TempDir() + "/bump_bad.yaml";
  {
    FILE* fp = std::fopen(bad.c_str(), "w");
    std::fputs("threshhold: 0.3\n", fp);
    std::fclose(fp);
  }
  try {
    BumpWatchOptions::fromYaml(bad);
    FAIL() << "unknown key accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("threshhold"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bump_bad.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace laflector::calibration

namespace laflector::calibration {
namespace {

// A 100-beam sensor facing a wall 5 m away on every beam.
StaticEnvironment wallReference() {
  StaticEnvironment env;
  env.sensor = "s";
  env.angle_min_rad = -0.5;
  env.angle_increment_rad = 0.01;
  env.static_range_m.assign(100, 5.0f);
  completeStaticEnvironment(env);
  return env;
}

sensors::Scan wallScan(double t_s, float range_m) {
  sensors::Scan s;
  s.sensor = "s";
  s.stamp_ns = static_cast<int64_t>(t_s * 1e9);
  s.angle_min_rad = -0.5f;
  s.angle_increment_rad = 0.01f;
  s.range_min_m = 0.05f;
  s.range_max_m = 20.0f;
  s.ranges_m.assign(100, range_m);
  return s;
}

TEST(BumpWatch, SuspectAtOnceBumpedAfterHoldOkAgainAfterHoldBelow) {
  BumpWatchOptions o;  // window 2 s, hold 3 s, threshold 0.15, 200 beams
  BumpWatch w(wallReference(), o);
  double t = 0;
  auto feed = [&](double until_s, float range_m) {
    for (; t < until_s - 1e-9; t += 0.1) w.add(wallScan(t, range_m));
  };
  feed(5.0, 5.0f);
  EXPECT_EQ(w.state(), BumpState::kOk);
  EXPECT_NEAR(w.mismatch(), 0.0, 1e-12);
  EXPECT_TRUE(w.useDetections());
  // Seen through the wall: 0.3 m behind it on every beam.
  feed(6.5, 5.3f);
  EXPECT_EQ(w.state(), BumpState::kSuspect);
  EXPECT_FALSE(w.useDetections());
  feed(9.5, 5.3f);
  EXPECT_EQ(w.state(), BumpState::kBumped);
  EXPECT_NEAR(w.mismatch(), 1.0, 1e-12);
  // A crowd in front of every beam: no evidence, no verdict, still bumped.
  feed(15.0, 2.0f);
  EXPECT_EQ(w.mismatch(), -1.0);
  EXPECT_EQ(w.state(), BumpState::kBumped);
  // Put back: OK again once below the threshold for hold_s (after the window clears).
  feed(17.0, 5.0f);
  EXPECT_EQ(w.state(), BumpState::kBumped);
  feed(21.0, 5.0f);
  EXPECT_EQ(w.state(), BumpState::kOk);
  EXPECT_TRUE(w.useDetections());
  EXPECT_NEAR(w.maxMismatch(), 1.0, 1e-12);
}

TEST(BumpWatch, PeopleInFrontOfTheWallsNeverRaiseTheMismatch) {
  BumpWatch w(wallReference(), BumpWatchOptions{});
  for (int k = 0; k < 100; ++k) {
    sensors::Scan s = wallScan(0.1 * k, 5.0f);
    for (int b = 0; b < 100; ++b)
      if ((b + k) % 3 != 0) s.ranges_m[static_cast<std::size_t>(b)] = 1.0f + 0.03f * static_cast<float>(b % 7);  // legs, bodies
    w.add(s);
    EXPECT_LE(w.mismatch(), 0.0);  // 0 or no verdict yet
    EXPECT_TRUE(w.useDetections());
  }
  EXPECT_EQ(w.maxMismatch(), 0.0);
}

TEST(BumpWatch, BackgroundFileGivesTheFarthestSurfaceAndSkipsOpenSpace) {
  mapping::BackgroundModel bg;
  // Beams 0..49 see a wall at 4 m; beams 50..99 see nothing (open space).
  for (int k = 0; k < 100; ++k) {
    sensors::Scan s = wallScan(0.1 * k, 4.0f);
    for (std::size_t b = 50; b < 100; ++b) s.ranges_m[b] = std::numeric_limits<float>::infinity();
    bg.update(s);
  }
  const StaticEnvironment env = staticEnvironmentFromBackground(bg);
  ASSERT_EQ(env.beams(), 100u);
  EXPECT_NEAR(env.static_range_m[10], 4.0, 0.02);
  EXPECT_TRUE(std::isnan(env.static_range_m[70]));
  EXPECT_GT(env.points.size(), 30u);
}

}  // namespace
}  // namespace laflector::calibration
