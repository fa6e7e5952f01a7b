#include "report/live.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <thread>

#include "laflector_lcm/tracks_t.hpp"
#include "laflector_lcm/zone_counts_t.hpp"
#include "testing/test_util.h"
#include "testing/tracks_messages.h"
#include "influx/influx_server.h"

namespace laflector::report {
namespace {

using testing::trackMsg;
using testing::tracksMsg;

const char* kSite = R"(name: office
sensors:
  - name: lidar_a
zones:
  - name: desk
    polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]
lines:
  - name: door
    a: [5, -1]
    b: [5, 1]
)";

struct CountsSink {
  std::vector<laflector_lcm::zone_counts_t> got;
  void on(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::zone_counts_t* m) { got.push_back(*m); }
};

/// Person 1 walks from x = 6 through the door to the desk; person 2 is
/// tentative in the desk (not counted); person 3 stands in the desk, hidden
/// (occluded: counted at its predicted position); track 4 in the desk is
/// coasting (unseen in clear view: nobody, not counted).
std::vector<laflector_lcm::tracks_t> scenario() {
  std::vector<laflector_lcm::tracks_t> frames;
  for (int k = 0; k <= 50; ++k) {
    const double a = k / 50.0;
    using laflector_lcm::track_t;
    const int64_t utime = 1000000 + k * 100000;
    frames.push_back(tracksMsg(utime, utime,
                                        {trackMsg(1, 6.0 - 5.0 * a, 0.5 * a),
                                         trackMsg(2, 1, 1, 0, 0, track_t::STATE_TENTATIVE),
                                         trackMsg(3, 0.5, 0.5, 0, 0, track_t::STATE_OCCLUDED),
                                         trackMsg(4, 0.7, 0.7, 0, 0, track_t::STATE_COASTING)}));
  }
  return frames;
}

TEST(LiveZoneCountsTest, PublishesCountsPerTracksMessageOverMemq) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  const auto site = site::parseSite(kSite, "office.yaml");
  LiveZoneCounts live(lcm, site);
  CountsSink sink;
  lcm.subscribe("ZONE_COUNTS", &CountsSink::on, &sink);
  const auto frames = scenario();
  for (const auto& f : frames) {
    lcm.publish("TRACKS", &f);
    while (lcm.handleTimeout(0) > 0) {
    }
  }
  ASSERT_EQ(sink.got.size(), frames.size());
  EXPECT_EQ(live.messages(), static_cast<int64_t>(frames.size()));
  const auto& first = sink.got.front();
  EXPECT_EQ(first.utime, 1000000);
  EXPECT_EQ(first.people_total, 2);  // 1 and 3 (2 is tentative, 4 coasting)
  ASSERT_EQ(first.nzones, 1);
  EXPECT_EQ(first.zone[0], "desk");
  EXPECT_EQ(first.count[0], 1);
  EXPECT_EQ(first.entries[0], 0);
  const auto& last = sink.got.back();
  EXPECT_EQ(last.count[0], 2);  // 1 arrived at the desk
  ASSERT_EQ(last.nlines, 1);
  EXPECT_EQ(last.line[0], "door");
  EXPECT_EQ(last.entries[0], 1);
  EXPECT_EQ(last.exits[0], 0);
  // The collected samples feed a report of the run.
  const auto tracks = live.tracks();
  ASSERT_EQ(tracks.tracks.size(), 2u);
  EXPECT_EQ(tracks.tracks[0].samples.size(), frames.size());
  EXPECT_EQ(live.tracks().sampleCount(), 2 * frames.size());
}

TEST(LiveZoneCountsTest, BadMessageIsCountedNotFatal) {
  lcm::LCM lcm("memq://");
  const auto site = site::parseSite(kSite, "office.yaml");
  LiveZoneCounts live(lcm, site);
  auto f = tracksMsg(5, 5, {trackMsg(1, std::nan(""), 0)});
  lcm.publish("TRACKS", &f);
  lcm.handleTimeout(100);
  EXPECT_EQ(live.skips().count("non-finite track position"), 1);
  EXPECT_EQ(live.published(), 1);
  EXPECT_EQ(live.counts().people_total, 0);
}

