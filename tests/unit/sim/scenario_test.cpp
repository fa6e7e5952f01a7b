// Built-in scenarios through the in-memory API: counts, people, speeds,
// crossing angles, occlusion, standing, faults, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "common/error.h"
#include "common/time.h"
#include "sim/simulate.h"
#include "site/site.h"
#include "testing/test_util.h"

namespace laflector::sim {
namespace {

std::map<std::string, int64_t> scansPerSensor(const SimOutput& out) {
  std::map<std::string, int64_t> n;
  for (const auto& s : out.scans) n[s.sensor]++;
  return n;
}

std::map<int64_t, std::vector<GroundTruthRow>> tracksOf(const SimOutput& out) {
  std::map<int64_t, std::vector<GroundTruthRow>> t;
  for (const auto& r : out.ground_truth) t[r.person_id].push_back(r);
  return t;
}

TEST(Scenario, UnknownNameAndRunAreConfigErrors) {
  EXPECT_THROW(makeScenario("nope", 1), ConfigError);
  EXPECT_THROW(makeScenario("single", 0), ConfigError);
  EXPECT_THROW(makeScenario("single", 6), ConfigError);
}

struct Expect {
  std::string name;
  std::size_t people;
  std::size_t sensors_min, sensors_max;
};

TEST(Scenario, EveryScenarioRunOneHasTheRightCounts) {
  const std::vector<Expect> expect = {{"single", 1, 1, 2},   {"two", 2, 1, 2},    {"crossing", 2, 1, 2},
                                      {"behind", 1, 1, 2},   {"multi", 6, 3, 4},  {"crowd", 30, 6, 6},
                                      {"standing", 3, 1, 2}, {"faults", 2, 1, 2},  {"pairs", 12, 4, 4},
                                      {"queue", 15, 1, 1},   {"groups", 12, 4, 4}, {"closepass", 2, 2, 2},
                                      {"robot", 9, 1, 1},    {"robot_empty", 0, 1, 1}};
  ASSERT_EQ(expect.size(), scenarioNames().size());
  for (const auto& e : expect) {
    SCOPED_TRACE(e.name);
    const Scenario sc = makeScenario(e.name, 1);
    EXPECT_GE(sc.sensors.size(), e.sensors_min);
    EXPECT_LE(sc.sensors.size(), e.sensors_max);
    SimOptions opt;
    opt.duration_s = std::min(sc.duration_s, 60.0);
    const SimOutput out = simulate(sc, opt);
    // People: distinct ids in the ground truth.
    EXPECT_EQ(tracksOf(out).size(), e.people);
    // Scans: duration x rate per sensor, minus the stopped intervals.
    const auto n = scansPerSensor(out);
    for (const auto& s : sc.sensors) {
      double stopped = 0.0;
      for (const auto& f : s.faults) {
        if (f.kind == Fault::Kind::kStop) stopped += std::min(f.t1_s, opt.duration_s) - std::min(f.t0_s, opt.duration_s);
      }
      EXPECT_NEAR(static_cast<double>(n.at(s.name)), (opt.duration_s - stopped) * s.rate_hz, 1.0) << s.name;
    }
    // Scans in time order, names = site names, valid scans.
    for (std::size_t i = 0; i < out.scans.size(); ++i) {
      ASSERT_TRUE(out.site.findByName(out.scans[i].sensor));
      ASSERT_EQ(sensors::checkScan(out.scans[i]), "");
      if (i) {
        ASSERT_LE(out.scans[i - 1].stamp_ns, out.scans[i].stamp_ns);
      }
    }
    // Speeds while walking within 0.5..1.5 m/s, from the positions themselves.
    for (const auto& [id, rows] : tracksOf(out)) {
      for (std::size_t i = 1; i < rows.size(); ++i) {
        const double v = std::hypot(rows[i].vx, rows[i].vy);
        // People walking with the robot start from rest at its pace.
        if (v > 0.0 && !sc.platform.enabled) {
          EXPECT_GE(v, 0.5) << "person " << id;
          EXPECT_LE(v, 1.5) << "person " << id;
        }
        const double dt = rows[i].t() - rows[i - 1].t();
        if (dt > 0 && dt < 0.2) {
          EXPECT_LE(std::hypot(rows[i].x - rows[i - 1].x, rows[i].y - rows[i - 1].y) / dt, 1.55) << "person " << id;
        }
      }
    }
    // Most person-frames out of a seat are seen by some sensor.
    int seen = 0, in_plane = 0;
    for (const auto& r : out.ground_truth) {
      if (r.sitting) continue;
      ++in_plane;
      seen += r.visible();
    }
    // A robot's forward laser leaves the people it passed unseen (about half).
    if (in_plane > 0) EXPECT_GT(seen, (sc.platform.enabled ? 0.45 : 0.7) * in_plane);
  }
}

TEST(Scenario, CrossingAnglesOfRunsOneToFive) {
  const double spec[] = {180, 180, 120, 90, 60};
  for (int run = 1; run <= 5; ++run) {
    const SimOutput out = simulate(makeScenario("crossing", run));
    std::map<int64_t, Eigen::Vector2d> dir;
    for (const auto& r : out.ground_truth) {
      if (std::hypot(r.vx, r.vy) > 0) dir[r.person_id] += Eigen::Vector2d(r.vx, r.vy);
    }
    ASSERT_EQ(dir.size(), 2u);
    const double c = dir[1].normalized().dot(dir[2].normalized());
    EXPECT_NEAR(geometry::radToDeg(std::acos(std::clamp(c, -1.0, 1.0))), spec[run - 1], 5.0) << "run " << run;
    // They pass close: the centres come within 1 m of each other, never closer than 0.5 m.
    double closest = 1e9;
    const auto tracks = tracksOf(out);
    for (std::size_t i = 0; i < tracks.at(1).size() && i < tracks.at(2).size(); ++i) {
      closest = std::min(closest, std::hypot(tracks.at(1)[i].x - tracks.at(2)[i].x, tracks.at(1)[i].y - tracks.at(2)[i].y));
    }
    EXPECT_LT(closest, 1.0) << "run " << run;
    EXPECT_GT(closest, 0.5) << "run " << run;
  }
}

TEST(Scenario, TwoPeopleNeverOccludeEachOther) {
  for (int run = 1; run <= 2; ++run) {
    const SimOutput out = simulate(makeScenario("two", run));
    for (const auto& r : out.ground_truth) ASSERT_TRUE(r.visible()) << "run " << run << " t " << r.t();
  }
}

TEST(Scenario, BehindHasFramesHiddenFromEverySensorAndComesOut) {
  for (int run = 1; run <= 5; ++run) {
    const SimOutput out = simulate(makeScenario("behind", run));
    int hidden = 0, longest = 0, current = 0;
    bool seen_after = false;
    for (const auto& r : out.ground_truth) {
      if (!r.visible()) {
        ++hidden;
        longest = std::max(longest, ++current);
      } else {
        if (hidden > 0) seen_after = true;
        current = 0;
      }
    }
    EXPECT_GE(longest, 5) << "run " << run;  // hidden >= 1/3 s in one stretch
    EXPECT_TRUE(seen_after) << "run " << run;
    // Same course: y constant over the walk.
    double ymin = 1e9, ymax = -1e9;
    for (const auto& r : out.ground_truth) {
      ymin = std::min(ymin, r.y);
      ymax = std::max(ymax, r.y);
    }
    EXPECT_LT(ymax - ymin, 0.06) << "run " << run;
  }
}

TEST(Scenario, StandingPeopleStillForTwoMinutes) {
  const SimOutput out = simulate(makeScenario("standing", 1));
  int long_standers = 0;
  for (const auto& [id, rows] : tracksOf(out)) {
    // Longest stretch with speed 0 and within 0.1 m of its start.
    double best = 0.0;
    std::size_t start = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const bool still = std::hypot(rows[i].vx, rows[i].vy) == 0.0 &&
                         std::hypot(rows[i].x - rows[start].x, rows[i].y - rows[start].y) < 0.1;
      if (!still) {
        start = i + 1;
        continue;
      }
      best = std::max(best, rows[i].t() - rows[start].t());
    }
    if (best >= 120.0) ++long_standers;
  }
  EXPECT_GE(long_standers, 2);
}

TEST(Scenario, FaultsStopJitterTruncateNoReturns) {
  const Scenario sc = makeScenario("faults", 1);
  const SimOutput out = simulate(sc);
  const SensorSpec& a = sc.sensors.at(0);
  const SensorSpec& b = sc.sensors.at(1);
  // The stopped interval: the largest gap between a's scans is ~8 s.
  int64_t prev = -1, gap = 0;
  int truncated = 0, jittered = 0, nan = 0, zero = 0;
  for (const auto& s : out.scans) {
    if (s.sensor == a.name) {
      if (prev >= 0) gap = std::max(gap, s.stamp_ns - prev);
      prev = s.stamp_ns;
      for (float r : s.ranges_m) nan += std::isnan(r);
    } else {
      truncated += static_cast<int>(s.size()) < b.beamCount();
      const int64_t t = s.stamp_ns - sc.epoch_ns - secondsToNs(b.phase_s);
      const int64_t period = std::llround(1e9 / b.rate_hz);
      jittered += (t % period) != 0;
      for (float r : s.ranges_m) zero += r == 0.0f;
    }
  }
  EXPECT_NEAR(nsToSeconds(gap), 8.0, 0.15);
  EXPECT_GT(truncated, 5);
  EXPECT_LT(truncated, 40);
  EXPECT_GT(jittered, 500);
  EXPECT_GT(nan, 1000);
  EXPECT_GT(zero, 1000);
}

TEST(Scenario, CrowdPeopleStandingStillKeepApart) {
  const SimOutput out = simulate(makeScenario("crowd", 1));
  std::map<int64_t, std::vector<const GroundTruthRow*>> frames;
  for (const auto& r : out.ground_truth) frames[r.stamp_ns].push_back(&r);
  int still_pairs = 0;
  for (const auto& [t, rows] : frames) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      for (std::size_t j = i + 1; j < rows.size(); ++j) {
        const bool still = rows[i]->vx == 0 && rows[i]->vy == 0 && rows[j]->vx == 0 && rows[j]->vy == 0;
        if (!still) continue;
        ++still_pairs;
        ASSERT_GE(std::hypot(rows[i]->x - rows[j]->x, rows[i]->y - rows[j]->y), 0.6)
            << rows[i]->person_id << " and " << rows[j]->person_id << " at " << rows[i]->t();
      }
    }
  }
  EXPECT_GT(still_pairs, 1000);
  // Entries and exits: 10 people appear late, 8 are gone before the end.
  std::map<int64_t, std::pair<double, double>> span;
  for (const auto& r : out.ground_truth) {
    auto it = span.find(r.person_id);
    if (it == span.end()) span[r.person_id] = {r.t(), r.t()};
    else it->second.second = r.t();
  }
  const double t0 = out.ground_truth.front().t(), t_end = out.ground_truth.back().t();
  int late = 0, early = 0;
  for (const auto& [id, s] : span) {
    late += s.first > t0 + 0.5;
    early += s.second < t_end - 0.5;
  }
  EXPECT_EQ(late, 10);
  EXPECT_EQ(early, 8);
}

