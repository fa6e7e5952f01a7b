// Someone who stands from the first scan to the last (issue 13, part 2):
// `standing` run 1 cut to 30 s, where person 2 never moves. The empty-site
// reference is made as a user would: laflector-map --reference on a few
// seconds of the same room with nobody in it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "maptool/map_job.h"
#include "sim/simulate.h"
#include "testing/test_util.h"
#include "vector_source.h"
#include "tracker_app/offline.h"

namespace laflector::tracker_app {
namespace {

/// Per person: visible ground-truth frames with a confirmed track within 0.5 m.
std::map<int64_t, double> recallPerPerson(const sim::SimOutput& sim, const OfflineResult& r) {
  std::map<int64_t, std::vector<const TrackRow*>> rows;  // by rounded centisecond
  for (const auto& row : r.track_rows) rows[std::llround(row.t * 100)].push_back(&row);
  std::map<int64_t, std::pair<int, int>> n;
  for (const auto& g : sim.ground_truth) {
    if (!g.visible() || g.sitting) continue;
    auto& c = n[g.person_id];
    ++c.first;
    bool found = false;
    const int64_t cs = std::llround(g.t() * 100);
    for (int64_t k = cs - 5; k <= cs + 5 && !found; ++k) {
      auto it = rows.find(k);
      if (it == rows.end()) continue;
      for (const TrackRow* row : it->second)
        if (std::hypot(row->x - g.x, row->y - g.y) < 0.5) found = true;
    }
    c.second += found;
  }
  std::map<int64_t, double> out;
  for (const auto& [id, c] : n) out[id] = c.first ? static_cast<double>(c.second) / c.first : 0.0;
  return out;
}

struct Standing {
  sim::SimOutput sim;
  std::string dir, site_path;
};

const Standing& standingScene() {
  static const Standing s = [] {
    Standing x;
    const sim::Scenario sc = sim::makeScenario("standing", 1);
    sim::SimOptions so;
    so.duration_s = 30.0;  // person 2 stands ~190 s from the first scan: all of it
    x.sim = sim::simulate(sc, so);
    x.dir = testing::makeTempDir("standing_reference");
    x.site_path = x.dir + "/site.yaml";
    site::saveSite(x.sim.site, x.site_path);
    return x;
  }();
  return s;
}

/// Person 2 stands still from the first scan to the last.
void expectStandsThroughout(const sim::SimOutput& sim) {
  double x0 = 0, y0 = 0, extent = 0;
  bool first = true;
  for (const auto& g : sim.ground_truth) {
    if (g.person_id != 2) continue;
    if (first) x0 = g.x, y0 = g.y, first = false;
    extent = std::max(extent, std::hypot(g.x - x0, g.y - y0));
  }
  ASSERT_FALSE(first);
  ASSERT_LT(extent, 0.1) << "person 2 must not move in this cut";
}

TEST(StandingWholeWindow, TrackedWithTheEmptySiteReference) {
  const Standing& s = standingScene();
  expectStandsThroughout(s.sim);
  // The reference: 3 s of the same room, nobody in it, through laflector-map.
  sim::Scenario empty = sim::makeScenario("standing", 1);
  empty.people.clear();
  sim::SimOptions eo;
  eo.duration_s = 3.0;
  const sim::SimOutput e = sim::simulate(empty, eo);
  const std::string site_path = s.dir + "/site_with_reference.yaml";
  site::saveSite(s.sim.site, site_path);
  maptool::MapJobOptions mo;
  mo.out_dir = s.dir + "/reference";
  mo.quiet = true;
  mo.reference = true;
  maptool::runMapJob(site::loadSite(site_path), [&] { return std::make_unique<VectorSource>(e.scans); }, mo);
  const site::Site site = site::loadSite(site_path);
  ASSERT_EQ(site.reference, "reference");

  OfflineOptions o;
  o.quiet = true;
  o.progress = false;
  const OfflineResult r = runOffline(site, [&] { return std::make_unique<VectorSource>(s.sim.scans); }, o);
  EXPECT_NE(r.reference.find("site key 'reference'"), std::string::npos) << r.reference;
  const auto recall = recallPerPerson(s.sim, r);
  ASSERT_EQ(recall.count(2), 1u);
  EXPECT_GE(recall.at(2), 0.95) << "standing person";
  for (const auto& [id, v] : recall) EXPECT_GE(v, 0.95) << "person " << id;
  EXPECT_EQ(r.unique_tracks, 3) << "one track per person, nothing on the room";

  std::cout << "standing person recall with the reference: " << recall.at(2) << "\n";
}

// Without a reference the whole-recording warm-up learns person 2 as
// background. With absorbed_shape (off by default) both sensors (west and
// east walls) see two legs there from opposite sides, so the absorbed shape
// is a person by shape; by default the standing person is not tracked.
TEST(StandingWholeWindow, TrackedWithoutAReferenceWhenTwoSidesSeeTheShape) {
  const Standing& s = standingScene();
  OfflineOptions o;
  o.quiet = true;
  o.progress = false;
  const site::Site site = site::loadSite(s.site_path);
  const OfflineResult w = runOffline(site, [&] { return std::make_unique<VectorSource>(s.sim.scans); }, o);
  EXPECT_EQ(w.reference, "none");
  EXPECT_LT(recallPerPerson(s.sim, w)[2], 0.05) << "by default (no reference, no absorbed_shape)";
  const std::string det_path = s.dir + "/absorbed.yaml";
  std::ofstream(det_path) << "absorbed_shape: true\n";
  o.detector_options_path = det_path;
  const OfflineResult r = runOffline(site, [&] { return std::make_unique<VectorSource>(s.sim.scans); }, o);
  const auto recall = recallPerPerson(s.sim, r);
  EXPECT_GE(recall.at(2), 0.95) << "standing person";
  for (const auto& [id, v] : recall) EXPECT_GE(v, 0.95) << "person " << id;
  EXPECT_EQ(r.unique_tracks, 3);
  std::cout << "standing person recall without a reference: " << recall.at(2) << " with absorbed_shape, "
            << recallPerPerson(s.sim, w)[2] << " without\n";
}

}  // namespace
}  // namespace laflector::tracker_app
