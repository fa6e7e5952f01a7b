// The dashboard's state object for known TRACKS: exact people, zone counts,
// line crossings, dwell and sensor states; bad messages counted and skipped.
#include "web/dashboard_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/error.h"
#include "laflector_lcm/sensor_status_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "mapping/static_map.h"
#include "testing/test_util.h"
#include "testing/tracks_messages.h"

namespace laflector::web {
namespace {

using testing::trackMsg;
using testing::tracksMsg;

using nlohmann::json;
using laflector_lcm::track_t;

const char* kSite = R"(name: office
sensors:
  - name: lidar_a
    pose: {x: 1.0, y: -2.0, yaw_deg: 90.0}
  - name: lidar_b
zones:
  - name: desk
    polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]
lines:
  - name: door
    a: [5, -1]
    b: [5, 1]
)";

laflector_lcm::sensor_status_t status(const std::string& sensor, int8_t state) {
  laflector_lcm::sensor_status_t s{};
  s.sensor = sensor;
  s.state = state;
  s.scan_rate_hz = 12.5;
  s.scans_dropped = 3;
  s.last_error = state == laflector_lcm::sensor_status_t::STATE_ERROR ? "no device" : "";
  return s;
}

TEST(DashboardStateTest, StateObjectHasTheExactPeopleZonesAndLines) {
  const auto site = site::parseSite(kSite, "office.yaml");
  DashboardState st(site);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // 1 in the desk, 2 tentative (not a person), 3 occluded (hidden) right of the door, its velocity unknown.
  ASSERT_TRUE(st.onTracks(tracksMsg(1000000, 7,
                                {trackMsg(1, 1.5, 0.5, 0.25, -0.5), trackMsg(2, 1.0, 1.0, 0, 0, track_t::STATE_TENTATIVE),
                                 trackMsg(3, 6.0, 0.25, nan, 1.0, track_t::STATE_OCCLUDED)}),
                          42));
  json j = st.state(100);
  EXPECT_EQ(j["utime"], 1000000);
  EXPECT_EQ(j["seq"], 7);
  EXPECT_EQ(j["recv_utime"], 42);
  EXPECT_EQ(j["tracks"], json::parse(R"([{"id":1,"x":1.5,"y":0.5,"vx":0.25,"vy":-0.5,"state":"confirmed"},
                                         {"id":3,"x":6.0,"y":0.25,"vx":0.0,"vy":1.0,"state":"occluded"}])"));
  EXPECT_EQ(j["people"], 2);
  EXPECT_EQ(j["zones"], json::parse(R"({"desk":1})"));
  EXPECT_EQ(j["lines"], json::parse(R"({"door":{"entries":0,"exits":0}})"));
  EXPECT_EQ(j["sensors"], json::parse(R"({"lidar_a":"NO STATUS","lidar_b":"NO STATUS"})"));
  EXPECT_EQ(j["skipped"], 0);

  // 3 walks through the door from its right to its left: an entry; 1 stays.
  ASSERT_TRUE(st.onTracks(tracksMsg(1100000, 8, {trackMsg(1, 1.5, 0.5, 0, 0), trackMsg(3, 4.0, 0.25, -20, 0)}), 43));
  j = st.state(100);
  EXPECT_EQ(j["people"], 2);
  EXPECT_EQ(j["zones"]["desk"], 1);
  EXPECT_EQ(j["lines"], json::parse(R"({"door":{"entries":1,"exits":0}})"));
  EXPECT_NEAR(j["dwell"]["desk"]["now_mean_s"].get<double>(), 0.1, 1e-9);
  EXPECT_EQ(j["dwell"]["desk"]["visits"], 0);
  // 1 leaves; its visit ends once it has been away longer than the grace (1 s).
  ASSERT_TRUE(st.onTracks(tracksMsg(1500000, 9, {trackMsg(3, 3.5, 0.25, 0, 0)}), 44));
  EXPECT_EQ(st.state(100)["dwell"]["desk"]["visits"], 0);
  ASSERT_TRUE(st.onTracks(tracksMsg(2200000, 10, {trackMsg(3, 3.0, 0.25, 0, 0)}), 45));
  j = st.state(100);
  EXPECT_EQ(j["zones"]["desk"], 0);
  EXPECT_EQ(j["dwell"]["desk"]["visits"], 1);
  EXPECT_NEAR(j["dwell"]["desk"]["mean_s"].get<double>(), 0.1, 1e-9);
  EXPECT_EQ(j["dwell"]["desk"]["now_mean_s"], 0.0);
  EXPECT_EQ(st.accepted(), 4);
}

