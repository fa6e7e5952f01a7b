// laflector-tracker --live fed over UDP multicast by one laflector-node per
// sensor replaying a simulated recording, as a user deploys it:
//  - on one host (loopback): the published TRACKS equal the offline run of the
//    same recording, and score against the simulator's ground truth;
//  - a node stopped mid-run: its STATUS goes STALE, its tracks hand over to
//    the other sensor; restarted, it is OK and used again;
//  - on three "hosts" (network namespaces joined by veth pairs on a bridge,
//    multicast routed, ttl=1): the same tracks and every STATUS arrive.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/scan_t.hpp>
#include <laflector_lcm/sensor_status_t.hpp>
#include <laflector_lcm/tracks_t.hpp>
#include <laflector_lcm/track_t.hpp>

#include "eval/csv_io.h"
#include "eval/evaluate.h"
#include "eval/lcm_io.h"
#include "node/lcm_listener.h"
#include "sim/simulate.h"
#include "testing/process.h"
#include "testing/test_util.h"
#include "tracker_app/offline.h"

namespace laflector {
namespace {

using laflector_lcm::sensor_status_t;
using testing::BackgroundProcess;

constexpr double kLeadInS = 3.0;  // empty room first: the live tracker learns the background online
constexpr double kSceneS = 12.0;
// Each node paces its own replay from when it started, and starting one takes
// up to ~2 s on a loaded 2-core machine: the reorder window covers that skew.
constexpr double kReorderS = 3.0;
// When every node has ended, the tracker releases its reorder window at
// once (kReorderS x 25 updates); it paces that backlog so that none is lost,
// and the figures are taken over the whole scene.
constexpr double kUntilS = kLeadInS + kSceneS;

std::string bin(const std::string& app) { return testing::binDir() + "/laflector-" + app; }

// The 2-sensor scene ("two": both people always in view of room_west), once per test process.
const std::string& recordingDir() {
  static const std::string dir = [] {
    const std::string d = testing::makeTempDir("live_rec");
    sim::runSimulator("two", 1, 0, d, kSceneS, kLeadInS);
    return d;
  }();
  return dir;
}

// An LCM URL of this test process (other tests run in parallel).
std::string udpmUrl(int ttl) {
  return "udpm://239.255.76.68:" + std::to_string(7000 + getpid() % 2000) + "?ttl=" + std::to_string(ttl) +
         "&recv_buf_size=4194304";  // a larger socket buffer for bursts
}

// Events of one channel of an LCM log whose utime lies in [t0_s, t1_s) of the
// scene (relative to the first event), written to a new log.
void writeSlice(const std::string& in, const std::string& channel, double t0_s, double t1_s, const std::string& out) {
  const auto events = node::readLogEvents(in);
  ASSERT_FALSE(events.empty());
  const int64_t first = events.front().timestamp_us;
  lcm::LogFile log(out, "w");
  ASSERT_TRUE(log.good()) << out;
  for (const auto& e : events) {
    const double t = (e.timestamp_us - first) * 1e-6;
    if (e.channel != channel || t < t0_s || t >= t1_s) continue;
    lcm::LogEvent ev{};
    ev.timestamp = e.timestamp_us;
    ev.channel = e.channel;
    ev.datalen = static_cast<int32_t>(e.data.size());
    ev.data = const_cast<uint8_t*>(e.data.data());
    ASSERT_EQ(log.writeEvent(&ev), 0);
  }
}

struct Status {
  int64_t utime = 0;
  int state = -1;
  int64_t scans_total = 0;
};

struct Published {
  std::vector<eval::TrackSample> confirmed;          // TRACKS, confirmed tracks
  std::vector<laflector_lcm::tracks_t> tracks;       // every TRACKS message
  std::map<std::string, std::vector<Status>> status; // by channel, tracker's and nodes' alike
  std::map<std::string, int64_t> scans;              // SCAN_ messages that arrived, by channel
  std::map<std::string, std::vector<int64_t>> arrivals_us;  // their receive (wall) times
};

Published readPublished(const std::string& log) {
  Published p;
  p.confirmed = eval::readTracksLcmLog(log, {}).samples;
  for (const auto& e : node::readLogEvents(log)) {
    const int n = static_cast<int>(e.data.size());
    if (e.channel == "TRACKS") {
      laflector_lcm::tracks_t m{};
      if (m.decode(e.data.data(), 0, n) >= 0) p.tracks.push_back(m);
    } else if (e.channel.rfind("STATUS_", 0) == 0) {
      sensor_status_t m{};
      if (m.decode(e.data.data(), 0, n) >= 0) p.status[e.channel].push_back({m.utime, m.state, m.scans_total});
    } else if (e.channel.rfind("SCAN_", 0) == 0) {
      ++p.scans[e.channel];
      p.arrivals_us[e.channel].push_back(e.timestamp_us);
    }
  }
  return p;
}

// Offline run of the same recording with the live runner's settings.
tracker_app::OfflineResult offlineRun() {
  tracker_app::OfflineOptions o;
  o.tracks_csv = testing::makeTempDir("live_offline") + "/tracks.csv";
  o.site_path = recordingDir() + "/site.yaml";
  o.input = recordingDir() + "/scans.lcmlog";
  o.reorder_window_s = kReorderS;
  o.warmup_s = 0.0;  // live has no warm-up pass
  o.smooth = false;  // live publishes the online estimate, not the fixed-lag smoothed tracks
  o.quiet = true;
  return tracker_app::runOfflineFile(o);
}

// Fraction of the offline rows up to kUntilS that the live TRACKS hold at the
// same stamp, with the same id, within 1 cm.
double fractionMatchingOffline(const std::vector<eval::TrackSample>& live, const tracker_app::OfflineResult& off) {
  std::map<std::pair<int64_t, std::string>, eval::Point> by_key;
  for (const auto& s : live) by_key[{std::llround(s.t_s * 1e3), s.track_id}] = s.p;
  const double epoch_s = static_cast<double>(sim::Scenario{}.epoch_ns) * 1e-9;
  int64_t same = 0, rows = 0;
  for (const auto& r : off.track_rows) {
    if (r.t - epoch_s > kUntilS) continue;
    ++rows;
    const auto it = by_key.find({std::llround(r.t * 1e3), std::to_string(r.id)});
    if (it != by_key.end() && std::hypot(it->second.x_m - r.x, it->second.y_m - r.y) < 0.01) ++same;
  }
  return rows == 0 ? 0.0 : static_cast<double>(same) / static_cast<double>(rows);
}


// CLEAR MOT and IDF1 against the simulator's ground truth up to kUntilS,
// leaving out the scene-time windows `skip` [t0, t1).
eval::EvalReport score(std::vector<eval::TrackSample> tracks, const std::vector<std::pair<double, double>>& skip = {}) {
  std::vector<eval::GtSample> gt = eval::readGroundTruthCsv(recordingDir() + "/gt_tracks.csv").samples;
  const double epoch_s = static_cast<double>(sim::Scenario{}.epoch_ns) * 1e-9;
  const auto skipped = [&](double t_s) {
    for (const auto& w : skip)
      if (t_s - epoch_s >= w.first && t_s - epoch_s < w.second) return true;
    return t_s - epoch_s > kUntilS;
  };
  gt.erase(std::remove_if(gt.begin(), gt.end(), [&](const auto& g) { return skipped(g.t_s); }), gt.end());
  tracks.erase(std::remove_if(tracks.begin(), tracks.end(), [&](const auto& t) { return skipped(t.t_s); }),
               tracks.end());
  return eval::evaluate(gt, tracks, {});
}

std::set<std::string> ids(const std::vector<eval::TrackSample>& tracks) {
  std::set<std::string> s;
  for (const auto& t : tracks) s.insert(t.track_id);
  return s;
}

// Runs `cmd` in namespace `ns` (empty: here).
std::string in(const std::string& ns, const std::string& cmd) {
  return ns.empty() ? "exec " + cmd : "exec ip netns exec " + ns + " " + cmd;
}

// Waits until a process wrote `text` (false after timeout_s).
bool waitForOutput(const BackgroundProcess& p, const std::string& text, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (p.output().find(text) == std::string::npos)
    if (std::chrono::steady_clock::now() > until) return false;
    else std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return true;
}

// The tracker, live on `url` until stopped; returns once it has subscribed.
std::unique_ptr<BackgroundProcess> startTracker(const std::string& ns, const std::string& url, const std::string& dir) {
  auto p = std::make_unique<BackgroundProcess>(
      in(ns, bin("tracker") + " --live --site " + recordingDir() + "/site.yaml --lcm-url '" + url +
                 "' --reorder-window " + std::to_string(kReorderS) + " --duration 120 --tracks-csv " + dir + "/live.csv"),
      dir + "/tracker.txt");
  EXPECT_TRUE(waitForOutput(*p, "laflector-tracker: live on", 30)) << p->output();
  return p;
}

// Stops the tracker as a user does (Ctrl-C) once the tracker has said STALE
// for every silent sensor (status once a second, STALE after 1 s).
// Stops the tracker as a user does (Ctrl-C) once it has published
// everything (its reorder window is flushed when all sensors have been
// silent that long) and said STALE for the silent sensors (status once a
// second, STALE after 1 s).
void stopTracker(BackgroundProcess& tracker) {
  std::this_thread::sleep_for(std::chrono::duration<double>(kReorderS + 1.5));
  EXPECT_EQ(tracker.stop(SIGINT, 20), 0) << tracker.output();
}

struct Hosts {
  std::string tracker, west, east;  // network namespaces; empty = this one
};

// Logger and tracker on `h.tracker`, one node per sensor on its host, all
// replaying at `speed`; returns what the logger recorded.
Published runDistributed(const Hosts& h, const std::string& url, double speed, const std::string& dir) {
  const std::string rec = recordingDir();
  const double run_s = (kLeadInS + kSceneS) / speed;
  BackgroundProcess logger(in(h.tracker, "lcm-logger --lcm-url='" + url + "' " + dir + "/live.lcmlog"),
                           dir + "/logger.txt");
  const auto tracker = startTracker(h.tracker, url, dir);
  auto node = [&](const std::string& ns, const std::string& sensor) {
    return in(ns, bin("node") + " --sensor " + sensor + " --input " + rec + "/scans.lcmlog --topic SCAN_" + sensor +
                      " --speed " + std::to_string(speed) + " --lcm-url '" + url + "'");
  };
  BackgroundProcess west(node(h.west, "room_west"), dir + "/west.txt");
  BackgroundProcess east(node(h.east, "room_east"), dir + "/east.txt");
  EXPECT_EQ(west.wait(run_s + 20), 0) << west.output();
  EXPECT_EQ(east.wait(10), 0) << east.output();
  stopTracker(*tracker);
  logger.stop(SIGINT);
  return readPublished(dir + "/live.lcmlog");
}

// What a run over UDP must show, wherever the processes ran.
void expectLikeOffline(const Published& p) {
  const tracker_app::OfflineResult off = offlineRun();
  ASSERT_GT(off.track_rows.size(), 100u);
  // Every scan crossed the network (SCAN_ recorded on the tracker's host).
  EXPECT_EQ(p.scans.at("SCAN_room_west") + p.scans.at("SCAN_room_east"), off.scans);
  // The tracks are the offline run's (same stamps, ids, positions), one
  // TRACKS message per update, none lost (the final release of the reorder
  // window included).
  ASSERT_FALSE(p.tracks.empty());
  std::set<int64_t> seqs;
  for (const auto& m : p.tracks) seqs.insert(m.update_seq);
  for (int64_t q = 1; q <= off.updates; ++q) EXPECT_TRUE(seqs.count(q)) << "TRACKS update " << q << " lost";
  EXPECT_EQ(static_cast<int64_t>(seqs.size()), off.updates);
  EXPECT_GE(fractionMatchingOffline(p.confirmed, off), 0.98);
  // And right: two people, two identities, close to the ground truth.
  EXPECT_EQ(ids(p.confirmed).size(), 2u);
  const eval::EvalReport r = score(p.confirmed);
  EXPECT_GE(r.mot.mota, 0.8);
  EXPECT_LE(r.mot.motp_m, 0.10);
  EXPECT_EQ(r.mot.id_switches, 0);
  EXPECT_GE(r.identity.idf1, 0.9);
  // STATUS of both sensors: OK while the nodes ran, from the nodes (ENDED at
  // the end of their input) and from the tracker (STALE once they stopped).
  for (const std::string ch : {"STATUS_room_west", "STATUS_room_east"}) {
    ASSERT_TRUE(p.status.count(ch)) << ch;
    std::set<int> states;
    for (const auto& s : p.status.at(ch)) states.insert(s.state);
    EXPECT_TRUE(states.count(sensor_status_t::STATE_OK)) << ch;
    EXPECT_TRUE(states.count(sensor_status_t::STATE_ENDED)) << ch << ": the node's last status";
    EXPECT_TRUE(states.count(sensor_status_t::STATE_STALE)) << ch << ": the tracker's status after the node ended";
  }
}

TEST(LiveTracker, NodesOverUdpmPublishTheOfflineTracks) {
  const std::string dir = testing::makeTempDir("live_udpm");
  expectLikeOffline(runDistributed({}, udpmUrl(0), 2.0, dir));
}

// Blocks until SCAN_<sensor> on `url` carries a stamp at or past scene time
// t_s (false after timeout_s).
bool waitForSceneTime(const std::string& url, const std::string& sensor, double t_s, double timeout_s) {
  struct Watch {
    int64_t until_us = 0;
    bool reached = false;
    void onScan(const lcm::ReceiveBuffer* rbuf, const std::string&) {
      laflector_lcm::scan_t m{};
      if (m.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) >= 0 && m.utime >= until_us) reached = true;
    }
  } watch;
  watch.until_us = sim::Scenario{}.epoch_ns / 1000 + static_cast<int64_t>(t_s * 1e6);
  lcm::LCM lcm(url);
  if (!lcm.good()) return false;
  lcm.subscribe("SCAN_" + sensor, &Watch::onScan, &watch);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!watch.reached && std::chrono::steady_clock::now() < until) lcm.handleTimeout(50);
  return watch.reached;
}

