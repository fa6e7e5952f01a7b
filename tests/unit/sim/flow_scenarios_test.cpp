// The scenarios of what breaks real flows: ground truth as designed (pairs'
// separation, the file past one sensor, groups standing for minutes, the
// 0.3 m pass) and the empty-site recording.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "sim/simulate.h"

namespace laflector::sim {
namespace {

std::map<int64_t, std::vector<GroundTruthRow>> byPerson(const SimOutput& out) {
  std::map<int64_t, std::vector<GroundTruthRow>> t;
  for (const auto& r : out.ground_truth) t[r.person_id].push_back(r);
  return t;
}

TEST(FlowScenarios, NamesAreListedInTheHelpAndTheUnknownScenarioError) {
  for (const char* n : {"pairs", "queue", "groups", "closepass"}) {
    EXPECT_NE(scenarioHelp().find(n), std::string::npos) << n;
    try {
      makeScenario("pair", 1);
      ADD_FAILURE();
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
  }
}

TEST(FlowScenarios, PairsWalkSideBySideAtTheRunsSeparation) {
  const double expected[] = {0.45, 0.5, 0.55, 0.6, 0.7};
  for (int run : {1, 5}) {
    SCOPED_TRACE(run);
    const Scenario sc = makeScenario("pairs", run);
    EXPECT_DOUBLE_EQ(sc.design_distance_m, expected[run - 1]);
    ASSERT_EQ(sc.people.size(), 12u);
    const SimOutput out = simulate(sc);
    // Frame by frame: partner (same group) at the separation; other people >= 1 m away.
    std::map<int64_t, std::map<int64_t, const GroundTruthRow*>> frames;  // stamp -> group -> first member row
    double worst = 0.0, nearest_other = 1e9;
    int64_t pairs_seen = 0;
    std::map<int64_t, std::vector<const GroundTruthRow*>> at;
    for (const auto& r : out.ground_truth) at[r.stamp_ns].push_back(&r);
    std::set<int64_t> groups;
    for (const auto& [stamp, rows] : at) {
      for (std::size_t i = 0; i < rows.size(); ++i)
        for (std::size_t j = i + 1; j < rows.size(); ++j) {
          const double d = std::hypot(rows[i]->x - rows[j]->x, rows[i]->y - rows[j]->y);
          if (rows[i]->group == rows[j]->group) {
            worst = std::max(worst, std::abs(d - sc.design_distance_m));
            ++pairs_seen;
          } else {
            nearest_other = std::min(nearest_other, d);
          }
        }
      for (const auto* r : rows) groups.insert(r->group);
    }
    EXPECT_LT(worst, 0.01);
    EXPECT_GT(pairs_seen, 900);
    EXPECT_GT(nearest_other, 0.7);  // lanes 2 m apart: 2 - 2 x (0.1 + 0.2 weave) - 0.7
    EXPECT_EQ(groups.size(), 6u);
    EXPECT_EQ(groups.count(0), 0u);
    // Both members of a pair exist over the same times.
    for (const auto& [id, rows] : byPerson(out)) {
      const auto partner = byPerson(out).at(id % 2 ? id + 1 : id - 1);
      EXPECT_EQ(rows.size(), partner.size()) << id;
      EXPECT_EQ(rows.front().stamp_ns, partner.front().stamp_ns) << id;
    }
    EXPECT_NE(groundTruthCsv(out.ground_truth).find("hits,group\n"), std::string::npos);
  }
}

TEST(FlowScenarios, QueueFilesPastOneSensorAcrossTheLine) {
  const Scenario sc = makeScenario("queue", 1);
  ASSERT_EQ(sc.sensors.size(), 1u);
  EXPECT_EQ(sc.sensors[0].beamCount(), 512);
  ASSERT_EQ(sc.world.doors.size(), 1u);
  const SimOutput out = simulate(sc);
  const auto people = byPerson(out);
  ASSERT_EQ(people.size(), 15u);
  const double line_x = sc.world.doors[0].a.x();
  for (const auto& [id, rows] : people) {
    EXPECT_LT(rows.front().x, line_x - 5.0) << id;  // run 1 walks east, through the line
    EXPECT_GT(rows.back().x, line_x + 5.0) << id;
  }
  // Single file: the order along the corridor never changes and the spacing holds.
  std::map<int64_t, std::vector<const GroundTruthRow*>> at;
  for (const auto& r : out.ground_truth) at[r.stamp_ns].push_back(&r);
  std::size_t most_in_range = 0;
  double closest = 1e9;
  for (const auto& [stamp, rows] : at) {
    std::size_t in_range = 0;
    for (const auto* r : rows) in_range += std::hypot(r->x - sc.sensors[0].pose.x, r->y - sc.sensors[0].pose.y) < 5.6;
    most_in_range = std::max(most_in_range, in_range);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      EXPECT_LT(rows[i]->x, rows[i - 1]->x) << "a later id overtook an earlier one";
      closest = std::min(closest, std::hypot(rows[i]->x - rows[i - 1]->x, rows[i]->y - rows[i - 1]->y));
    }
  }
  EXPECT_GE(most_in_range, 7u);  // the counting corridor: up to 8 at once
  EXPECT_GT(closest, sc.design_distance_m - 0.05);
  EXPECT_GE(sc.design_distance_m, 1.0);
}

TEST(FlowScenarios, GroupsStandForMinutesAndTheRayCasterSeesThem) {
  const Scenario sc = makeScenario("groups", 1);
  SimOptions opt;
  opt.duration_s = 120.0;
  const SimOutput out = simulate(sc, opt);
  const auto people = byPerson(out);
  std::map<int64_t, int> group_size;
  for (const auto& p : sc.people) group_size[p.group]++;
  EXPECT_EQ(group_size.size(), 4u);  // three groups and the walkers (group 0)
  EXPECT_EQ(group_size[0], 4);
  // Group 1 stands from the first frame to the last within 0.1 m (sway only).
  const auto frames = static_cast<std::size_t>(std::llround(120.0 * sc.gt_rate_hz));
  int standing = 0;
  for (const auto& p : sc.people) {
    if (p.group != 1) continue;
    const auto& rows = people.at(p.id);
    ASSERT_EQ(rows.size(), frames) << p.id;
    double mx = 0, my = 0;
    for (const auto& r : rows) mx += r.x / rows.size(), my += r.y / rows.size();
    int seen = 0;
    for (const auto& r : rows) {
      EXPECT_LT(std::hypot(r.x - mx, r.y - my), 0.1) << p.id;
      seen += r.visible();
    }
    EXPECT_GT(seen, 0.9 * rows.size()) << "the sensors see standing person " << p.id;
    ++standing;
  }
  EXPECT_GE(standing, 2);
  // Group 3 gathers: its members walk, then stand together within 1.2 m of each other.
  std::vector<const Person*> c;
  for (const auto& p : sc.people)
    if (p.group == 3) c.push_back(&p);
  ASSERT_GE(c.size(), 3u);
  for (const auto* a : c)
    for (const auto* b : c) EXPECT_LT((a->at(60.0).center - b->at(60.0).center).norm(), 1.2);
  EXPECT_GT((c[0]->at(0.0).center - c[0]->at(60.0).center).norm(), 2.5);
  // Nobody walks through anybody: centres > 0.5 m apart in every frame.
  std::map<int64_t, std::vector<const GroundTruthRow*>> at;
  for (const auto& r : out.ground_truth) at[r.stamp_ns].push_back(&r);
  double closest = 1e9;
  std::string who;
  for (const auto& [stamp, rows] : at)
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (std::size_t j = i + 1; j < rows.size(); ++j) {
        const double d = std::hypot(rows[i]->x - rows[j]->x, rows[i]->y - rows[j]->y);
        if (d >= closest) continue;
        closest = d;
        who = std::to_string(rows[i]->person_id) + " and " + std::to_string(rows[j]->person_id) + " at " +
              std::to_string(rows[i]->t() - sc.epoch_ns * 1e-9) + " s";
      }
  EXPECT_GT(closest, 0.5) << who;
}

TEST(FlowScenarios, ClosePassCentresComeWithin0_3mAndTheLegsClear) {
  for (int run = 1; run <= 5; ++run) {
    SCOPED_TRACE(run);
    const Scenario sc = makeScenario("closepass", run);
    ASSERT_EQ(sc.people.size(), 2u);
    EXPECT_DOUBLE_EQ(sc.design_distance_m, 0.3);
    double closest = 1e9, leg_gap = 1e9, t_closest = 0;
    for (double t = 0; t < sc.duration_s; t += 0.002) {
      const BodyParts a = sc.people[0].at(t), b = sc.people[1].at(t);
      const double d = (a.center - b.center).norm();
      if (d < closest) closest = d, t_closest = t;
      for (const auto& la : a.legs)
        for (const auto& lb : b.legs)
          leg_gap = std::min(leg_gap, (la.center - lb.center).norm() - la.radius_m - lb.radius_m);
    }
    EXPECT_NEAR(closest, 0.3, 1e-3);
    EXPECT_GT(leg_gap, 0.0);
    EXPECT_GT(t_closest, 2.0);
    EXPECT_LT(t_closest, sc.duration_s - 2.0);
    // Both walking at the closest moment (a pass, not a stop).
    EXPECT_GT(sc.people[0].at(t_closest).velocity.norm(), 0.5);
    EXPECT_GT(sc.people[1].at(t_closest).velocity.norm(), 0.5);
  }
}

TEST(FlowScenarios, EmptyRecordingIsTheSameSiteWithNobodyStampedBeforeTheScene) {
  const Scenario sc = makeScenario("closepass", 1);
  const SimOutput scene = simulate(sc), empty = simulateEmpty(sc, 10.0);
  EXPECT_TRUE(empty.ground_truth.empty());
  ASSERT_EQ(empty.scans.size(), 250u);  // 10 s at 10 + 15 Hz
  EXPECT_LT(empty.scans.back().stamp_ns, scene.scans.front().stamp_ns);
  EXPECT_EQ(empty.scans.front().stamp_ns, sc.epoch_ns - 10'000'000'000LL);
  // Same sensors and channels; ranges are the empty room's (no person between).
  for (const auto& s : empty.scans) {
    ASSERT_TRUE(scene.site.findByName(s.sensor));
    EXPECT_EQ(s.ranges_m.size(), static_cast<std::size_t>(sc.sensors[s.sensor == "room_west" ? 0 : 1].beamCount()));
  }
  for (const auto& h : empty.scan_hits) EXPECT_TRUE(h.empty());
}

}  // namespace
}  // namespace laflector::sim
