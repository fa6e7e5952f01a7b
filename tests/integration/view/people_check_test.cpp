// laflector-view's people on the real static recordings (issue 13): the view
// tracks a recording with the tracker's rules (warm-up pass, evidence grid,
// fixed-lag smoother), so its people are the tracker's; and no person it
// draws lacks a return nearby or, when drawn hidden, something in front of
// them (view/people_check.h). Skips when ../shared/data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "testing/test_util.h"
#include "tracker_app/offline.h"
#include "view/people_check.h"
#include "view/view.h"

namespace laflector {
namespace {

site::Site oneLidarSite(const std::string& dir) {
  const std::string path = dir + "/site.yaml";
  std::ofstream(path) << "sensors:\n  - name: lidar\n";
  return site::loadSite(path);
}

struct Case {
  const char* bag;
  // Figures measured with this change (docs/views.md, "People the view
  // shows"): the longest stretch one person was drawn unexplained [s], and
  // the unexplained share of the people drawn. Before it (the view's own
  // pipeline, no warm-up): 0.5-1.5 s and 5.7-22 %.
  double max_unexplained_s;
  double max_unexplained_share;
  // People drawn hidden with nothing in front (the tracker's occlusion
  // verdict re-judged per scan, smoothed hidden rows checked against the
  // scans of their time); before: stationary_populated_2 15 (for 1.0 s).
  int64_t max_unexplained_hidden;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.bag; }

class ViewPeople : public ::testing::TestWithParam<Case> {};

TEST_P(ViewPeople, EveryPersonDrawnHasAReturnNearbyOrAnOccluder) {
  const Case c = GetParam();
  LAFLECTOR_REQUIRE_DATA(bag, std::string("ros1/") + c.bag + ".bag");
  const std::string dir = testing::makeTempDir("view_people");
  const site::Site site = oneLidarSite(dir);
  view::ViewOptions vo;
  vo.progress = false;
  const view::Recording rec = view::loadRecording(site, bag, nullptr, vo);
  ASSERT_TRUE(rec.tracks_computed);
  const view::PeopleCheck k = view::checkPeople(site, rec, vo);
  ASSERT_GT(k.drawn, 100) << c.bag;  // people were drawn at all
  const double share = static_cast<double>(k.unexplained) / static_cast<double>(k.drawn);
  EXPECT_LE(k.longest_unexplained_s, c.max_unexplained_s + 1e-9)
      << c.bag << ": track " << k.longest_track << " from " << k.longest_from_s - rec.t_begin_s << " s at ("
      << k.longest_at_m.x() << ", " << k.longest_at_m.y() << ")";
  EXPECT_LE(share, c.max_unexplained_share) << c.bag << ": " << k.unexplained << " of " << k.drawn;
  EXPECT_LE(k.unexplained_occluded, c.max_unexplained_hidden) << c.bag;
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(StaticRecordings, ViewPeople,
                         // Session 7 (weak_clutter_ignored, beside_attached): 139 of 3644,
                         // 6 of 731, 44 of 384 (1 hidden), 34 of 875, 22 of 999.
                         ::testing::Values(Case{"stationary_legs_2to4_people", 0.3, 0.04, 0},
                                           Case{"stationary_populated_1", 0.3, 0.01, 0},
                                           Case{"stationary_populated_2", 0.3, 0.12, 1},
                                           Case{"stationary_populated_3", 0.3, 0.04, 0},
                                           Case{"corridor_sick_walkers", 0.3, 0.025, 0}),
                         [](const auto& info) { return std::string(info.param.bag); });

// The view's people are the tracker's: every track the view draws is one of
// laflector-tracker's (same id), at the tracker's smoothed positions; it only
// leaves out a track's last rows after it was last seen (coasting out of view).
TEST(ViewPeople, AreTheTrackersPeople) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/stationary_populated_1.bag");
  const std::string dir = testing::makeTempDir("view_people");
  const site::Site site = oneLidarSite(dir);
  view::ViewOptions vo;
  vo.progress = false;
  const view::Recording rec = view::loadRecording(site, bag, nullptr, vo);
  tracker_app::OfflineOptions o;
  o.site_path = dir + "/site.yaml";
  o.input = bag;
  o.tracks_csv = dir + "/tracks.csv";
  o.quiet = true;
  o.progress = false;
  const tracker_app::OfflineResult r = tracker_app::runOfflineFile(o);
  std::map<std::pair<int64_t, long long>, Eigen::Vector2d> rows;  // (id, stamp in us) -> position
  std::set<int64_t> ids;
  for (const auto& row : r.track_rows) {
    rows[{row.id, std::llround(row.t * 1e6)}] = Eigen::Vector2d(row.x, row.y);
    ids.insert(row.id);
  }
  ASSERT_EQ(rec.tracks.tracks.size(), ids.size());
  std::size_t samples = 0;
  for (const auto& tr : rec.tracks.tracks) {
    EXPECT_TRUE(ids.count(tr.id)) << "track " << tr.id;
    for (const auto& s : tr.samples) {
      const auto it = rows.find({tr.id, std::llround(s.t_s * 1e6)});
      ASSERT_NE(it, rows.end()) << "track " << tr.id << " at " << s.t_s;
      EXPECT_NEAR(it->second.x(), s.x_m, 1e-9);
      EXPECT_NEAR(it->second.y(), s.y_m, 1e-9);
      ++samples;
    }
  }
  EXPECT_GT(samples, 0.9 * static_cast<double>(r.track_rows.size()));  // trailing coasting rows only
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace laflector
