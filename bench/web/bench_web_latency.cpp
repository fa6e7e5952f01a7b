// Dashboard latency: TRACKS published over LCM UDP multicast -> laflector-web
// -> (a) a WebSocket client's receipt of the state object, (b) with --page,
// the animation frame of headless Chromium's page that drew it. N people
// moving at R Hz (default 200 at 15 Hz, the issue's figure). Prints p50, p90,
// p99 and max of both, frames lost, and the CPU time laflector-web and
// Chromium used.
//   build/bench/bench_web_latency [--people 200] [--rate 15] [--seconds 30] [--page]
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "laflector_lcm/tracks_t.hpp"
#include "testing/chromium.h"
#include "testing/process.h"
#include "testing/test_util.h"
#include "testing/web_client.h"

namespace {

using namespace laflector;
using nlohmann::json;

int64_t wallUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double cpuSecondsOf(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(f, line)) return -1;
  std::istringstream rest(line.substr(line.rfind(')') + 2));
  std::string skip;
  for (int i = 0; i < 11; ++i) rest >> skip;
  double ut = 0, st = 0;
  rest >> ut >> st;
  return (ut + st) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Figures {
  std::size_t n = 0;
  double p50 = 0, p90 = 0, p99 = 0, max = 0;
};
Figures figures(std::vector<double> v) {
  Figures f;
  f.n = v.size();
  if (v.empty()) return f;
  std::sort(v.begin(), v.end());
  const auto at = [&](double p) { return v[static_cast<std::size_t>(std::floor(p * (v.size() - 1) + 0.5))]; };
  f.p50 = at(0.5);
  f.p90 = at(0.9);
  f.p99 = at(0.99);
  f.max = v.back();
  return f;
}

const char* kSite = R"(name: hall
sensors:
  - name: north
    pose: {x: 0.0, y: 15.0, yaw_deg: -90.0}
  - name: south
    pose: {x: 0.0, y: -15.0, yaw_deg: 90.0}
  - name: east
    pose: {x: 15.0, y: 0.0, yaw_deg: 180.0}
  - name: west
    pose: {x: -15.0, y: 0.0, yaw_deg: 0.0}
zones:
  - name: ne
    polygon: [[0, 0], [15, 0], [15, 15], [0, 15]]
  - name: nw
    polygon: [[-15, 0], [0, 0], [0, 15], [-15, 15]]
  - name: se
    polygon: [[0, -15], [15, -15], [15, 0], [0, 0]]
  - name: sw
    polygon: [[-15, -15], [0, -15], [0, 0], [-15, 0]]
lines:
  - name: middle
    a: [0, -15]
    b: [0, 15]
  - name: equator
    a: [-15, 0]
    b: [15, 0]
)";

}  // namespace