TEST(LiveTracker, StoppedNodeGoesStaleHandsOverAndIsUsedAgainWhenRestarted) {
  const std::string rec = recordingDir(), dir = testing::makeTempDir("live_stop");
  const std::string url = udpmUrl(0);
  // room_east publishes scene time [0, 6) s, is stopped, and a new node
  // publishes [10, end) from when room_west's replay reaches 9.5 s.
  constexpr double kStopS = 6.0, kRestartS = 10.0, kEndS = kLeadInS + kSceneS;
  writeSlice(rec + "/scans.lcmlog", "SCAN_room_east", 0.0, kStopS, dir + "/east1.lcmlog");
  writeSlice(rec + "/scans.lcmlog", "SCAN_room_east", kRestartS, 1e9, dir + "/east2.lcmlog");
  BackgroundProcess logger("exec lcm-logger --lcm-url='" + url + "' " + dir + "/live.lcmlog", dir + "/logger.txt");
  const auto tracker = startTracker("", url, dir);
  auto node = [&](const std::string& sensor, const std::string& log) {
    return "exec " + bin("node") + " --sensor " + sensor + " --input " + log + " --lcm-url '" + url + "'";
  };
  BackgroundProcess west(node("room_west", rec + "/scans.lcmlog") + " --topic SCAN_room_west", dir + "/west.txt");
  {
    BackgroundProcess east1(node("room_east", dir + "/east1.lcmlog"), dir + "/east1.txt");
    EXPECT_EQ(east1.wait(kStopS + 10), 0) << east1.output();
  }
  ASSERT_TRUE(waitForSceneTime(url, "room_west", kRestartS - 0.5, kRestartS + 10)) << west.output();
  BackgroundProcess east2(node("room_east", dir + "/east2.lcmlog"), dir + "/east2.txt");
  EXPECT_EQ(west.wait(kEndS + 20), 0) << west.output();
  EXPECT_EQ(east2.wait(15), 0) << east2.output();
  stopTracker(*tracker);
  logger.stop(SIGINT);
  const Published p = readPublished(dir + "/live.lcmlog");
  const auto east1_scans = static_cast<int64_t>(node::readLogEvents(dir + "/east1.lcmlog").size());
  const auto east2_scans = static_cast<int64_t>(node::readLogEvents(dir + "/east2.lcmlog").size());

  // Every scan arrived; when room_east went silent and when it came back
  // (receive times on the tracker's host).
  const auto& east = p.arrivals_us.at("SCAN_room_east");
  ASSERT_EQ(static_cast<int64_t>(east.size()), east1_scans + east2_scans);
  const int64_t stopped_us = east[east1_scans - 1], restarted_us = east[east1_scans];
  ASSERT_GT(restarted_us - stopped_us, 2'500'000) << "gap too short for STALE";
  // STATUS_room_east from the tracker: STALE in the gap, OK again after the
  // restart (its scans_total counts on from before the stop; the restarted
  // node's own count starts at 0).
  bool stale_in_gap = false, ok_after = false;
  for (const auto& s : p.status.at("STATUS_room_east")) {
    if (s.state == sensor_status_t::STATE_STALE && s.utime > stopped_us + 1'000'000 && s.utime < restarted_us)
      stale_in_gap = true;
    if (s.state == sensor_status_t::STATE_OK && s.utime > restarted_us + 1'000'000 && s.scans_total > east1_scans)
      ok_after = true;
  }
  EXPECT_TRUE(stale_in_gap);
  EXPECT_TRUE(ok_after);
  // Tracks (scene time from their stamps): while room_east is stopped both
  // people stay confirmed, with their identities, seen by room_west alone
  // (handed over: room_west sees both all along); after the restart
  // room_east sees them again.
  const int64_t epoch_us = sim::Scenario{}.epoch_ns / 1000;
  std::set<int64_t> ids_before, ids_gap;
  int gap_msgs = 0, gap_wrong = 0, after_east = 0;
  for (const auto& m : p.tracks) {
    const double t = (m.utime - epoch_us) * 1e-6;
    const bool in_gap = t > kStopS + 1.1 && t < kRestartS - 0.1;
    int confirmed = 0;
    for (const auto& tr : m.tracks) {
      if (tr.state != laflector_lcm::track_t::STATE_CONFIRMED) continue;
      ++confirmed;
      const std::set<std::string> seen(tr.sensors.begin(), tr.sensors.end());
      if (t > kStopS - 1.0 && t < kStopS) ids_before.insert(tr.id);
      if (in_gap) {
        ids_gap.insert(tr.id);
        gap_wrong += seen != std::set<std::string>{"room_west"};
      }
      if (t > kRestartS + 0.5) after_east += seen.count("room_east") > 0;
    }
    if (in_gap) {
      ++gap_msgs;
      EXPECT_EQ(confirmed, 2) << "at " << t << " s";
    }
  }
  EXPECT_GE(gap_msgs, 20);
  EXPECT_EQ(gap_wrong, 0);
  EXPECT_EQ(ids_gap, ids_before);
  EXPECT_GT(after_east, 50);
  EXPECT_EQ(ids(p.confirmed).size(), 2u);
  // Scored where both sensors run, after the first confirmations (people
  // walk in at kLeadInS; a track is confirmed after 4 hits), and outside the
  // gap (only the 10 Hz sensor updates there: some 15 Hz ground-truth frames
  // have no TRACKS message within the time tolerance).
  const eval::EvalReport r = score(p.confirmed, {{0.0, kLeadInS + 1.5}, {kStopS, kRestartS + 1.0}});
  EXPECT_GE(r.mot.mota, 0.9);
  EXPECT_LE(r.mot.motp_m, 0.10);
  EXPECT_EQ(r.mot.id_switches, 0);
}

