// The dashboard in a real browser: headless Chromium opens laflector-web's
// page while a recorded TRACKS log (laflector-tracker on a laflector-sim
// scene) plays over LCM UDP multicast with the real lcm-logplayer. While it
// plays, and at the end, the test reads what the page drew (circle.person:
// data-id, cx, cy in site metres; the people count) and compares it with the
// TRACKS message of the update the page says it drew; it also measures the
// latency from TRACKS (received by the test's own LCM subscriber) to the
// animation frame that drew it (window.laflector.drawLog). Skipped without
// chromium. The latency bound here only catches a stuck page; the figure is
// measured under control in bench/web.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "laflector_lcm/sensor_status_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "testing/chromium.h"
#include "testing/process.h"
#include "testing/test_util.h"
#include "testing/web_client.h"

namespace laflector {
namespace {

using nlohmann::json;

std::string privateUrl(int offset) {
  const int port = 7000 + static_cast<int>((getpid() * 7 + offset) % 2000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0&recv_buf_size=4194304";
}

/// Wall time each TRACKS update_seq arrived at this process [us].
struct Receipts {
  std::mutex m;
  std::map<int64_t, int64_t> recv_us;
  void on(const lcm::ReceiveBuffer* rb, const std::string&, const laflector_lcm::tracks_t* msg) {
    const int64_t now = std::chrono::duration_cast<std::chrono::microseconds>(
                            std::chrono::system_clock::now().time_since_epoch()).count();
    (void)rb;
    std::lock_guard<std::mutex> lock(m);
    recv_us.emplace(msg->update_seq, now);
  }
};

/// The people of a TRACKS message as the page must draw them: id -> (x, y).
std::map<int64_t, std::pair<double, double>> people(const laflector_lcm::tracks_t& m) {
  std::map<int64_t, std::pair<double, double>> out;
  for (const auto& t : m.tracks)
    if ((t.state == laflector_lcm::track_t::STATE_CONFIRMED || t.state == laflector_lcm::track_t::STATE_OCCLUDED) &&
        std::isfinite(t.x) && std::isfinite(t.y))
      out[t.id] = {t.x, t.y};
  return out;
}

const char* kSnapshot = R"JS((() => {
  const c = Array.from(document.querySelectorAll('#persons circle.person')).map(
      (e) => [Number(e.dataset.id), Number(e.getAttribute('cx')), Number(e.getAttribute('cy'))]);
  return { seq: laflector.drawnSeq, people: document.getElementById('people').textContent, circles: c };
})())JS";

/// Compares a snapshot of the page with the TRACKS message it says it drew.
int checkSnapshot(const json& snap, const std::map<int64_t, laflector_lcm::tracks_t>& log) {
  const int64_t seq = snap["seq"];
  const auto it = log.find(seq);
  EXPECT_NE(it, log.end()) << "the page drew update " << seq << ", not in the log";
  if (it == log.end()) return 0;
  const auto want = people(it->second);
  EXPECT_EQ(snap["people"].get<std::string>(), std::to_string(want.size())) << "update " << seq;
  EXPECT_EQ(snap["circles"].size(), want.size()) << "update " << seq;
  for (const auto& c : snap["circles"]) {
    const int64_t id = c[0];
    const auto w = want.find(id);
    EXPECT_NE(w, want.end()) << "update " << seq << ": track " << id << " drawn but not in TRACKS";
    if (w == want.end()) continue;
    EXPECT_EQ(c[1].get<double>(), w->second.first) << "update " << seq << " track " << id;  // exact: JS round-trips
    EXPECT_EQ(c[2].get<double>(), w->second.second) << "update " << seq << " track " << id;
  }
  return static_cast<int>(want.size());
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(p * (v.size() - 1) + 0.5)))];
}