/// Runs laflector-report live over udpm with `extra` flags, feeds it the
/// scenario until it has had 200 TRACKS messages; returns its output and
/// the ZONE_COUNTS it published.
struct LiveRun {
  testing::CommandResult result;
  std::vector<laflector_lcm::zone_counts_t> counts;
  std::string dir;
};

LiveRun runLiveApp(const std::string& extra, int port_offset) {
  LiveRun run;
  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(7000 + (getpid() + port_offset) % 2000) + "?ttl=0";
  run.dir = testing::makeTempDir("live_app");
  {
    std::ofstream f(run.dir + "/site.yaml");
    f << kSite;
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) return run;
  CountsSink sink;
  lcm.subscribe("ZONE_COUNTS", &CountsSink::on, &sink);
  std::atomic<bool> done{false};
  std::thread app([&] {
    run.result = testing::runCommand(testing::binDir() + "/laflector-report --site " + run.dir +
                                         "/site.yaml --lcm-url '" + url + "' --max-messages 200 --out " + run.dir +
                                         "/rep " + extra,
                                     60);
    done = true;
  });
  const auto frames = scenario();
  // Repeat the first frame until the app answers (it may not be subscribed yet).
  for (int i = 0; i < 300 && sink.got.empty() && !done; ++i) {
    lcm.publish("TRACKS", &frames[0]);
    lcm.handleTimeout(20);
  }
  if (!sink.got.empty()) {
    for (std::size_t k = 1; k < frames.size(); ++k) {
      lcm.publish("TRACKS", &frames[k]);
      lcm.handleTimeout(5);
    }
  }
  // Then the last frame again until the app has had its 200 messages.
  auto last = frames.back();
  for (int i = 0; i < 1000 && !done; ++i) {
    last.utime += 100000;
    lcm.publish("TRACKS", &last);
    lcm.handleTimeout(10);
  }
  app.join();
  while (lcm.handleTimeout(50) > 0) {
  }
  run.counts = sink.got;
  return run;
}

TEST(LiveReportAppTest, AppCountsLiveOverUdpmAndWritesTheRunReport) {
  const LiveRun run = runLiveApp("", 0);
  ASSERT_EQ(run.result.exit_code, 0) << run.result.output;
  EXPECT_NE(run.result.output.find("200 TRACKS messages"), std::string::npos) << run.result.output;
  ASSERT_FALSE(run.counts.empty()) << "no ZONE_COUNTS from laflector-report";
  EXPECT_EQ(run.counts.back().entries[0], 1);
  EXPECT_EQ(run.counts.back().exits[0], 0);
  EXPECT_EQ(run.counts.back().count[0], 2);
  const auto j = nlohmann::json::parse(testing::readFile(run.dir + "/rep/summary.json"));
  EXPECT_EQ(j["unique_visitors"], 2);
  EXPECT_EQ(j["lines"]["door"]["entries"], 1);
  EXPECT_EQ(j["zones"]["desk"]["entries"], 2);
}

TEST(LiveReportAppTest, AppWritesTracksAndCountsToInfluxdb) {
  if (!influx::haveInfluxd()) GTEST_SKIP() << "influxd not installed (apt-get install influxdb): skipping";
  influx::InfluxServer server;
  ASSERT_TRUE(server.start()) << server.log();
  const LiveRun run = runLiveApp("--influx http://127.0.0.1:" + std::to_string(server.port()) + "/live", 1);
  ASSERT_EQ(run.result.exit_code, 0) << run.result.output;
  EXPECT_NE(run.result.output.find("dropped 0 (buffer full)"), std::string::npos) << run.result.output;
  // One line_count point per TRACKS message (200), the last with the entry.
  auto row = server.queryRow("live", "SELECT count(entries), last(entries) FROM line_count WHERE line = 'door'");
  ASSERT_EQ(row.size(), 3u) << row.dump();
  EXPECT_EQ(row[1], 200);
  EXPECT_EQ(row[2], 1);
  row = server.queryRow("live", "SELECT last(\"count\") FROM zone_count WHERE zone = 'desk'");
  ASSERT_EQ(row.size(), 2u) << row.dump();
  EXPECT_EQ(row[1], 2);
  row = server.queryRow("live", "SELECT count(x) FROM track WHERE track_id = '3'");
  ASSERT_EQ(row.size(), 2u) << row.dump();
  EXPECT_EQ(row[1], 200);
}

}  // namespace
}  // namespace laflector::report
