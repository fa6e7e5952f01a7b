// laflector-web as a user runs it: TRACKS published over LCM UDP multicast
// (a port private to this test process), by the test and by the real
// lcm-logplayer from a TRACKS log; /ws delivers one state object per TRACKS
// update, none lost or doubled, with the exact values; GET /api/state returns
// the same object. A non-local --listen without --token is refused.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "laflector_lcm/sensor_status_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "testing/process.h"
#include "testing/test_util.h"
#include "testing/tracks_messages.h"
#include "testing/web_client.h"

namespace laflector {
namespace {

using testing::trackMsg;
using testing::tracksMsg;

using nlohmann::json;
using laflector_lcm::track_t;

std::string privateUrl(int offset) {
  const int port = 7000 + static_cast<int>((getpid() * 7 + offset) % 2000);
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0&recv_buf_size=4194304";
}

const char* kSite = R"(name: shop
sensors:
  - name: front
    pose: {x: 0.0, y: 0.0, yaw_deg: 0.0}
zones:
  - name: till
    polygon: [[0, 0], [2, 0], [2, 2], [0, 2]]
lines:
  - name: door
    a: [5, -1]
    b: [5, 1]
)";

/// Frame k of the scene (k = 0..n-1, 15 Hz): person 10 walks from x = 7.02 in
/// through the door to the till at 1.5 m/s; person 20 stands in the till;
/// person 30 is tentative (not shown).
laflector_lcm::tracks_t sceneFrame(int k) {
  laflector_lcm::tracks_t m{};
  m.utime = 1700000000000000 + static_cast<int64_t>(k) * 66667;
  m.update_seq = k;
  const double x = 7.02 - 0.1 * k;  // 0.1 m a frame
  m.tracks = {trackMsg(10, x, 0.5, -1.5, 0.0), trackMsg(20, 1.25, 1.75, 0.0, 0.0, track_t::STATE_OCCLUDED),
              trackMsg(30, 3.0, 3.0, 0.0, 0.0, track_t::STATE_TENTATIVE)};
  m.ntracks = static_cast<int32_t>(m.tracks.size());
  return m;
}

struct Web {
  std::string dir;
  std::unique_ptr<testing::BackgroundProcess> proc;
  uint16_t port = 0;
};

Web startWeb(const std::string& url, const std::string& extra = "", double duration_s = 60) {
  Web w;
  w.dir = testing::makeTempDir("web_app");
  std::ofstream(w.dir + "/site.yaml") << kSite;
  w.proc = std::make_unique<testing::BackgroundProcess>(
      "exec " + testing::binDir() + "/laflector-web --site " + w.dir + "/site.yaml --lcm-url '" + url +
          "' --listen 127.0.0.1:0 --duration " + std::to_string(duration_s) + " " + extra,
      w.dir + "/web.log");
  w.port = testing::servedPort(*w.proc);
  return w;
}

/// Reads state objects until one has seq `last` (or nothing for 5 s); by seq.
std::map<int64_t, std::vector<json>> collect(testing::WsClient& ws, int64_t last, double timeout_s = 20) {
  std::map<int64_t, std::vector<json>> got;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    auto m = ws.next(5);
    if (!m) break;
    json j = json::parse(m->text);
    if (j["utime"] == 0) continue;  // the empty state before the first TRACKS
    const int64_t seq = j["seq"];
    got[seq].push_back(std::move(j));
    if (seq == last) break;
  }
  return got;
}

void expectFrameState(const json& j, int k) {
  const double x = 7.02 - 0.1 * k;
  EXPECT_EQ(j["tracks"], json::parse("[{\"id\":10,\"x\":" + json(x).dump() +
                                     ",\"y\":0.5,\"vx\":-1.5,\"vy\":0.0,\"state\":\"confirmed\"},"
                                     "{\"id\":20,\"x\":1.25,\"y\":1.75,\"vx\":0.0,\"vy\":0.0,\"state\":\"occluded\"}]"))
      << "frame " << k;
  EXPECT_EQ(j["people"], 2);
  EXPECT_EQ(j["utime"], sceneFrame(k).utime);
  // In the till: 20 always, 10 once x < 2; through the door once x < 5 - hysteresis.
  EXPECT_EQ(j["zones"]["till"], x < 2.0 ? 2 : 1) << "frame " << k;
  EXPECT_EQ(j["lines"]["door"]["entries"], x < 4.95 ? 1 : 0) << "frame " << k;
  EXPECT_EQ(j["lines"]["door"]["exits"], 0);
}