// Three network namespaces ("hosts") of this test process: the tracker's with
// a bridge, and one per node joined to it by a veth pair. Removed (with their
// interfaces) by the destructor, also when the test fails.
class NetnsLab {
 public:
  NetnsLab() {
    removeLeftovers();
    const std::string p = "lf" + std::to_string(getpid());
    hosts_ = {p + "t", p + "a", p + "b"};
    for (const auto& ns : {hosts_.tracker, hosts_.west, hosts_.east}) {
      if (!sh("ip netns add " + ns)) return;
      made_.push_back(ns);
    }
    const std::string& T = hosts_.tracker;
    ok_ = sh("ip -n " + T + " link add br0 type bridge mcast_snooping 0") && sh("ip -n " + T + " link set lo up") &&
          sh("ip -n " + T + " addr add 10.76.0.1/24 dev br0") && sh("ip -n " + T + " link set br0 up") &&
          sh("ip -n " + T + " route add 224.0.0.0/4 dev br0");
    int k = 2;
    for (const auto& ns : {hosts_.west, hosts_.east}) {
      const std::string port = "v" + ns.substr(ns.size() - 1);
      ok_ = ok_ && sh("ip -n " + ns + " link add eth0 type veth peer name " + port + " netns " + T) &&
            sh("ip -n " + T + " link set " + port + " master br0") && sh("ip -n " + T + " link set " + port + " up") &&
            sh("ip -n " + ns + " addr add 10.76.0." + std::to_string(k++) + "/24 dev eth0") &&
            sh("ip -n " + ns + " link set lo up") && sh("ip -n " + ns + " link set eth0 up") &&
            sh("ip -n " + ns + " route add 224.0.0.0/4 dev eth0");
    }
  }
  ~NetnsLab() {
    for (const auto& ns : made_) sh("ip netns del " + ns);
  }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  const Hosts& hosts() const { return hosts_; }

