// laflector-site up on a simulated four-sensor site: four laflector-simdevice
// processes (simulated Hokuyos speaking SCIP 2.0) read through MRPT's real
// CHokuyoURG driver by the laflector-node processes laflector-site starts,
// with the tracker and the analytics. Every process comes up and TRACKS with
// people arrive; the tracker, SIGKILLed, is restarted within 2 s and TRACKS
// with people resume; SIGTERM stops everything and leaves no process behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <regex>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include "laflector_lcm/track_t.hpp"
#include "laflector_lcm/tracks_t.hpp"
#include "laflector_lcm/zone_counts_t.hpp"
#include "testing/process.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

bool alive(pid_t pid) {
  if (pid <= 0) return false;
  const std::string stat = testing::readFile("/proc/" + std::to_string(pid) + "/stat");
  const auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

// TRACKS and ZONE_COUNTS as they arrive (wall clock), on a thread of its own.
class Watcher {
 public:
  explicit Watcher(const std::string& url) : lcm_(url) {
    lcm_.subscribe("TRACKS", &Watcher::onTracks, this);
    lcm_.subscribe("ZONE_COUNTS", &Watcher::onCounts, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(50);
    });
  }
  ~Watcher() {
    stop_ = true;
    thread_.join();
  }
  bool good() { return lcm_.good(); }
  struct Update {
    Clock::time_point at;
    int confirmed = 0;
  };
  std::vector<Update> tracks() {
    std::lock_guard<std::mutex> lk(mu_);
    return tracks_;
  }
  int counts() {
    std::lock_guard<std::mutex> lk(mu_);
    return counts_;
  }

 private:
  void onTracks(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::tracks_t* m) {
    Update u{Clock::now(), 0};
    for (const auto& t : m->tracks) u.confirmed += t.state == laflector_lcm::track_t::STATE_CONFIRMED;
    std::lock_guard<std::mutex> lk(mu_);
    tracks_.push_back(u);
  }
  void onCounts(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::zone_counts_t*) {
    std::lock_guard<std::mutex> lk(mu_);
    ++counts_;
  }
  lcm::LCM lcm_;
  std::atomic<bool> stop_{false};
  std::mutex mu_;
  std::vector<Update> tracks_;
  int counts_ = 0;
  std::thread thread_;
};

nlohmann::json readStatus(const std::string& path) {
  const std::string s = testing::readFile(path);
  if (s.empty()) return {};
  try {
    return nlohmann::json::parse(s);
  } catch (const std::exception&) {
    return {};
  }
}

nlohmann::json child(const nlohmann::json& status, const std::string& name) {
  if (status.contains("children"))
    for (const auto& c : status["children"])
      if (c["name"] == name) return c;
  return {};
}