// Real people do not walk through each other: the random walks of multi,
// standing and faults keep people apart (before, centres came within 2 cm).
TEST(Scenario, PeopleDoNotWalkThroughEachOther) {
  for (const char* name : {"multi", "standing", "faults"}) {
    for (int run = 1; run <= 5; ++run) {
      SCOPED_TRACE(std::string(name) + " run " + std::to_string(run));
      const Scenario sc = makeScenario(name, run);
      double closest = 1e9;
      int64_t close_samples = 0, samples = 0;
      for (double t = 0.0; t < sc.duration_s; t += 0.1) {
        std::vector<Eigen::Vector2d> at;
        for (const Person& p : sc.people) {
          const BodyParts b = p.at(t);
          if (b.present && !b.sitting) at.push_back(b.center);
        }
        for (std::size_t i = 0; i < at.size(); ++i)
          for (std::size_t j = i + 1; j < at.size(); ++j) {
            const double d = (at[i] - at[j]).norm();
            closest = std::min(closest, d);
            ++samples;
            close_samples += d < 0.45 ? 1 : 0;
          }
      }
      EXPECT_GE(closest, 0.2);
      EXPECT_LT(static_cast<double>(close_samples), 0.002 * static_cast<double>(samples));
    }
  }
}

TEST(Scenario, LeadInIsAnEmptySceneBeforeTheScenario) {
  const Scenario sc = makeScenario("faults", 1);
  SimOptions plain;
  plain.duration_s = 20.0;
  SimOptions lead = plain;
  lead.lead_in_s = 3.0;
  const SimOutput a = simulate(sc, plain), b = simulate(sc, lead);
  // 3 s more scans; nobody is hit before 3 s.
  const auto na = scansPerSensor(a), nb = scansPerSensor(b);
  // The stop fault moves with the scenario, so each sensor gains exactly 3 s of scans.
  for (const auto& s : sc.sensors) EXPECT_EQ(nb.at(s.name) - na.at(s.name), std::llround(3.0 * s.rate_hz)) << s.name;
  for (std::size_t i = 0; i < b.scans.size(); ++i) {
    if (b.scans[i].stamp_ns < sc.epoch_ns + secondsToNs(2.99)) {
      EXPECT_TRUE(b.scan_hits[i].empty());
    }
  }
  // Ground truth: the same rows, 45 frames (3 s at 15 Hz) later.
  const int64_t frame_ns = std::llround(1e9 / sc.gt_rate_hz);
  ASSERT_EQ(a.ground_truth.size(), b.ground_truth.size());
  ASSERT_FALSE(b.ground_truth.empty());
  EXPECT_GE(b.ground_truth.front().t(), a.ground_truth.front().t() + 3.0 - 1e-6);
  std::map<std::pair<int64_t, int64_t>, const GroundTruthRow*> by_key;
  for (const auto& r : b.ground_truth) by_key[{r.stamp_ns, r.person_id}] = &r;
  int compared = 0;
  for (const auto& r : a.ground_truth) {
    const auto it = by_key.find({r.stamp_ns + 45 * frame_ns, r.person_id});
    ASSERT_NE(it, by_key.end());
    EXPECT_NEAR(it->second->x, r.x, 1e-6);
    EXPECT_NEAR(it->second->y, r.y, 1e-6);
    ++compared;
  }
  EXPECT_GT(compared, 500);
}