 private:
  // Namespaces of an earlier run of this test whose process is gone (killed
  // by a timeout before its destructors ran): lf<pid>{t,a,b} with a dead pid.
  static void removeLeftovers() {
    std::istringstream list(testing::runCommand("ip netns list", 10).output);
    std::string line;
    while (std::getline(list, line)) {
      const std::string name = line.substr(0, line.find(' '));
      if (name.size() < 4 || name.compare(0, 2, "lf") != 0 || std::string("tab").find(name.back()) == std::string::npos)
        continue;
      const std::string digits = name.substr(2, name.size() - 3);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
      if (kill(static_cast<pid_t>(std::stol(digits)), 0) != 0 && errno == ESRCH)
        testing::runCommand("ip netns del " + name, 10);
    }
  }
  bool sh(const std::string& cmd) {
    const auto r = testing::runCommand(cmd, 20);
    if (r.exit_code != 0 && error_.empty()) error_ = cmd + ": " + r.output;
    return r.exit_code == 0;
  }
  Hosts hosts_;
  std::vector<std::string> made_;
  bool ok_ = false;
  std::string error_;
};

TEST(LiveTracker, NodesAndTrackerOnSeparateHostsJoinedByVeth) {
  if (geteuid() != 0) GTEST_SKIP() << "network namespaces need root";
  if (testing::runCommand("ip netns list", 10).exit_code != 0) GTEST_SKIP() << "`ip netns` is not available";
  const std::string dir = testing::makeTempDir("live_netns");
  const NetnsLab lab;
  ASSERT_TRUE(lab.ok()) << lab.error();
  // ttl=1: multicast leaves each host over its veth (ttl=0 never leaves a host).
  expectLikeOffline(runDistributed(lab.hosts(), udpmUrl(1), 2.0, dir));
  // The scans really crossed the links: each node host sent at least its
  // scans' payload (room_west: 150 scans x 721 beams x 4 bytes).
  for (const auto& ns : {lab.hosts().west, lab.hosts().east}) {
    const auto r = testing::runCommand("ip netns exec " + ns + " cat /sys/class/net/eth0/statistics/tx_bytes", 10);
    EXPECT_GT(std::stoll("0" + r.output), 150 * 540 * 4) << ns;
  }
}

}  // namespace
}  // namespace laflector