TEST(SiteUpTest, FourSimulatedSensorsTrackerRestartedWithin2sTracksResume) {
  const std::string dir = testing::makeTempDir("site_up");
  const std::string bin = testing::binDir();
  // Four simulated devices, each on a free port.
  std::vector<std::unique_ptr<testing::BackgroundProcess>> devices;
  std::string site = "name: sim4\nsensors:\n";
  for (int i = 0; i < 4; ++i) {
    const std::string log = dir + "/device" + std::to_string(i) + ".log";
    devices.push_back(std::make_unique<testing::BackgroundProcess>("exec " + bin + "/laflector-simdevice --port 0", log));
    std::smatch m;
    std::string out;
    for (int k = 0; k < 500; ++k) {
      out = testing::readFile(log);
      if (std::regex_search(out, m, std::regex("listening on 127\\.0\\.0\\.1:([0-9]+)"))) break;
      std::this_thread::sleep_for(10ms);
    }
    ASSERT_EQ(m.size(), 2u) << out;
    const std::string ini = "sim" + std::to_string(i) + ".ini";
    std::ofstream(dir + "/" + ini) << "[SIM]\ndriver = CHokuyoURG\nIP_DIR = 127.0.0.1\nPORT_DIR = " << m[1]
                                   << "\ndisable_firmware_timestamp = true\n";
    // All four see the same room from its origin (each device walks its own person).
    site += "  - name: lidar" + std::to_string(i) + "\n    pose: {x: 0, y: 0, yaw_deg: 0}\n    driver_ini: " + ini +
            "\n    driver_section: SIM\n";
  }
  site += "zones:\n  - name: room\n    polygon: [[-0.5, -3], [6.5, -3], [6.5, 3], [-0.5, 3]]\n";
  std::ofstream(dir + "/site.yaml") << site;
  const std::string url = "udpm://239.255.76.69:" + std::to_string(7000 + (getpid() + 911) % 2000) +
                          "?ttl=0&recv_buf_size=4194304";
  Watcher watch(url);
  ASSERT_TRUE(watch.good());
  const std::string status_file = dir + "/status.json";
  testing::BackgroundProcess up("exec " + bin + "/laflector-site up " + dir + "/site.yaml --lcm-url '" + url +
                                    "' --no-web --status-file " + status_file + " --log-dir " + dir +
                                    "/logs --status-interval 2",
                                dir + "/site.log");
  auto logs = [&] {
    std::string s = up.output();
    for (const char* n : {"tracker", "report", "node_lidar0"})
      s += std::string("\n--- ") + n + "\n" + testing::readFile(dir + "/logs/" + n + ".log");
    return s;
  };
  // Every process comes up.
  nlohmann::json st;
  for (int k = 0; k < 300; ++k) {
    st = readStatus(status_file);
    if (st.contains("children") && st["children"].size() == 6u) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(st["children"].size(), 6u) << logs();
  for (const char* n : {"node_lidar0", "node_lidar1", "node_lidar2", "node_lidar3", "tracker", "report"})
    EXPECT_EQ(child(st, n)["state"], "running") << n << "\n" << st.dump(1);
  // TRACKS with people.
  auto confirmedSince = [&](Clock::time_point t) {
    for (const auto& u : watch.tracks())
      if (u.at >= t && u.confirmed > 0) return u.at;
    return Clock::time_point{};
  };
  const auto t_start = Clock::now();
  Clock::time_point first{};
  for (int k = 0; k < 300 && first == Clock::time_point{}; ++k) {
    std::this_thread::sleep_for(50ms);
    first = confirmedSince(t_start);
  }
  ASSERT_NE(first, Clock::time_point{}) << "no TRACKS with a confirmed track in 15 s\n" << logs();
  EXPECT_GT(watch.counts(), 0) << "no ZONE_COUNTS from the report\n" << logs();
  // Kill the tracker.
  st = readStatus(status_file);
  const pid_t tracker = child(st, "tracker")["pid"].get<pid_t>();
  ASSERT_TRUE(alive(tracker));
  const auto t_kill = Clock::now();
  ASSERT_EQ(kill(tracker, SIGKILL), 0);
  pid_t restarted = -1;
  Clock::time_point t_restarted{};
  while (Clock::now() - t_kill < 5s) {
    st = readStatus(status_file);
    const auto c = child(st, "tracker");
    if (!c.is_null() && c["state"] == "running" && c["pid"].get<pid_t>() != tracker) {
      restarted = c["pid"].get<pid_t>();
      t_restarted = Clock::now();
      EXPECT_EQ(c["restarts"].get<int>(), 1);
      EXPECT_EQ(c["last_exit"], "signal 9 (Killed)");
      break;
    }
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(restarted, 0) << logs();
  const double restart_s = std::chrono::duration<double>(t_restarted - t_kill).count();
  EXPECT_LT(restart_s, 2.0);
  EXPECT_TRUE(alive(restarted));
  // TRACKS with people resume from the new tracker.
  Clock::time_point resumed{};
  for (int k = 0; k < 300 && resumed == Clock::time_point{}; ++k) {
    std::this_thread::sleep_for(50ms);
    resumed = confirmedSince(t_restarted);
  }
  ASSERT_NE(resumed, Clock::time_point{}) << "no TRACKS with a confirmed track after the restart\n" << logs();
  const double resume_s = std::chrono::duration<double>(resumed - t_kill).count();
  EXPECT_NE(up.output().find("tracker died (signal 9 (Killed) after "), std::string::npos) << up.output();
  EXPECT_NE(up.output().find("tracker restarted (pid " + std::to_string(restarted) + ", restart 1)"), std::string::npos)
      << up.output();
  // The other processes were not touched.
  for (const char* n : {"node_lidar0", "node_lidar1", "node_lidar2", "node_lidar3", "report"})
    EXPECT_EQ(child(st, n)["restarts"].get<int>(), 0) << n;
  // SIGTERM: everything stops, nothing is left.
  std::vector<pid_t> pids;
  for (const auto& c : readStatus(status_file)["children"]) pids.push_back(c["pid"].get<pid_t>());
  kill(up.pid(), SIGTERM);
  EXPECT_EQ(up.wait(15.0), 0) << up.output();
  for (pid_t p : pids) EXPECT_FALSE(alive(p)) << "pid " << p << " left behind";
  EXPECT_NE(up.output().find("laflector-site: stopped 6 processes"), std::string::npos) << up.output();
  std::printf("laflector-site: first TRACKS with people %.2f s after start; tracker restarted %.3f s after SIGKILL, "
              "TRACKS with people again %.2f s after it\n",
              std::chrono::duration<double>(first - t_start).count(), restart_s, resume_s);
}

}  // namespace
}  // namespace laflector
