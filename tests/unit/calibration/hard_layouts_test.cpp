// Calibration where the static geometry is ambiguous (issue 18): corridors,
// open halls, a symmetric room, sensors sharing little structure. Errors
// against the simulator's true poses (relative to the pinned first sensor).
//
// The ctest cases run a light subset; the full sweep (every layout, 5 runs,
// both kinds of walks) is scripts/calibration_scores.sh, which runs this
// binary with CALIB_HARD_LAYOUTS / CALIB_HARD_RUNS / CALIB_HARD_WALKS set and
// the SweepFromEnvironment case enabled.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "hard_layouts.h"

namespace laflector::calibration::hard {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct Summary {
  int sensors = 0, well = 0, well_far = 0;
  std::vector<double> well_m, well_deg, all_m, all_deg;
};

void print(const LayoutOutcome& o) {
  for (const auto& so : o.sensors) {
    std::printf("%-14s %3d %-8s %-8s %8.2f %8.3f %-10s %d\n", o.layout.c_str(), o.run,
                o.walks == Walks::kBetween ? "between" : "random", so.sensor.c_str(), so.error_m * 100,
                so.error_deg, so.verdict.c_str(), so.well_constrained ? 1 : 0);
  }
  std::fflush(stdout);
}

void add(const LayoutOutcome& o, Summary& s) {
  for (const auto& so : o.sensors) {
    ++s.sensors;
    s.all_m.push_back(so.error_m);
    s.all_deg.push_back(so.error_deg);
    if (so.well_constrained) {
      ++s.well;
      s.well_m.push_back(so.error_m);
      s.well_deg.push_back(so.error_deg);
      if (so.error_m > 0.10) ++s.well_far;
    }
  }
}

void printSummary(const std::string& what, const Summary& s) {
  const double wm = s.well_m.empty() ? 0 : *std::max_element(s.well_m.begin(), s.well_m.end());
  const double wd = s.well_deg.empty() ? 0 : *std::max_element(s.well_deg.begin(), s.well_deg.end());
  const double am = s.all_m.empty() ? 0 : *std::max_element(s.all_m.begin(), s.all_m.end());
  std::printf(
      "SUMMARY %-24s well constrained %2d/%2d; their error median %.2f cm %.3f deg, worst %.2f cm %.3f deg; "
      "well constrained > 10 cm: %d; all sensors worst %.1f cm\n",
      what.c_str(), s.well, s.sensors, median(s.well_m) * 100, median(s.well_deg), wm * 100, wd, s.well_far, am * 100);
  std::fflush(stdout);
}

// The figures issue 18 asks for, over the sensors the report calls well constrained.
void expectIssueFigures(const Summary& s) {
  if (s.well == 0) return;
  EXPECT_LE(median(s.well_m), 0.01);
  EXPECT_LE(median(s.well_deg), 0.1);
  EXPECT_LE(*std::max_element(s.well_m.begin(), s.well_m.end()), 0.03);
  EXPECT_LE(*std::max_element(s.well_deg.begin(), s.well_deg.end()), 0.3);
  EXPECT_EQ(s.well_far, 0);
}

// Run 1 of every layout, both kinds of walks: a pose the report calls well
// constrained is right (within the issue's worst-case bound), and a sensor it
// does not call well constrained says why and what to record. In run 1 the
// geometry lets every sensor be placed, and every one is (measured: worst
// 2.05 cm / 0.017 deg, little_shared's lidar_c; the others <= 1.14 cm).
struct Case {
  std::string layout;
  Walks walks;
};
class HardLayoutRun1 : public ::testing::TestWithParam<Case> {};

TEST_P(HardLayoutRun1, WellConstrainedPosesAreRightAndTheOthersSayWhatToRecord) {
  const LayoutOutcome o = runHardLayout(GetParam().layout, 1, GetParam().walks);
  print(o);
  int well = 0;
  for (std::size_t k = 0; k < o.sensors.size(); ++k) {
    const SensorOutcome& so = o.sensors[k];
    const SensorQuality& q = o.result.quality[k + 1];
    EXPECT_TRUE(so.well_constrained) << so.sensor << ": " << so.verdict << " " << q.warning;
    if (so.well_constrained) {
      ++well;
      EXPECT_LE(so.error_m, 0.03) << so.sensor;
      EXPECT_LE(so.error_deg, 0.1) << so.sensor;
      EXPECT_EQ(so.verdict, "ok") << so.sensor;
    } else {
      EXPECT_FALSE(q.warning.empty()) << so.sensor;
      EXPECT_NE(q.advice.find("record people walking from"), std::string::npos) << so.sensor << ": " << q.advice;
    }
    if (q.ambiguous) {
      EXPECT_EQ(so.verdict, "ambiguous");
      EXPECT_NE(q.warning.find("ambiguous"), std::string::npos) << q.warning;
      int alive = 0;
      for (const auto& h : q.alternatives) alive += !h.ruled_out_by_people;
      EXPECT_GE(alive, 1) << so.sensor << ": an ambiguous sensor lists its alternatives";
    }
  }
  std::printf("well constrained %d of %zu\n", well, o.sensors.size());
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, HardLayoutRun1,
    ::testing::Values(Case{"corridor_22", Walks::kRandom}, Case{"corridor_22", Walks::kBetween},
                      Case{"corridor_16", Walks::kRandom}, Case{"corridor_16", Walks::kBetween},
                      Case{"hall_24", Walks::kRandom}, Case{"hall_24", Walks::kBetween},
                      Case{"hall_18", Walks::kRandom}, Case{"hall_18", Walks::kBetween},
                      Case{"mirror_room", Walks::kRandom}, Case{"mirror_room", Walks::kBetween},
                      Case{"little_shared", Walks::kRandom}, Case{"little_shared", Walks::kBetween}),
    [](const ::testing::TestParamInfo<Case>& i) {
      return i.param.layout + (i.param.walks == Walks::kBetween ? "_between" : "_random");
    });

// The issue's case: in a corridor that looks the same from both ends, the
// sensor at the far end was placed at the near end, turned 180 degrees, and
// reported well constrained (sigma 0.15 cm). The people seen by two sensors
// at once now put it at its end, and the mirror pose is listed as ruled out.
TEST(HardLayouts, TheCorridorsMirrorPoseIsRuledOutByThePeople) {
  const LayoutOutcome o = runHardLayout("corridor_22", 1, Walks::kRandom);
  print(o);
  ASSERT_EQ(o.sensors.size(), 2u);
  const SensorOutcome& c = o.sensors[1];
  EXPECT_TRUE(c.well_constrained);
  EXPECT_LE(c.error_m, 0.01);
  EXPECT_LE(c.error_deg, 0.1);
  const SensorQuality& q = o.result.quality[2];
  bool mirror_ruled_out = false;
  for (const auto& h : q.alternatives) {
    const double turn = std::abs(geometry::radToDeg(geometry::wrapAngle(h.T_site_sensor.yaw - o.result.T_site_sensor[2].yaw)));
    if (turn > 170.0 && h.ruled_out_by_people) mirror_ruled_out = true;
  }
  EXPECT_TRUE(mirror_ruled_out) << "the 180-degree pose at the other end is an alternative the people rule out";
  EXPECT_GE(q.people.shared_people, 3);
  EXPECT_GE(q.people.agree, 100);
}

// The same corridor without people: the walls cannot tell the ends apart,
// so the far sensor is ambiguous, never ok, and the report says to walk
// between the sensors along the corridor.
TEST(HardLayouts, WithoutPeopleTheCorridorIsAmbiguousNotOk) {
  CalibrationOptions opt;
  opt.use_people = false;
  const LayoutOutcome o = runHardLayout("corridor_22", 1, Walks::kRandom, opt);
  print(o);
  for (std::size_t k = 0; k < o.sensors.size(); ++k) {
    const SensorQuality& q = o.result.quality[k + 1];
    if (o.sensors[k].error_m > 0.03) {
      EXPECT_FALSE(q.well_constrained) << o.sensors[k].sensor;
    }
  }
  const SensorQuality& q = o.result.quality[2];
  EXPECT_FALSE(q.well_constrained);
  EXPECT_EQ(q.verdict, "ambiguous");
  EXPECT_NE(q.advice.find("record people walking from lidar_"), std::string::npos) << q.advice;
  EXPECT_NE(q.warning.find("turned 180 deg"), std::string::npos) << q.warning;
}

// The two free sensors placed consistently with each other but turned
// 180 degrees and 18 m along the corridor relative to the pinned one (at
// b223e39: both `ambiguous`, 0.47 and 17.6 m off): the true group pose had
// 60 free-space conflicts as the pairwise people estimate gave it (1 degree
// off) and none once refined, so the people are now asked, and they place
// both.
TEST(HardLayouts, PeopleMoveATurnedGroupOfSensorsToItsEndOfTheCorridor) {
  const LayoutOutcome o = runHardLayout("corridor_22", 2, Walks::kBetween);
  print(o);
  ASSERT_EQ(o.sensors.size(), 2u);
  for (const auto& so : o.sensors) {
    EXPECT_TRUE(so.well_constrained) << so.sensor;
    EXPECT_LE(so.error_m, 0.01) << so.sensor;
    EXPECT_LE(so.error_deg, 0.1) << so.sensor;
  }
  EXPECT_GE(o.result.quality[2].people.shared_people, 3);
}

// lidar_c sees none of the pinned sensor's walls, 19.6 m away (at b223e39:
// placed on the pinned sensor's wall, turned 180 degrees, `ambiguous`):
// the people seen by both are a hypothesis of its own, supported without
// any shared wall, and place it. With only the samples where both sensors
// see two legs in the refinement (a single leg is up to a stride and a hip
// from the body centre) it is well constrained (2.05 cm; at 6c1c183: 2.70 cm, weak).
TEST(HardLayouts, ASensorSharingNoWallIsPlacedByThePeople) {
  const LayoutOutcome o = runHardLayout("little_shared", 1, Walks::kBetween);
  print(o);
  ASSERT_EQ(o.sensors.size(), 2u);
  const SensorOutcome& c = o.sensors[1];
  EXPECT_TRUE(c.well_constrained);
  EXPECT_LE(c.error_m, 0.03);
  EXPECT_LE(c.error_deg, 0.1);
  const SensorQuality& q = o.result.quality[2];
  EXPECT_FALSE(q.ambiguous);
  EXPECT_GE(q.people.agree, 100);
}

// Issue 18's figures on the layout where the sensors share least, people
// walking between them, runs 1-5: every sensor well constrained, median
// <= 1 cm / 0.1 deg, worst <= 3 cm / 0.3 deg (measured: 10/10, 0.61 cm /
// 0.029 deg, worst 2.05 cm / 0.086 deg; at 6c1c183, people pairs of single
// legs included: 5/10, 1.11 cm, worst 2.56 cm / 0.183 deg, lidar_c 1.3-5.0 cm off).
TEST(HardLayouts, LittleSharedWithWalksBetweenIsWellConstrainedToTheIssuesBounds) {
  std::vector<double> m, deg;
  for (int run = 1; run <= 5; ++run) {
    const LayoutOutcome o = runHardLayout("little_shared", run, Walks::kBetween);
    print(o);
    for (const auto& so : o.sensors) {
      EXPECT_TRUE(so.well_constrained) << "run " << run << " " << so.sensor << ": " << so.verdict;
      m.push_back(so.error_m);
      deg.push_back(so.error_deg);
    }
  }
  EXPECT_LE(median(m), 0.01);
  EXPECT_LE(median(deg), 0.1);
  EXPECT_LE(*std::max_element(m.begin(), m.end()), 0.03);
  EXPECT_LE(*std::max_element(deg.begin(), deg.end()), 0.3);
}

// mirror_room runs 4 and 5: the straight way between two sensors lay in
// one's blind sector while both saw 13 m2 of floor beside it, so no person
// was seen by both and one sensor stayed `ambiguous`, turned by the room's
// half turn (5.7 and 7.4 m off). Walks that cross the floor both see (what
// the report asks for) place every sensor.
TEST(HardLayouts, WalksThroughBothViewsPlaceTheHalfTurnedSensor) {
  for (int run = 4; run <= 5; ++run) {
    const LayoutOutcome o = runHardLayout("mirror_room", run, Walks::kBetween);
    print(o);
    for (const auto& so : o.sensors) {
      EXPECT_TRUE(so.well_constrained) << "run " << run << " " << so.sensor << ": " << so.verdict;
      EXPECT_LE(so.error_m, 0.01) << "run " << run << " " << so.sensor;
      EXPECT_LE(so.error_deg, 0.1) << "run " << run << " " << so.sensor;
    }
  }
}

// corridor_22 run 4: no floor is seen by the pinned sensor and lidar_b, and
// lidar_c, 18 m away at 0.5 deg, sees the people near the pinned sensor with
// one beam per leg. With one-return legs far out they place both free
// sensors at their end of the corridor (measured: 4.2 and 4.4 cm off; before:
// `ambiguous`, turned 180 deg, 1.0 and 18.0 m off); the one-return legs' bias
// along the corridor stays in that pair's own scale, so neither is called
// well constrained.
TEST(HardLayouts, OneReturnLegsFarDownTheCorridorPlaceTheGroupAtItsEnd) {
  const LayoutOutcome o = runHardLayout("corridor_22", 4, Walks::kBetween);
  print(o);
  for (std::size_t k = 0; k < o.sensors.size(); ++k) {
    const SensorOutcome& so = o.sensors[k];
    EXPECT_LE(so.error_m, 0.08) << so.sensor;
    EXPECT_LE(so.error_deg, 0.1) << so.sensor;
    EXPECT_FALSE(so.well_constrained) << so.sensor;
    EXPECT_FALSE(o.result.quality[k + 1].ambiguous) << so.sensor;
  }
  // With random walks the people cross there more often: 1.02 cm (`ok`) and
  // 1.24 cm (`weak`).
  const LayoutOutcome r = runHardLayout("corridor_22", 4, Walks::kRandom);
  print(r);
  for (const auto& so : r.sensors) {
    EXPECT_LE(so.error_m, 0.02) << so.sensor;
    EXPECT_LE(so.error_deg, 0.1) << so.sensor;
  }
}

// The heavier sweep for scripts/calibration_scores.sh (disabled in ctest).
TEST(HardLayouts, DISABLED_SweepFromEnvironment) {
  const char* l = std::getenv("CALIB_HARD_LAYOUTS");
  const char* n = std::getenv("CALIB_HARD_RUNS");
  const char* w = std::getenv("CALIB_HARD_WALKS");
  const std::vector<std::string> layouts = l && *l ? split(l) : layoutNames();
  const int runs = n && *n ? std::atoi(n) : 5;
  const char* f = std::getenv("CALIB_HARD_FIRST_RUN");  // e.g. one run: FIRST_RUN=4 RUNS=4
  const int first = f && *f ? std::atoi(f) : 1;
  const std::vector<std::string> walks = w && *w ? split(w) : std::vector<std::string>{"random", "between"};
  std::printf("layout         run walks    sensor     err_cm  err_deg verdict    well\n");
  for (const auto& wk : walks) {
    Summary all;
    for (const auto& name : layouts) {
      Summary s;
      double cpu = 0.0;
      for (int run = first; run <= runs; ++run) {
        const LayoutOutcome o = runHardLayout(name, run, wk == "between" ? Walks::kBetween : Walks::kRandom);
        cpu += o.cpu_s;
        print(o);
        add(o, s);
        add(o, all);
      }
      printSummary(name + " " + wk, s);
      std::printf("cpu %.1f s for %d runs\n", cpu, runs);
      expectIssueFigures(s);
    }
    printSummary("all " + wk, all);
  }
}

}  // namespace
}  // namespace laflector::calibration::hard