TEST(DashboardStateTest, BadRepeatedAndOutOfOrderMessagesAreCountedAndSkipped) {
  const auto site = site::parseSite(kSite, "office.yaml");
  DashboardOptions o;
  o.restart_after_backstep_s = 3.0;
  DashboardState st(site, o);
  ASSERT_TRUE(st.onTracks(tracksMsg(5000000, 1, {trackMsg(1, 6.0, 0.0, 0, 0)}), 1));
  auto bad = tracksMsg(5100000, 2, {trackMsg(1, 4.0, 0.0, 0, 0)});
  bad.ntracks = 3;  // does not match the array
  EXPECT_FALSE(st.onTracks(bad, 2));
  EXPECT_FALSE(st.onTracks(tracksMsg(5000000, 1, {trackMsg(1, 4.0, 0.0, 0, 0)}), 3));  // repeated
  EXPECT_FALSE(st.onTracks(tracksMsg(4500000, 3, {trackMsg(1, 4.0, 0.0, 0, 0)}), 4));  // 0.5 s back: out of order
  EXPECT_EQ(st.skips().count("bad tracks_t"), 1);
  EXPECT_EQ(st.skips().count("repeated TRACKS"), 1);
  EXPECT_EQ(st.skips().count("out-of-order TRACKS"), 1);
  json j = st.state(0);
  EXPECT_EQ(j["seq"], 1);
  EXPECT_EQ(j["tracks"][0]["x"], 6.0);
  EXPECT_EQ(j["skipped"], 3);
  // A non-finite position: that track is left out (counted), the others shown.
  const double inf = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(st.onTracks(tracksMsg(5200000, 4, {trackMsg(1, 4.0, 0.0, 0, 0), trackMsg(2, inf, 1.0, 0, 0)}), 5));
  j = st.state(0);
  EXPECT_EQ(j["people"], 1);
  EXPECT_EQ(j["lines"]["door"]["entries"], 1);
  EXPECT_EQ(st.skips().count("non-finite track position"), 1);
  // 4.2 s back (more than 3 s): a new run (a replay started again); the counts start afresh.
  ASSERT_TRUE(st.onTracks(tracksMsg(1000000, 1, {trackMsg(9, 1.0, 1.0, 0, 0)}), 6));
  j = st.state(0);
  EXPECT_EQ(st.restarts(), 1);
  EXPECT_EQ(j["lines"]["door"]["entries"], 0);
  EXPECT_EQ(j["zones"]["desk"], 1);
  EXPECT_EQ(j["tracks"][0]["id"], 9);
}

TEST(DashboardStateTest, SensorStatesFollowStatusMessagesAndGoSilent) {
  const auto site = site::parseSite(kSite, "office.yaml");
  DashboardState st(site);
  st.onStatus(status("lidar_a", laflector_lcm::sensor_status_t::STATE_OK), 100000000);
  st.onStatus(status("other", laflector_lcm::sensor_status_t::STATE_ERROR), 100000000);
  st.onStatus(status("Bad Name!", laflector_lcm::sensor_status_t::STATE_OK), 100000000);
  json j = st.state(101000000);
  EXPECT_EQ(j["sensors"], json::parse(R"({"lidar_a":"OK","lidar_b":"NO STATUS","other":"ERROR"})"));
  EXPECT_EQ(j["sensor_info"]["lidar_a"]["rate_hz"], 12.5);
  EXPECT_EQ(j["sensor_info"]["lidar_a"]["scans_dropped"], 3);
  EXPECT_EQ(j["sensor_info"]["other"]["last_error"], "no device");
  EXPECT_NEAR(j["sensor_info"]["lidar_a"]["age_s"].get<double>(), 1.0, 1e-9);
  // 3 s without a report: SILENT (the node or the tracker is gone).
  EXPECT_EQ(st.state(103500000)["sensors"]["lidar_a"], "SILENT");
  st.onStatus(status("lidar_a", laflector_lcm::sensor_status_t::STATE_BUMPED), 103600000);
  EXPECT_EQ(st.state(103700000)["sensors"]["lidar_a"], "BUMPED");
}