TEST(WebBrowserTest, PageDrawsEveryTrackAtItsPositionWhileRecordedTracksPlay) {
  if (testing::findChromium().empty()) GTEST_SKIP() << "chromium not installed (scripts/packages.txt)";
  const std::string dir = testing::makeTempDir("web_browser");
  const std::string bin = testing::binDir();
  auto r = testing::runCommand(bin + "/laflector-sim --scenario multi --duration 14 --out " + dir + "/sim", 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = testing::runCommand(bin + "/laflector-tracker --quiet --site " + dir + "/sim/site.yaml --input " + dir +
                              "/sim/scans.lcmlog --tracks-csv " + dir + "/tracks.csv --tracks-lcmlog " + dir + "/tracks.lcmlog",
                          120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The walls: the static map laflector-map learns from the same recording.
  r = testing::runCommand(bin + "/laflector-map --site " + dir + "/sim/site.yaml --input " + dir +
                              "/sim/scans.lcmlog --out " + dir + "/map",
                          120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  {
    std::ofstream site(dir + "/site.yaml");
    site << testing::readFile(dir + "/sim/site.yaml") << "map: map/map.gridmap.gz\n";
  }
  std::map<int64_t, laflector_lcm::tracks_t> log;
  std::size_t most = 0;
  {
    lcm::LogFile in(dir + "/tracks.lcmlog", "r");
    ASSERT_TRUE(in.good());
    while (const lcm::LogEvent* ev = in.readNextEvent()) {
      if (ev->channel != "TRACKS") continue;
      laflector_lcm::tracks_t m;
      ASSERT_GE(m.decode(ev->data, 0, ev->datalen), 0);
      most = std::max(most, people(m).size());
      log[m.update_seq] = m;
    }
  }
  ASSERT_GT(log.size(), 100u);
  ASSERT_GE(most, 3u) << "the scene should have several people at once";

  const std::string url = privateUrl(21);
  testing::BackgroundProcess web("exec " + bin + "/laflector-web --site " + dir + "/site.yaml --lcm-url '" + url +
                                     "' --listen 127.0.0.1:0 --chart-step 1 --duration 120",
                                 dir + "/web.log");
  const uint16_t port = testing::servedPort(web);
  ASSERT_GT(port, 0) << web.output();

  const json plan = json::parse(testing::httpGet(port, "/api/site").body);
  ASSERT_GE(plan["sensors"].size(), 2u);
  const std::string ok_sensor = plan["sensors"][0]["name"], failed_sensor = plan["sensors"][1]["name"];

  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  Receipts receipts;
  lcm.subscribe("TRACKS", &Receipts::on, &receipts);
  std::atomic<bool> stop{false};
  std::thread lcm_thread([&] {
    int64_t last_status = 0;
    while (!stop) {
      lcm.handleTimeout(50);
      const int64_t now = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::steady_clock::now().time_since_epoch()).count();
      if (now - last_status < 500) continue;
      last_status = now;
      // The site's first sensor is fine, its second has failed.
      for (int i = 0; i < 2; ++i) {
        laflector_lcm::sensor_status_t st{};
        st.sensor = i == 0 ? ok_sensor : failed_sensor;
        st.state = i == 0 ? laflector_lcm::sensor_status_t::STATE_OK : laflector_lcm::sensor_status_t::STATE_ERROR;
        st.scan_rate_hz = 10;
        st.last_error = i == 0 ? "" : "no device";
        lcm.publish("STATUS_" + st.sensor, &st);
      }
    }
  });

  {
    testing::HeadlessChromium page("http://127.0.0.1:" + std::to_string(port) + "/", dir + "/chromium", 1280, 800);
    ASSERT_TRUE(page.waitFor("window.laflector && laflector.plan && document.getElementById('link').className.includes('up')",
                             30))
        << testing::readFile(dir + "/chromium/chromium.log");
    EXPECT_EQ(page.evaluate("document.querySelectorAll('#zones polygon').length").get<int>(),
              static_cast<int>(plan["zones"].size()));
    EXPECT_EQ(page.evaluate("document.querySelectorAll('#sensors polygon').length").get<int>(),
              static_cast<int>(plan["sensors"].size()));
    // Every wall run of the map is one rectangle of the walls' path.
    ASSERT_GT(plan["walls"]["runs"].size(), 50u);
    EXPECT_EQ(page.evaluate("document.getElementById('walls').getAttribute('d').split('M').length - 1").get<int>(),
              static_cast<int>(plan["walls"]["runs"].size()));

    testing::BackgroundProcess player("lcm-logplayer -l '" + url + "' -s 1 " + dir + "/tracks.lcmlog", dir + "/player.log");
    int snapshots = 0, people_checked = 0, most_drawn = -1;
    std::string png;  // the page when it showed the most people (for the docs)
    while (player.running()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(700));
      const json snap = page.evaluate(kSnapshot);
      if (snap["seq"].get<int64_t>() < 0 || !log.count(snap["seq"].get<int64_t>())) continue;
      const int n = checkSnapshot(snap, log);
      people_checked += n;
      ++snapshots;
      if (n >= most_drawn) {  // the latest of the fullest moments
        most_drawn = n;
        png = page.screenshotPng();
      }
    }
    EXPECT_EQ(player.wait(5), 0) << player.output();
    // The last update, once the page has drawn it.
    const int64_t last = log.rbegin()->first;
    ASSERT_TRUE(page.waitFor("laflector.drawnSeq === " + std::to_string(last), 10)) << page.evaluate(kSnapshot).dump();
    people_checked += checkSnapshot(page.evaluate(kSnapshot), log);
    ++snapshots;
    EXPECT_GE(snapshots, 8);
    EXPECT_GE(people_checked, 10);

    // The occupancy chart: a step per second of the scene (--chart-step 1).
    EXPECT_GE(page.evaluate("document.getElementById('chart-line').getAttribute('points').split(' ').length").get<int>(), 20);
    // Sensors coloured by their STATUS.
    const auto sensorIs = [&](const std::string& name, const std::string& cls) {
      return "document.querySelector('polygon.sensor[data-sensor=\"" + name + "\"]').classList.contains('" + cls + "')";
    };
    EXPECT_TRUE(page.waitFor(sensorIs(failed_sensor, "st-error"), 5));
    EXPECT_TRUE(page.evaluate(sensorIs(ok_sensor, "st-ok")).get<bool>());

    // Latency: TRACKS received here -> the animation frame that drew it.
    const json draws = page.evaluate("laflector.drawLog");
    std::map<int64_t, double> drawn_ms;
    for (const auto& d : draws) drawn_ms.emplace(d["seq"].get<int64_t>(), d["drawn_ms"].get<double>());
    std::vector<double> latency_ms;
    {
      std::lock_guard<std::mutex> lock(receipts.m);
      for (const auto& [seq, recv_us] : receipts.recv_us)
        if (auto it = drawn_ms.find(seq); it != drawn_ms.end()) latency_ms.push_back(it->second - recv_us * 1e-3);
      EXPECT_EQ(receipts.recv_us.size(), log.size()) << "the test's own subscriber lost TRACKS";
    }
    const double drawn_fraction = static_cast<double>(latency_ms.size()) / static_cast<double>(log.size());
    const double p50 = percentile(latency_ms, 0.5), p99 = percentile(latency_ms, 0.99);
    std::printf("browser: %zu of %zu TRACKS updates drawn; latency TRACKS -> page p50 %.1f ms, p99 %.1f ms, max %.1f ms\n",
                latency_ms.size(), log.size(), p50, p99, percentile(latency_ms, 1.0));
    // The page draws at its frame rate: an update followed by another within
    // one frame is superseded (the tracker here updates at ~50 Hz), but every
    // update reaches the page.
    EXPECT_GE(page.evaluate("laflector.received").get<int>(), static_cast<int>(log.size()));
    EXPECT_GE(drawn_fraction, 0.5) << "too many updates superseded before a frame drew them";
    EXPECT_GT(p50, -5.0) << "clocks disagree";
    // How fast is measured by build/bench/bench_web_latency (docs/benchmarks.md),
    // not asserted here: a timed assertion fails under load, not on a slow page.

    ASSERT_GT(png.size(), 10000u);
    EXPECT_EQ(png.substr(1, 3), "PNG");
    std::ofstream(dir + "/dashboard.png", std::ios::binary) << png;
    if (const char* out = std::getenv("LAFLECTOR_WEB_SCREENSHOT")) std::ofstream(out, std::ios::binary) << png;
  }
  stop = true;
  lcm_thread.join();
  EXPECT_EQ(web.stop(SIGTERM), 0) << web.output();
}

}  // namespace
}  // namespace laflector