int main(int argc, char** argv) {
  int people = 200;
  double rate_hz = 15, seconds = 30;
  bool page = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--people" && i + 1 < argc) people = std::atoi(argv[++i]);
    else if (a == "--rate" && i + 1 < argc) rate_hz = std::atof(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--page") page = true;
    else {
      std::fprintf(stderr, "usage: bench_web_latency [--people N] [--rate HZ] [--seconds S] [--page]\n");
      return 2;
    }
  }
  const std::string dir = testing::makeTempDir("bench_web");
  std::ofstream(dir + "/site.yaml") << kSite;
  const int udp_port = 7000 + static_cast<int>((getpid() * 7 + 3) % 2000);
  const std::string url = "udpm://239.255.76.67:" + std::to_string(udp_port) + "?ttl=0&recv_buf_size=4194304";
  testing::BackgroundProcess web("exec " + testing::binDir() + "/laflector-web --site " + dir + "/site.yaml --lcm-url '" +
                                     url + "' --listen 127.0.0.1:0",
                                 dir + "/web.log");
  const uint16_t port = testing::servedPort(web);
  if (port == 0) {
    std::fprintf(stderr, "laflector-web did not start:\n%s\n", web.output().c_str());
    return 1;
  }
  testing::WsClient ws(port, "/ws");
  std::unique_ptr<testing::HeadlessChromium> chrome;
  if (page) {
    chrome = std::make_unique<testing::HeadlessChromium>("http://127.0.0.1:" + std::to_string(port) + "/",
                                                         dir + "/chromium", 1280, 800);
    if (!chrome->waitFor("window.laflector && laflector.plan && document.getElementById('link').className.includes('up')", 30)) {
      std::fprintf(stderr, "the page did not connect\n");
      return 1;
    }
  }
  lcm::LCM lcm(url);
  const int frames = static_cast<int>(std::lround(seconds * rate_hz));
  const int warmup = static_cast<int>(std::lround(rate_hz));  // the first second is not counted
  std::vector<int64_t> sent_us(static_cast<std::size_t>(frames), 0);
  laflector_lcm::tracks_t msg{};
  msg.ntracks = people;
  msg.tracks.resize(static_cast<std::size_t>(people));
  const double cpu_web0 = cpuSecondsOf(web.pid()), cpu_chrome0 = chrome ? chrome->cpuSeconds() : 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < frames; ++k) {
    std::this_thread::sleep_until(t0 + std::chrono::microseconds(static_cast<int64_t>(k * 1e6 / rate_hz)));
    const double t = k / rate_hz;
    for (int i = 0; i < people; ++i) {
      // Everyone walks a circle of their own at 1.2 m/s.
      auto& tr = msg.tracks[static_cast<std::size_t>(i)];
      const double r = 2.0 + (i % 12), w = 1.2 / r, ph = i * 0.7;
      const double cx = -8.0 + (i % 5) * 4.0, cy = -8.0 + (i / 5 % 5) * 4.0;
      tr.id = i + 1;
      tr.state = laflector_lcm::track_t::STATE_CONFIRMED;
      tr.x = cx + r * std::cos(w * t + ph);
      tr.y = cy + r * std::sin(w * t + ph);
      tr.vx = -r * w * std::sin(w * t + ph);
      tr.vy = r * w * std::cos(w * t + ph);
      tr.age_s = t;
      tr.nsensors = 2;
      tr.sensors = {"north", "east"};
    }
    msg.update_seq = k;
    msg.utime = wallUs();
    sent_us[static_cast<std::size_t>(k)] = msg.utime;
    lcm.publish("TRACKS", &msg);
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double cpu_web = cpuSecondsOf(web.pid()) - cpu_web0;

  std::vector<double> ws_ms;
  std::map<int64_t, bool> ws_seen;
  std::size_t state_bytes = 0;
  while (auto m = ws.next(0.5)) {
    state_bytes = std::max(state_bytes, m->text.size());
    const auto p = m->text.find("\"seq\":");
    if (p == std::string::npos) continue;
    const int64_t seq = std::atoll(m->text.c_str() + p + 6);
    if (seq < 0 || seq >= frames || !json::parse(m->text)["utime"].get<int64_t>() || ws_seen[seq]) continue;
    ws_seen[seq] = true;
    if (seq >= warmup) ws_ms.push_back((m->recv_wall_us - sent_us[static_cast<std::size_t>(seq)]) * 1e-3);
  }
  const Figures w = figures(ws_ms);
  const double counted = frames - warmup;
  std::printf("bench_web_latency: %d people at %.0f Hz for %.0f s (%d TRACKS, first %d not counted), %.1f KB a state object\n",
              people, rate_hz, seconds, frames, warmup, state_bytes / 1024.0);
  std::printf("  TRACKS -> WebSocket client receipt: %zu of %.0f received, p50 %.2f ms, p90 %.2f ms, p99 %.2f ms, max %.2f ms\n",
              w.n, counted, w.p50, w.p90, w.p99, w.max);
  std::printf("  laflector-web CPU: %.2f s over %.0f s (%.1f %% of a core)\n", cpu_web, seconds, 100.0 * cpu_web / seconds);
  if (chrome) {
    const json log = chrome->evaluate("laflector.drawLog");
    std::map<int64_t, double> drawn;
    for (const auto& d : log) drawn.emplace(d["seq"].get<int64_t>(), d["drawn_ms"].get<double>());
    std::vector<double> page_ms;
    for (int k = warmup; k < frames; ++k)
      if (auto it = drawn.find(k); it != drawn.end()) page_ms.push_back(it->second - sent_us[static_cast<std::size_t>(k)] * 1e-3);
    const Figures p = figures(page_ms);
    const double cpu_chrome = chrome->cpuSeconds() - cpu_chrome0;
    std::printf("  TRACKS -> page animation frame that drew it: %zu of %.0f drawn, p50 %.2f ms, p90 %.2f ms, p99 %.2f ms, max %.2f ms\n",
                p.n, counted, p.p50, p.p90, p.p99, p.max);
    std::printf("  chromium CPU (all its processes): %.2f s (%.1f %% of a core)\n", cpu_chrome, 100.0 * cpu_chrome / seconds);
  }
  std::ifstream la("/proc/loadavg");
  std::string load;
  std::getline(la, load);
  std::printf("  load average during the run: %s\n", load.c_str());
  web.stop(SIGTERM);
  return 0;
}