TEST(WebAppTest, EveryTracksUpdateArrivesOnceOverWsWithExactValues) {
  const std::string url = privateUrl(11);
  Web w = startWeb(url);
  ASSERT_GT(w.port, 0) << w.proc->output();
  testing::WsClient ws(w.port, "/ws");
  lcm::LCM lcm(url);
  ASSERT_TRUE(lcm.good());
  laflector_lcm::sensor_status_t st{};
  st.sensor = "front";
  st.state = laflector_lcm::sensor_status_t::STATE_OK;
  lcm.publish("STATUS_front", &st);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const int n = 60;
  for (int k = 0; k < n; ++k) {
    const auto f = sceneFrame(k);
    lcm.publish("TRACKS", &f);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const auto got = collect(ws, n - 1);
  ASSERT_EQ(static_cast<int>(got.size()), n) << w.proc->output();
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(got.count(k), 1u) << "frame " << k << " lost";
    EXPECT_EQ(got.at(k).size(), 1u) << "frame " << k << " doubled";
    expectFrameState(got.at(k).front(), k);
  }
  EXPECT_EQ(got.at(n - 1).front()["sensors"], json::parse(R"({"front":"OK"})"));
  // GET /api/state: the same object.
  const auto r = testing::httpGet(w.port, "/api/state");
  ASSERT_EQ(r.status, 200);
  const json s = json::parse(r.body);
  EXPECT_EQ(s["seq"], n - 1);
  expectFrameState(s, n - 1);
  const auto plan = testing::httpGet(w.port, "/api/site");
  ASSERT_EQ(plan.status, 200);
  EXPECT_EQ(json::parse(plan.body)["zones"][0]["name"], "till");
  const auto page = testing::httpGet(w.port, "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("dashboard.js"), std::string::npos);
  EXPECT_EQ(testing::httpGet(w.port, "/dashboard.js").status, 200);
  EXPECT_EQ(w.proc->stop(SIGTERM), 0);
  EXPECT_NE(w.proc->output().find("60 TRACKS messages shown"), std::string::npos) << w.proc->output();
}

TEST(WebAppTest, TracksLogPlayedByLcmLogplayerArrivesOnceEach) {
  const std::string url = privateUrl(12);
  const std::string dir = testing::makeTempDir("web_logplay");
  const int n = 45;  // 3 s at 15 Hz
  {
    lcm::LogFile log(dir + "/tracks.lcmlog", "w");
    ASSERT_TRUE(log.good());
    for (int k = 0; k < n; ++k) {
      const auto f = sceneFrame(k);
      std::string buf(static_cast<std::size_t>(f.getEncodedSize()), '\0');
      f.encode(buf.data(), 0, static_cast<int>(buf.size()));
      lcm::LogEvent ev{};
      ev.eventnum = k;
      ev.timestamp = f.utime;
      ev.channel = "TRACKS";
      ev.datalen = static_cast<int32_t>(buf.size());
      ev.data = buf.data();
      ASSERT_EQ(log.writeEvent(&ev), 0);
    }
  }
  Web w = startWeb(url);
  ASSERT_GT(w.port, 0) << w.proc->output();
  testing::WsClient ws(w.port, "/ws");
  testing::BackgroundProcess player("lcm-logplayer -l '" + url + "' -s 1 " + dir + "/tracks.lcmlog", dir + "/player.log");
  const auto got = collect(ws, n - 1);
  EXPECT_EQ(player.wait(10), 0) << player.output();
  ASSERT_EQ(static_cast<int>(got.size()), n) << w.proc->output();
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(got.count(k), 1u) << "frame " << k << " lost";
    EXPECT_EQ(got.at(k).size(), 1u) << "frame " << k << " doubled";
    expectFrameState(got.at(k).front(), k);
  }
  const json s = json::parse(testing::httpGet(w.port, "/api/state").body);
  expectFrameState(s, n - 1);
  EXPECT_EQ(s["lines"]["door"]["entries"], 1);
}

TEST(WebAppTest, NonLocalListenWithoutTokenIsRefused) {
  const std::string dir = testing::makeTempDir("web_token");
  std::ofstream(dir + "/site.yaml") << kSite;
  const std::string app = testing::binDir() + "/laflector-web --site " + dir + "/site.yaml --lcm-url memq:// ";
  auto r = testing::runCommand(app + "--listen 0.0.0.0:0 --duration 5", 30);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("give --token TOKEN"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("serving"), std::string::npos) << r.output;
  r = testing::runCommand(app + "--listen 0.0.0.0:0 --token abc --duration 5", 30);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("8 characters or more"), std::string::npos) << r.output;
  r = testing::runCommand(app + "--listen somewhere:80 --duration 5", 30);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("not an IP address"), std::string::npos) << r.output;
  r = testing::runCommand(testing::binDir() + "/laflector-web --site " + dir + "/missing.yaml --duration 1", 30);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;

  // With a token, on every interface: every request needs it.
  testing::BackgroundProcess web("exec " + app + "--listen 0.0.0.0:0 --token good-token-123 --duration 30", dir + "/web.log");
  const uint16_t port = testing::servedPort(web);
  ASSERT_GT(port, 0) << web.output();
  EXPECT_EQ(web.output().find("good-token-123"), std::string::npos) << "the token is printed";
  EXPECT_EQ(testing::httpGet(port, "/api/state").status, 401);
  EXPECT_EQ(testing::httpGet(port, "/").status, 401);
  EXPECT_EQ(testing::wsHandshakeStatus(port, "/ws"), 401);
  EXPECT_EQ(testing::httpGet(port, "/api/state?token=good-token-123").status, 200);
  EXPECT_EQ(testing::wsHandshakeStatus(port, "/ws?token=good-token-123"), 101);
  EXPECT_EQ(web.stop(SIGTERM), 0);
}

}  // namespace
}  // namespace laflector