TEST(Scenario, DeterministicGivenScenarioRunSeed) {
  const auto a = simulate(makeScenario("multi", 2, 7), {10.0});
  const auto b = simulate(makeScenario("multi", 2, 7), {10.0});
  const auto c = simulate(makeScenario("multi", 2, 8), {10.0});
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    ASSERT_EQ(a.scans[i].stamp_ns, b.scans[i].stamp_ns);
    ASSERT_EQ(0, std::memcmp(a.scans[i].ranges_m.data(), b.scans[i].ranges_m.data(), a.scans[i].size() * sizeof(float)));
  }
  EXPECT_EQ(groundTruthCsv(a.ground_truth), groundTruthCsv(b.ground_truth));
  EXPECT_NE(groundTruthCsv(a.ground_truth), groundTruthCsv(c.ground_truth));
  // Runs differ too.
  EXPECT_NE(groundTruthCsv(simulate(makeScenario("single", 1), {5.0}).ground_truth),
            groundTruthCsv(simulate(makeScenario("single", 2), {5.0}).ground_truth));
}

TEST(Scenario, SiteHasSensorsZonesAndDoorLineAndReloads) {
  const SimOutput out = simulate(makeScenario("crowd", 1), {1.0});
  const std::string dir = testing::makeTempDir("sim_site");
  site::saveSite(out.site, dir + "/site.yaml");
  const site::Site s = site::loadSite(dir + "/site.yaml");
  ASSERT_EQ(s.sensors.size(), 6u);
  EXPECT_TRUE(s.allPosesKnown());
  EXPECT_NEAR(s.sensors[1].pose->x, 19.8, 1e-9);
  EXPECT_EQ(s.sensors[0].topic, "/hall_sw/scan");
  EXPECT_GE(s.zones.size(), 5u);  // four stand fronts + the room
  EXPECT_EQ(s.lines.size(), 2u);  // one counting line per door
  EXPECT_EQ(site::siteToYaml(s), site::siteToYaml(out.site));
}

}  // namespace
}  // namespace laflector::sim