TEST(DashboardStateTest, HistoryKeepsTheMostPeoplePerStep) {
  const auto site = site::parseSite(kSite, "office.yaml");
  DashboardOptions o;
  o.history_step_s = 10;
  o.history_s = 30;
  DashboardState st(site, o);
  ASSERT_TRUE(st.takeHistoryChanged());  // the empty chart
  EXPECT_FALSE(st.takeHistoryChanged());
  st.onTracks(tracksMsg(1000000, 1, {trackMsg(1, 1, 1, 0, 0), trackMsg(2, 1, 1, 0, 0)}), 0);
  st.onTracks(tracksMsg(2000000, 2, {trackMsg(1, 1, 1, 0, 0)}), 0);
  EXPECT_TRUE(st.takeHistoryChanged());
  st.onTracks(tracksMsg(3000000, 3, {trackMsg(1, 1, 1, 0, 0)}), 0);
  EXPECT_FALSE(st.takeHistoryChanged());  // fewer than the step's most
  st.onTracks(tracksMsg(12000000, 4, {}), 0);
  st.onTracks(tracksMsg(45000000, 5, {trackMsg(1, 1, 1, 0, 0)}), 0);
  EXPECT_TRUE(st.takeHistoryChanged());
  // Buckets 0 and 10 fell out of the 30 s window ending at bucket 40.
  EXPECT_EQ(st.history(), json::parse(R"({"step_s":10.0,"t":[40.0],"people":[1]})"));
}

TEST(DashboardStateTest, SitePlanHasWallRunsFromTheMapAndTheSiteShapes) {
  const std::string dir = testing::makeTempDir("dashboard_plan");
  mapping::StaticMapOptions mo;
  mo.resolution_m = 0.1;
  mapping::StaticMap map = mapping::StaticMap::blank(0.0, 1.0, 0.0, 0.5, mo);
  for (int cx = 2; cx <= 4; ++cx) map.setCell(cx, 1, mapping::CellState::kOccupied);
  map.setCell(7, 3, mapping::CellState::kOccupied);
  map.setCell(6, 3, mapping::CellState::kFree);
  map.saveGridmap(dir + "/map.gridmap.gz");
  std::ofstream(dir + "/site.yaml") << kSite << "map: map.gridmap.gz\n";
  const auto site = site::loadSite(dir + "/site.yaml");
  const json plan = sitePlan(site);
  const auto m = mapping::StaticMap::loadGridmap(dir + "/map.gridmap.gz");
  const double c = m.resolution();
  ASSERT_EQ(plan["walls"]["runs"].size(), 2u) << plan["walls"].dump();
  const auto run = [&](int i) { return plan["walls"]["runs"][static_cast<std::size_t>(i)].get<std::vector<double>>(); };
  EXPECT_NEAR(run(0)[0], m.xMin() + 2 * c, 1e-9);
  EXPECT_NEAR(run(0)[1], m.xMin() + 5 * c, 1e-9);
  EXPECT_NEAR(run(0)[2], m.yMin() + 1.5 * c, 1e-9);
  EXPECT_NEAR(run(1)[0], m.xMin() + 7 * c, 1e-9);
  EXPECT_NEAR(run(1)[1], m.xMin() + 8 * c, 1e-9);
  EXPECT_NEAR(plan["walls"]["cell_m"].get<double>(), c, 1e-12);
  EXPECT_EQ(plan["zones"], json::parse(R"([{"name":"desk","polygon":[[0.0,0.0],[2.0,0.0],[2.0,2.0],[0.0,2.0]]}])"));
  EXPECT_EQ(plan["lines"], json::parse(R"([{"name":"door","a":[5.0,-1.0],"b":[5.0,1.0]}])"));
  EXPECT_EQ(plan["sensors"][0]["x"], 1.0);
  EXPECT_NEAR(plan["sensors"][0]["yaw"].get<double>(), M_PI / 2, 1e-12);
  EXPECT_TRUE(plan["sensors"][1]["x"].is_null());
  // Without a map: no walls; a map that is not there: a clear error.
  EXPECT_TRUE(sitePlan(site::parseSite(kSite, "office.yaml"))["walls"]["runs"].empty());
  std::ofstream(dir + "/broken.yaml") << kSite << "map: missing.gridmap.gz\n";
  EXPECT_THROW(sitePlan(site::loadSite(dir + "/broken.yaml")), Error);
}

}  // namespace
}  // namespace laflector::web
