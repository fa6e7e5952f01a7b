// Bump detection and in-place recalibration on simulated sites (src/sim):
// one sensor knocked by 10 cm / 3 deg mid-recording; the others and a busy
// hall with 30 people must not be flagged.

#include <cstdio>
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
