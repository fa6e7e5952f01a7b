// laflector-view --live on a simulated scene (laflector-sim), tracked by
// laflector-tracker (--tracks-lcmlog), and replayed over UDP multicast by the
// real lcm-logplayer: the last frame shows every track of the last TRACKS
// message in its colour where it is (and nothing of it elsewhere), the
// returns of each sensor in that sensor's colour; the window under Xvfb
// freezes on pause while messages keep arriving, and the X screen holds the
// paused frame.
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/scan_t.hpp>
#include <laflector_lcm/sensor_status_t.hpp>
#include <laflector_lcm/zone_counts_t.hpp>
#include <laflector_lcm/tracks_t.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/time.h"
#include "detection/lcm_detection_codec.h"
#include "plot/plot.h"
#include "sensors/lcm_scan_codec.h"
#include "testing/test_util.h"
#include "tracker_app/tracker_pipeline.h"
#include "view/view.h"
#include "view_test_util.h"

namespace laflector::view {
namespace {

struct SentTrack {
  int64_t id = 0;
  double x = 0, y = 0;
};

/// A simulated scene and the TRACKS of the tracker on it, merged into one
/// LCM log in time order (what a live site sends).
struct Scene {
  std::string dir, site_path, play_log;
  site::Site site;
  std::map<int64_t, std::vector<SentTrack>> tracks;  // by utime: confirmed and coasting
  std::vector<std::pair<int, sensors::Scan>> scans;  // (site sensor, scan) in time order
};

struct SceneOptions {
  double lead_in_s = 0.0;     ///< empty room first
  double duration_s = 8.0;
  bool tracks = true;         ///< send the tracker's TRACKS too
  int silent_sensor = -1;     ///< this sensor's scans stop ...
  double silent_after_s = 0;  ///< ... this long after the first scan
  int error_sensor = -1;      ///< STATUS_<this sensor> says ERROR twice a second
  /// DETECTIONS_<this sensor> (10 Hz), one person at `detection` (sensor frame).
  int detections_sensor = -1;
  Eigen::Vector2d detection{0, 0};
  bool zone_counts = false;   ///< ZONE_COUNTS (10 Hz) with kCounts
  bool scans = true;          ///< send the scans (else the scene's span carries only the rest)
};

/// The ZONE_COUNTS the scene sends: 7 people, 5 in "centre", door 3 in 4 out.
analytics::LiveCounts sentCounts() {
  analytics::LiveCounts c;
  c.people_total = 7;
  c.zone_counts = {5};
  c.line_entries = {3};
  c.line_exits = {4};
  return c;
}

Scene makeScene(const std::string& name, const SceneOptions& so = {}) {
  Scene s;
  s.dir = testing::makeTempDir(name);
  const std::string bin = testing::binDir();
  auto r = testing::runCommand(bin + "/laflector-sim --scenario two --duration " + std::to_string(so.duration_s) +
                               " --lead-in " + std::to_string(so.lead_in_s) + " --out " + s.dir + "/sim");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = testing::runCommand(bin + "/laflector-tracker --quiet --site " + s.dir + "/sim/site.yaml --input " + s.dir +
                          "/sim/scans.lcmlog --tracks-csv " + s.dir + "/tracks.csv --tracks-lcmlog " + s.dir + "/tracks.lcmlog");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The viewer's site: the same sensors, without the zone drawn along the
  // walls (its outline would hide which sensor's colour the walls have).
  s.site = site::loadSite(s.dir + "/sim/site.yaml");
  s.site.zones.erase(std::remove_if(s.site.zones.begin(), s.site.zones.end(),
                                    [](const site::Zone& z) { return z.name == "room"; }),
                     s.site.zones.end());
  s.site_path = s.dir + "/site_view.yaml";
  site::saveSite(s.site, s.site_path);
  s.site = site::loadSite(s.site_path);
  struct Event {
    int64_t timestamp;
    std::string channel;
    std::string data;
  };
  std::vector<Event> events;
  std::vector<std::string> logs{s.dir + "/sim/scans.lcmlog"};
  if (so.tracks) logs.push_back(s.dir + "/tracks.lcmlog");
  for (const std::string& log : logs) {
    lcm::LogFile in(log, "r");
    EXPECT_TRUE(in.good()) << log;
    if (!in.good()) continue;
    while (const lcm::LogEvent* ev = in.readNextEvent()) {
      if (ev->channel == "GROUND_TRUTH") continue;
      events.push_back({ev->timestamp, ev->channel, std::string(static_cast<const char*>(ev->data), ev->datalen)});
    }
  }
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.timestamp < b.timestamp; });
  if (so.silent_sensor >= 0 && !events.empty()) {
    const std::string channel = s.site.sensors[static_cast<std::size_t>(so.silent_sensor)].channel;
    const int64_t t_stop = events.front().timestamp + static_cast<int64_t>(so.silent_after_s * 1e6);
    events.erase(std::remove_if(events.begin(), events.end(),
                                [&](const Event& e) { return e.channel == channel && e.timestamp >= t_stop; }),
                 events.end());
  }
  if (so.error_sensor >= 0 && !events.empty()) {
    const auto& cfg = s.site.sensors[static_cast<std::size_t>(so.error_sensor)];
    std::vector<Event> status;
    for (int64_t t = events.front().timestamp; t <= events.back().timestamp; t += 500000) {
      laflector_lcm::sensor_status_t st{};
      st.utime = t;
      st.sensor = cfg.name;
      st.state = laflector_lcm::sensor_status_t::STATE_ERROR;
      st.last_error = "simulated driver error";
      std::string buf(static_cast<std::size_t>(st.getEncodedSize()), '\0');
      st.encode(buf.data(), 0, static_cast<int>(buf.size()));
      status.push_back({t, cfg.statusChannel(), buf});
    }
    events.insert(events.end(), status.begin(), status.end());
  }
  const int64_t t_begin = events.empty() ? 0 : events.front().timestamp;
  const int64_t t_end = events.empty() ? -1 : events.back().timestamp;
  for (int64_t t = t_begin; t <= t_end; t += 100000) {
    if (so.detections_sensor >= 0) {
      detection::SensorDetections d;
      d.sensor = s.site.sensors[static_cast<std::size_t>(so.detections_sensor)].name;
      d.stamp_ns = t * 1000;
      d.seq = t;
      detection::Detection det;
      det.position_m = so.detection;
      det.npoints = 8;
      d.detections.push_back(det);
      auto msg = detection::toLcm(d);
      std::string buf(static_cast<std::size_t>(msg.getEncodedSize()), '\0');
      msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
      events.push_back({t, s.site.sensors[static_cast<std::size_t>(so.detections_sensor)].detectionsChannel(), buf});
    }
    if (so.zone_counts) {
      const auto c = sentCounts();
      laflector_lcm::zone_counts_t msg{};
      msg.utime = t;
      msg.people_total = c.people_total;
      for (const auto& z : s.site.zones) msg.zone.push_back(z.name);
      msg.nzones = static_cast<int32_t>(msg.zone.size());
      msg.count.assign(c.zone_counts.begin(), c.zone_counts.end());
      for (const auto& l : s.site.lines) msg.line.push_back(l.name);
      msg.nlines = static_cast<int32_t>(msg.line.size());
      msg.entries.assign(c.line_entries.begin(), c.line_entries.end());
      msg.exits.assign(c.line_exits.begin(), c.line_exits.end());
      std::string buf(static_cast<std::size_t>(msg.getEncodedSize()), '\0');
      msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
      events.push_back({t, "ZONE_COUNTS", buf});
    }
  }
  if (!so.scans)
    events.erase(std::remove_if(events.begin(), events.end(),
                                [&](const Event& e) { return s.site.findByChannel(e.channel) != nullptr; }),
                 events.end());
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.timestamp < b.timestamp; });
  s.play_log = s.dir + "/play.lcmlog";
  lcm::LogFile out(s.play_log, "w");
  for (auto& e : events) {
    lcm::LogEvent ev{};
    ev.timestamp = e.timestamp;
    ev.channel = e.channel;
    ev.datalen = static_cast<int32_t>(e.data.size());
    ev.data = e.data.data();
    out.writeEvent(&ev);
    if (e.channel == "TRACKS") {
      laflector_lcm::tracks_t m;
      EXPECT_GE(m.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
      auto& v = s.tracks[m.utime];
      for (const auto& t : m.tracks)
        if (t.state == laflector_lcm::track_t::STATE_CONFIRMED || t.state == laflector_lcm::track_t::STATE_OCCLUDED)
          v.push_back({t.id, t.x, t.y});
    } else if (const auto* cfg = s.site.findByChannel(e.channel)) {
      laflector_lcm::scan_t m;
      sensors::Scan scan;
      std::string error;
      EXPECT_GE(m.decode(e.data.data(), 0, static_cast<int>(e.data.size())), 0);
      EXPECT_TRUE(sensors::fromLcm(m, e.channel, scan, error)) << error;
      s.scans.emplace_back(static_cast<int>(cfg - s.site.sensors.data()), scan);
    }
  }
  return s;
}

std::string udpmUrl() {
  return "udpm://239.255.76.67:" + std::to_string(7000 + getpid() % 2000) + "?ttl=0&recv_buf_size=4194304";
}

struct Row {
  double t;
  int64_t id;
  double x, y;
};
std::vector<Row> readRows(const std::string& path) {
  std::vector<Row> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    Row r{};
    long long id = 0;
    if (std::sscanf(line.c_str(), "%lf,%lld,%lf,%lf", &r.t, &id, &r.x, &r.y) == 4) {
      r.id = id;
      rows.push_back(r);
    }
  }
  return rows;
}

/// Rows of a --save-tracks CSV as tracks by utime (like Scene::tracks).
std::map<int64_t, std::vector<SentTrack>> byUtime(const std::vector<Row>& rows) {
  std::map<int64_t, std::vector<SentTrack>> out;
  for (const auto& row : rows) out[std::llround(row.t * 1e6)].push_back({row.id, row.x, row.y});
  return out;
}

/// The sent TRACKS message of stamp t [s] (printed with 6 decimals).
const std::vector<SentTrack>* sentAt(const Scene& s, double t_s) {
  const auto it = s.tracks.lower_bound(static_cast<int64_t>(std::llround(t_s * 1e6)) - 1);
  if (it == s.tracks.end() || std::abs(static_cast<double>(it->first) * 1e-6 - t_s) > 2e-6) return nullptr;
  return &it->second;
}

const std::vector<double> kBounds{-1, -1, 9, 7};
std::string boundsFlag() { return " --bounds -1 -1 9 7"; }
plot::Bounds bounds() { return plot::Bounds{kBounds[0], kBounds[2], kBounds[1], kBounds[3], true}; }

/// Shell lines waiting (up to 30 s) until the view in the background says it
/// listens, then half a second more: the stream starts at a known time of
/// the view's run however long its start took.
std::string waitListening(const Scene& s) {
  return "for i in $(seq 300); do grep -q 'listening on' " + s.dir + "/view.out && break; sleep 0.1; done\nsleep 0.5\n";
}

/// Runs `laflector-view --live FLAGS` (on the scene's site, a unique udpm
/// URL, the fixed bounds, --snapshot last.png --save-tracks recv.csv) while
/// lcm-logplayer plays the scene from 0.5 s after it listens; returns the view's output.
std::string runLive(const Scene& s, const std::string& flags, int* exit_code) {
  const std::string url = udpmUrl();
  std::ofstream(s.dir + "/run.sh") << testing::binDir() << "/laflector-view --site " << s.site_path
                                   << " --live --lcm-url '" << url << "'" << boundsFlag() << " --snapshot " << s.dir
                                   << "/last.png --save-tracks " << s.dir << "/recv.csv " << flags << " > " << s.dir
                                   << "/view.out 2>&1 &\n" << waitListening(s) << "lcm-logplayer -l '" << url
                                   << "' " << s.play_log << " > /dev/null\nwait %1\n";
  const auto r = testing::runCommand("bash " + s.dir + "/run.sh", 60);
  *exit_code = r.exit_code;
  return r.output + testing::readFile(s.dir + "/view.out");
}

/// Every track position within `window_s` of t_s: where people may be drawn
/// in a frame of about that time (the frame's scans may be a little newer
/// than its tracks).
std::vector<Eigen::Vector2d> peopleAround(const std::map<int64_t, std::vector<SentTrack>>& history, double t_s,
                                          double window_s = 0.5) {
  std::vector<Eigen::Vector2d> out;
  for (auto it = history.lower_bound(static_cast<int64_t>((t_s - window_s) * 1e6));
       it != history.end() && it->first <= static_cast<int64_t>((t_s + window_s) * 1e6); ++it)
    for (const auto& a : it->second) out.emplace_back(a.x, a.y);
  return out;
}

/// The frame of nothing but the site (what colours the site drawing has).
cv::Mat emptyFrame(Renderer& ren) { return ren.draw(Frame{}); }

/// Checks that every track of `tracks` is a disc of its colour at its pixel
/// (+ `offset`, the window's place on a screen), and that a metre beside it
/// the frame holds no more of that colour than the empty background does.
int checkTracks(const cv::Mat& img, cv::Point offset, const std::vector<SentTrack>& tracks, Renderer& r,
                const cv::Mat& empty, const std::map<int64_t, std::vector<SentTrack>>& history, double t_s) {
  int checked = 0;
  for (const auto& a : tracks) {
    const Eigen::Vector2d p(a.x, a.y);
    const cv::Scalar c = plot::trackColor(a.id);
    EXPECT_GT(colorNear(img, r.toPixel(p) + offset, c, 4, 30), 30) << "track " << a.id << " at " << a.x << "," << a.y;
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
                                    Eigen::Vector2d(0, -1)}) {
      const Eigen::Vector2d q = p + d;
      // Skip places another disc or this track's trail (last 5 s) may cover.
      bool covered = false;
      for (const auto& b : tracks) covered |= b.id != a.id && (Eigen::Vector2d(b.x, b.y) - q).norm() < 0.8;
      for (auto it = history.lower_bound(static_cast<int64_t>((t_s - 5.5) * 1e6));
           it != history.end() && it->first <= static_cast<int64_t>(t_s * 1e6 + 1); ++it)
        for (const auto& b : it->second) covered |= b.id == a.id && (Eigen::Vector2d(b.x, b.y) - q).norm() < 0.6;
      if (covered) continue;
      EXPECT_LE(colorNear(img, r.toPixel(q) + offset, c, 4, 30), colorNear(empty, r.toPixel(q), c, 4, 30))
          << "colour of track " << a.id << " a metre beside it";
    }
    ++checked;
  }
  return checked;
}

struct ColourCount {
  int n = 0, own = 0;         ///< returns checked; with the expected colour
  int n_alone = 0, other = 0; ///< returns far from the other sensor's; with its colour
};

/// Colours at the returns of sensor k's newest scan at t_s (of two sensors):
/// `expect` where no person is and no later-drawn sensor's return lies on
/// top, the other sensor's colour where that one has no return near. Where
/// the site's drawing already holds a colour (a zone outline on a wall) the
/// colour tells nothing and the return is not counted.
ColourCount sensorColours(const Scene& s, const cv::Mat& img, const cv::Mat& empty, Renderer& ren, std::size_t k,
                          double t_s, const cv::Scalar& expect, const std::vector<Eigen::Vector2d>& people) {
  const auto poses = site::sensorPoses(s.site);
  std::vector<const sensors::Scan*> newest(s.site.sensors.size(), nullptr);
  for (const auto& [i, scan] : s.scans)
    if (nsToSeconds(scan.stamp_ns) <= t_s + 0.05) newest[static_cast<std::size_t>(i)] = &scan;
  const auto returns = [&](std::size_t i) {
    std::vector<Eigen::Vector2d> out;
    if (!newest[i]) return out;
    for (std::size_t b = 0; b < newest[i]->size(); ++b)
      if (newest[i]->isReturn(b)) out.push_back(poses[i] * newest[i]->point(b));
    return out;
  };
  const auto near = [](const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& q, double d) {
    for (const auto& p : pts)
      if ((p - q).norm() < d) return true;
    return false;
  };
  const std::size_t j = 1 - k;
  const auto mine = returns(k);
  // The other sensor's returns of every scan around t_s (the frame may show
  // one a little older or newer than the newest by the stamps).
  std::vector<Eigen::Vector2d> theirs;
  for (const auto& [i, scan] : s.scans) {
    const double t = nsToSeconds(scan.stamp_ns);
    if (static_cast<std::size_t>(i) != j || t < t_s - 1.0 || t > t_s + 0.3) continue;
    for (std::size_t b = 0; b < scan.size(); ++b)
      if (scan.isReturn(b)) theirs.push_back(poses[j] * scan.point(b));
  }
  const cv::Scalar cj = Renderer::sensorColor(static_cast<int>(j));
  ColourCount c;
  for (const auto& q : mine) {
    if (q.x() < kBounds[0] + 0.5 || q.x() > kBounds[2] - 0.5 || q.y() < kBounds[1] + 0.5 || q.y() > kBounds[3] - 0.5)
      continue;
    if (near(people, q, 0.8)) continue;
    const cv::Point px = ren.toPixel(q);
    if ((j < k || !near(theirs, q, 0.06)) && colorNear(empty, px, expect, 2, 45) == 0) {  // drawn in site order
      ++c.n;
      c.own += colorNear(img, px, expect, 2, 45) > 0;
    }
    if (!near(theirs, q, 0.08) && colorNear(empty, px, cj, 2, 45) == 0) {
      ++c.n_alone;
      const bool found = colorNear(img, px, cj, 2, 45) > 0;
      c.other += found;
      if (found && c.other <= 5) std::printf("  sensor %zu return at (%.2f, %.2f) px (%d, %d) has the colour of %zu\n", k,
                                             q.x(), q.y(), px.x, px.y, j);
    }
  }
  return c;
}

TEST(LiveViewTest, LastFrameShowsTheTracksAndEachSensorsPointsWhereTheyAre) {
  const Scene s = makeScene("live_view");
  ASSERT_GT(s.tracks.size(), 100u);
  ASSERT_GT(s.scans.size(), 150u);
  ASSERT_EQ(s.site.sensors.size(), 2u);
  // The view listens 6 s; the player starts 0.5 s in and plays 8 s: the last
  // frame is drawn while data still flow.
  int rc = -1;
  const std::string out = runLive(s, "--live-tracker never --duration 6 --render " + s.dir + "/live.avi", &rc);
  ASSERT_EQ(rc, 0) << out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"((\d+) frames, (\d+) scans, (\d+) TRACKS, (\d+) messages \(TRACKS\))")))
      << out;
  const int frames = std::stoi(m[1]), tracks_msgs = std::stoi(m[3]);

  // What the view received is what was sent, value for value, and nearly all of it.
  const auto rows = readRows(s.dir + "/recv.csv");
  ASSERT_GT(rows.size(), 50u) << out;
  const double t_first = rows.front().t, t_last = rows.back().t;
  std::map<double, int> recv_msgs;
  for (const auto& row : rows) {
    ++recv_msgs[row.t];
    const auto* sent = sentAt(s, row.t);
    ASSERT_NE(sent, nullptr) << "received t " << row.t << " was never sent";
    bool same = false;
    for (const auto& a : *sent) same |= a.id == row.id && std::abs(a.x - row.x) < 6e-5 && std::abs(a.y - row.y) < 6e-5;
    EXPECT_TRUE(same) << "track " << row.id << " at t " << row.t;
  }
  int sent_between = 0, sent_nonempty = 0;
  for (const auto& [utime, v] : s.tracks) {
    const double t = static_cast<double>(utime) * 1e-6;
    if (t < t_first - 1e-6 || t > t_last + 1e-6) continue;
    ++sent_between;
    sent_nonempty += v.empty() ? 0 : 1;
  }
  EXPECT_GE(tracks_msgs, 0.9 * sent_between) << "TRACKS lost";
  EXPECT_GE(static_cast<double>(recv_msgs.size()), 0.9 * sent_nonempty);
  EXPECT_GT(t_last - t_first, 3.5) << "the view listened for ~5 s of the stream";

  // The video holds every frame drawn.
  cv::VideoCapture cap(s.dir + "/live.avi");
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), frames);
  EXPECT_GE(frames, 30);

  // The last frame: tracks of the last TRACKS message where they are.
  const cv::Mat last = cv::imread(s.dir + "/last.png");
  ASSERT_EQ(last.cols, 1280);
  ASSERT_EQ(last.rows, 720);
  ViewOptions o;
  o.progress = false;
  Renderer ren(s.site, bounds(), o);
  const cv::Mat empty = emptyFrame(ren);
  const auto* shown = sentAt(s, t_last);
  ASSERT_NE(shown, nullptr);
  ASSERT_GE(shown->size(), 1u);
  EXPECT_EQ(checkTracks(last, {0, 0}, *shown, ren, empty, s.tracks, t_last), static_cast<int>(shown->size()));

  // Returns of each sensor in that sensor's colour.
  const auto people = peopleAround(s.tracks, t_last);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto c = sensorColours(s, last, empty, ren, k, t_last, Renderer::sensorColor(static_cast<int>(k)), people);
    const std::string name = s.site.sensors[k].name;
    std::printf("%s: own colour at %d of %d returns, other colour at %d of %d\n", name.c_str(), c.own, c.n, c.other,
                c.n_alone);
    ASSERT_GT(c.n, 15) << name;
    EXPECT_GT(c.own, 0.8 * c.n) << name << ": " << c.own << " of " << c.n;
    ASSERT_GT(c.n_alone, 10) << name;
    EXPECT_LT(c.other, 0.1 * c.n_alone) << name << ": " << c.other << " of " << c.n_alone;
  }
}

TEST(LiveViewTest, WindowUnderXvfbFreezesOnPauseWhileMessagesArrive) {
  if (testing::runCommand("command -v xvfb-run && command -v xwd && command -v xdotool").exit_code != 0)
    GTEST_SKIP() << "xvfb-run, xwd (x11-apps) or xdotool missing";
  const Scene s = makeScene("live_window");
  const std::string url = udpmUrl();
  // The live window (the viewer tracks nothing itself: TRACKS arrive); 3 s
  // into the stream space pauses, 1.5 s later the X screen is dumped, 1 s
  // later space resumes. The video records what the window shows.
  std::ofstream(s.dir + "/run.sh") << testing::binDir() << "/laflector-view --site " << s.site_path
                                   << " --live --lcm-url '" << url << "' --window --duration 8" << boundsFlag()
                                   << " --render " << s.dir << "/w.avi > " << s.dir << "/view.out 2>&1 &\n"
                                   << waitListening(s) << "lcm-logplayer -l '" << url << "' " << s.play_log
                                   << " > /dev/null &\n"
                                   << "sleep 3\nxdotool mousemove 640 360 key space\nsleep 1.5\n"
                                   << "xwd -root -silent > " << s.dir << "/screen.xwd\nsleep 1\nxdotool key space\n"
                                   << "wait\n";
  const auto r = testing::runCommand("xvfb-run -a -s '-screen 0 1920x1080x24' bash " + s.dir + "/run.sh", 90);
  const std::string out = testing::readFile(s.dir + "/view.out");
  ASSERT_EQ(r.exit_code, 0) << r.output << out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(paused at frame (\d+) after (\d+) messages \(tracks of t=([0-9.]+)\))")))
      << out;
  const int paused_at = std::stoi(m[1]);
  const int64_t msgs_paused = std::stoll(m[2]);
  const double t_paused = std::stod(m[3]);
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(resumed at frame (\d+) after (\d+) messages)"))) << out;
  const int resumed_at = std::stoi(m[1]);
  const int64_t msgs_resumed = std::stoll(m[2]);
  // Data kept coming while paused (2.5 s of ~40 messages/s).
  EXPECT_GT(msgs_resumed - msgs_paused, 50) << out;
  ASSERT_GT(resumed_at - paused_at, 10) << out;

  // The frames shown while paused are one and the same; after resuming the
  // display moves on.
  cv::VideoCapture cap(s.dir + "/w.avi");
  ASSERT_TRUE(cap.isOpened());
  std::vector<cv::Mat> frames;
  for (cv::Mat f; cap.read(f);) frames.push_back(f.clone());
  ASSERT_GT(static_cast<int>(frames.size()), resumed_at + 3);
  const cv::Mat& frozen = frames[static_cast<std::size_t>(paused_at)];  // first frame drawn after the key
  for (int k = paused_at; k < resumed_at; ++k) {
    cv::Mat diff;
    cv::absdiff(frames[static_cast<std::size_t>(k)], frozen, diff);
    ASSERT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "frame " << k << " changed while paused";
  }
  cv::Mat diff;
  cv::absdiff(frames[static_cast<std::size_t>(resumed_at + 2)], frozen, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 1000) << "the display did not resume";

  // The X screen, dumped while paused, holds the paused frame, with each
  // track of the shown TRACKS message in its colour where it is.
  const cv::Mat screen = readXwd(s.dir + "/screen.xwd");
  ASSERT_FALSE(screen.empty()) << "no X screenshot";
  const cv::Rect win = windowOnScreen(screen);
  ASSERT_EQ(win.width, 1280) << "window size";
  ASSERT_EQ(win.height, 720) << "window size";
  cv::absdiff(screen(win), frozen, diff);
  const cv::Scalar mean = cv::mean(diff);
  EXPECT_LT(mean[0] + mean[1] + mean[2], 6.0) << "the window does not show the paused frame (MJPG-decoded)";
  ViewOptions o;
  Renderer ren(s.site, bounds(), o);
  const cv::Mat empty = emptyFrame(ren);
  const auto* shown = sentAt(s, t_paused);
  ASSERT_NE(shown, nullptr) << t_paused;
  ASSERT_GE(shown->size(), 1u);
  EXPECT_EQ(checkTracks(screen, win.tl(), *shown, ren, empty, s.tracks, t_paused), static_cast<int>(shown->size()));
  EXPECT_NE(out.find("(TRACKS)"), std::string::npos) << out;
}

TEST(LiveViewTest, WithoutTracksTheViewerTracksTheScansAndGreysASilentSensor) {
  // Scans only (no tracker running); room_east goes silent 5 s in.
  SceneOptions so;
  so.lead_in_s = 2.0;  // the viewer's tracker learns the empty room first
  so.duration_s = 10.0;
  so.tracks = false;
  so.silent_sensor = 1;
  so.silent_after_s = 5.0;
  const Scene s = makeScene("live_auto", so);
  // The view listens 8.5 s from 0.5 s before the stream: its last frame is
  // 3 s after room_east's last scan (STALE after 1 s).
  int rc = -1;
  const std::string out = runLive(s, "--duration 8.5", &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find(" 0 TRACKS, "), std::string::npos) << out;
  EXPECT_NE(out.find("(viewer's tracker)"), std::string::npos) << out;
  // Its tracker learnt the room from the first 2 s of scans (--live-warmup)
  // and the panel said so: 10 frames/s for ~2 s.
  std::smatch warm;
  ASSERT_TRUE(std::regex_search(out, warm, std::regex(R"((\d+) frames while the viewer's tracker warmed up)"))) << out;
  EXPECT_GE(std::stoi(warm[1]), 10) << out;
  EXPECT_LE(std::stoi(warm[1]), 30) << out;

  // The viewer's tracks follow the simulated people (ground truth).
  const auto rows = readRows(s.dir + "/recv.csv");
  ASSERT_GT(rows.size(), 20u) << out;
  const double t_last = rows.back().t;
  const auto drawn = byUtime(rows);
  const auto& shown = drawn.rbegin()->second;
  std::ifstream gt(s.dir + "/sim/gt_tracks.csv");
  std::string line;
  std::getline(gt, line);
  std::vector<Eigen::Vector2d> truth;  // people at the ground-truth frame nearest t_last
  double best_dt = 1e9;
  while (std::getline(gt, line)) {
    double t = 0, x = 0, y = 0;
    long long id = 0;
    if (std::sscanf(line.c_str(), "%lf,%lld,%lf,%lf", &t, &id, &x, &y) != 4) continue;
    const double dt = std::abs(t - t_last);
    if (dt < best_dt - 1e-6) {
      best_dt = dt;
      truth.clear();
    }
    if (std::abs(dt - best_dt) < 1e-6) truth.emplace_back(x, y);
  }
  ASSERT_LT(best_dt, 0.06);
  ASSERT_GE(shown.size(), 1u);
  for (const auto& a : shown) {
    double d = 1e9;
    for (const auto& p : truth) d = std::min(d, (p - Eigen::Vector2d(a.x, a.y)).norm());
    EXPECT_LT(d, 0.5) << "track " << a.id << " is no simulated person";
  }

  // Drawn where they are; room_west's returns in its colour, the silent
  // room_east's last returns grey.
  const cv::Mat last = cv::imread(s.dir + "/last.png");
  ASSERT_FALSE(last.empty());
  ViewOptions o;
  Renderer ren(s.site, bounds(), o);
  const cv::Mat empty = emptyFrame(ren);
  EXPECT_EQ(checkTracks(last, {0, 0}, shown, ren, empty, drawn, t_last), static_cast<int>(shown.size()));
  auto people = peopleAround(drawn, t_last);
  for (const auto& p : truth) people.push_back(p);
  const auto west = sensorColours(s, last, empty, ren, 0, t_last, Renderer::sensorColor(0), people);
  const auto east = sensorColours(s, last, empty, ren, 1, t_last, Renderer::staleColor(), people);
  std::printf("west: own colour at %d of %d; east: grey at %d of %d, west's colour at %d of %d\n", west.own, west.n,
              east.own, east.n, east.other, east.n_alone);
  ASSERT_GT(west.n, 15);
  EXPECT_GT(west.own, 0.8 * west.n);
  ASSERT_GT(east.n, 40);
  EXPECT_GT(east.own, 0.8 * east.n) << "room_east is not grey";
  const auto east_colour = sensorColours(s, last, empty, ren, 1, t_last, Renderer::sensorColor(1), people);
  EXPECT_LT(east_colour.own, 0.05 * east_colour.n) << "room_east still in its colour";
}

TEST(LiveViewTest, ASensorWhoseStatusSaysErrorIsDrawnGrey) {
  // Scans of both sensors and TRACKS keep coming; STATUS_room_east says ERROR.
  SceneOptions so;
  so.error_sensor = 1;
  const Scene s = makeScene("live_status", so);
  int rc = -1;
  const std::string out = runLive(s, "--live-tracker never --duration 5", &rc);
  ASSERT_EQ(rc, 0) << out;
  const auto rows = readRows(s.dir + "/recv.csv");
  ASSERT_GT(rows.size(), 20u) << out;
  const double t_last = rows.back().t;
  const auto* shown = sentAt(s, t_last);
  ASSERT_NE(shown, nullptr);
  const cv::Mat last = cv::imread(s.dir + "/last.png");
  ASSERT_FALSE(last.empty());
  ViewOptions o;
  Renderer ren(s.site, bounds(), o);
  const cv::Mat empty = emptyFrame(ren);
  EXPECT_EQ(checkTracks(last, {0, 0}, *shown, ren, empty, s.tracks, t_last), static_cast<int>(shown->size()));
  const auto people = peopleAround(s.tracks, t_last);
  const auto west = sensorColours(s, last, empty, ren, 0, t_last, Renderer::sensorColor(0), people);
  const auto east = sensorColours(s, last, empty, ren, 1, t_last, Renderer::staleColor(), people);
  std::printf("west: own colour at %d of %d; east (ERROR): grey at %d of %d\n", west.own, west.n, east.own, east.n);
  ASSERT_GT(west.n, 15);
  EXPECT_GT(west.own, 0.8 * west.n);
  ASSERT_GT(east.n, 40);
  EXPECT_GT(east.own, 0.8 * east.n) << "room_east (ERROR) is not grey";
}

TEST(LiveViewTest, DetectionsAndZoneCountsFromLcmAreDrawn) {
  // room_east sends no scans, only DETECTIONS_ (one person 3 m ahead, 0.5 m
  // left); ZONE_COUNTS says 7 people, 5 in "centre", door in 3 out 4.
  SceneOptions so;
  so.silent_sensor = 1;
  so.silent_after_s = 0.0;
  so.detections_sensor = 1;
  so.detection = Eigen::Vector2d(3.0, 0.5);
  so.zone_counts = true;
  const Scene s = makeScene("live_detections", so);
  ASSERT_EQ(s.site.zones.size(), 1u);
  ASSERT_EQ(s.site.lines.size(), 1u);
  int rc = -1;
  const std::string out = runLive(s, "--live-tracker never --duration 5", &rc);
  ASSERT_EQ(rc, 0) << out;
  const cv::Mat last = cv::imread(s.dir + "/last.png");
  ASSERT_FALSE(last.empty()) << out;
  ViewOptions o;
  Renderer ren(s.site, bounds(), o);
  const cv::Mat empty = emptyFrame(ren);
  // The detection, in the site frame, as a moving point (yellow).
  const Eigen::Vector2d p = site::sensorPoses(s.site)[1] * so.detection;
  const cv::Scalar yellow(0, 220, 255);
  EXPECT_GT(colorNear(last, ren.toPixel(p), yellow, 3, 40), 3) << "no moving point at the detection";
  EXPECT_EQ(colorNear(empty, ren.toPixel(p), yellow, 3, 40), 0);
  // The counts block of the panel is the one drawn from the sent counts,
  // pixel for pixel, and not the one of other counts.
  Frame f;
  f.status_lines = {"scans", "counts: ZONE_COUNTS"};
  f.counts = sentCounts();
  const cv::Rect block(960, 100, 320, 105);
  cv::Mat diff;
  cv::absdiff(last(block), ren.draw(f)(block), diff);
  EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "the panel does not show the ZONE_COUNTS";
  f.counts.people_total = 2;
  cv::absdiff(last(block), ren.draw(f)(block), diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 20);
}

TEST(LiveViewTest, NodesSendingOnlyDetectionsAreTrackedByTheViewerInAutoMode) {
  // No scans, no TRACKS: room_east's node sends only DETECTIONS_ (one person
  // standing 3 m ahead, 0.5 m left). --live-tracker auto hands over to the
  // viewer's tracker, which tracks the detections.
  SceneOptions so;
  so.tracks = false;
  so.scans = false;
  so.detections_sensor = 1;
  so.detection = Eigen::Vector2d(3.0, 0.5);
  const Scene s = makeScene("live_detections_only", so);
  ASSERT_TRUE(s.scans.empty());
  int rc = -1;
  const std::string out = runLive(s, "--duration 6", &rc);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("(viewer's tracker)"), std::string::npos) << out;
  // The viewer's track stands on the detection, and is drawn there.
  const Eigen::Vector2d p = tracker_app::sensorPoses(s.site)[1] * so.detection;
  const auto rows = readRows(s.dir + "/recv.csv");
  ASSERT_GT(rows.size(), 10u) << out;
  const double t_last = rows.back().t;
  const auto drawn = byUtime(rows);
  const auto& shown = drawn.rbegin()->second;
  ASSERT_EQ(shown.size(), 1u);
  EXPECT_LT((Eigen::Vector2d(shown[0].x, shown[0].y) - p).norm(), 0.1);
  const cv::Mat last = cv::imread(s.dir + "/last.png");
  ASSERT_FALSE(last.empty()) << out;
  ViewOptions o;
  Renderer ren(s.site, bounds(), o);
  EXPECT_EQ(checkTracks(last, {0, 0}, shown, ren, emptyFrame(ren), drawn, t_last), 1);
}

TEST(LiveViewTest, ThePlatformAndItsPathAreDrawnAndItsSensorsPointsRideOnIt) {
  // A site on a platform (live: PLATFORM_POSE): its sensor's pose is a mount
  // on it; the frame holds the platform's pose and path.
  site::Site site;
  site.platform = site::PlatformConfig();
  site::SensorConfig sc;
  sc.name = "front";
  sc.pose = geometry::Pose2(0.3, 0.0, 0.0);
  site.sensors.push_back(sc);
  ViewOptions o;
  Renderer ren(site, bounds(), o);
  sensors::Scan scan;
  scan.angle_min_rad = -0.01f;
  scan.angle_increment_rad = 0.01f;
  scan.range_min_m = 0.05f;
  scan.range_max_m = 10.0f;
  scan.ranges_m.assign(3, 1.5f);  // 1.5 m straight ahead of the sensor
  Frame f;
  f.scans.push_back({0, &scan, false});
  f.platform = geometry::Pose2(5.0, 3.0, 3.14159265358979 / 2);  // facing +y
  f.platform_path = {{1.0, 1.0}, {3.0, 1.0}, {5.0, 1.0}, {5.0, 3.0}};
  const cv::Mat img = ren.draw(f);
  const cv::Mat empty = emptyFrame(ren);
  const cv::Scalar blue(150, 60, 20);
  EXPECT_GT(colorNear(img, ren.toPixel({5.0, 3.0}), blue, 3, 30), 10) << "no platform";
  EXPECT_EQ(colorNear(empty, ren.toPixel({5.0, 3.0}), blue, 3, 30), 0);
  EXPECT_GT(colorNear(img, ren.toPixel({2.0, 1.0}), blue, 2, 30), 2) << "no path";
  EXPECT_GT(colorNear(img, ren.toPixel({5.0, 2.0}), blue, 2, 30), 2) << "no path";
  // The returns at platform * mount * (1.5, 0) = (5, 4.8), not at mount * (1.5, 0).
  const cv::Scalar c = Renderer::sensorColor(0);
  EXPECT_GT(colorNear(img, ren.toPixel({5.0, 4.8}), c, 3, 40), 0) << "the points are not on the platform";
  EXPECT_EQ(colorNear(img, ren.toPixel({1.8, 0.0}), c, 3, 40), colorNear(empty, ren.toPixel({1.8, 0.0}), c, 3, 40));
}

TEST(LiveViewTest, BadUrlAndFlagsAreOneLineErrors) {
  const std::string dir = testing::makeTempDir("live_errors");
  std::ofstream(dir + "/site.yaml") << "sensors:\n  - name: a\n    pose: {x: 0, y: 0, yaw_deg: 0}\n";
  const std::string app = testing::binDir() + "/laflector-view --site " + dir + "/site.yaml --snapshot " + dir + "/x.png ";
  const std::pair<std::string, std::string> cases[] = {
      {"--live --lcm-url bogus://x", "cannot open LCM URL 'bogus://x'"},
      {"--live --live-tracker maybe", "--live-tracker must be auto, always or never"},
      {"--live --input x.bag", "either --input"},
      {"--live --bounds 1 1 0 0", "--bounds needs"},
  };
  for (const auto& [flags, message] : cases) {
    const auto r = testing::runCommand(app + flags, 30);
    EXPECT_EQ(r.exit_code, 1) << flags;
    EXPECT_NE(r.output.find("laflector-view: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << flags << ": " << r.output;
  }
  EXPECT_FALSE(std::ifstream(dir + "/x.png").good());
}

TEST(LogViewTest, WindowSeeksWithTheArrowKey) {
  if (testing::runCommand("command -v xvfb-run && command -v xwd && command -v xdotool").exit_code != 0)
    GTEST_SKIP() << "xvfb-run, xwd (x11-apps) or xdotool missing";
  const Scene s = makeScene("log_window");
  const std::string rec_path = s.dir + "/sim/scans.lcmlog";
  // Log mode, time nearly frozen at 1 s (--speed 0.0001); the right arrow
  // seeks 5 s: the window then shows the frame of 6 s.
  std::ofstream(s.dir + "/run.sh") << testing::binDir() << "/laflector-view --site " << s.site_path << " --input "
                                   << rec_path << " --window --start 1 --speed 0.0001 --exit-after-frames 60 > "
                                   << s.dir << "/view.out 2>&1 &\n"
                                   << "timeout 60 xdotool search --sync --name laflector-view > /dev/null\nsleep 1\n"
                                   << "xdotool mousemove 640 360 key Right\n"
                                   << "sleep 1.5\nxwd -root -silent > " << s.dir << "/screen.xwd\nwait\n";
  const auto r = testing::runCommand("xvfb-run -a -s '-screen 0 1920x1080x24' bash " + s.dir + "/run.sh", 90);
  ASSERT_EQ(r.exit_code, 0) << r.output << testing::readFile(s.dir + "/view.out");
  const cv::Mat screen = readXwd(s.dir + "/screen.xwd");
  ASSERT_FALSE(screen.empty()) << "no X screenshot";
  const cv::Rect win = windowOnScreen(screen);
  ASSERT_EQ(win.size(), cv::Size(1280, 720));
  ViewOptions o;
  o.progress = false;
  const Recording rec = loadRecording(s.site, rec_path, nullptr, o);
  Renderer ren(s.site, rec, o);
  // Above the key line at the bottom, the screen is the frame of 6 s, not of 1 s.
  const cv::Rect top(0, 0, 1280, 680);
  const auto meanDiff = [&](double t) {
    cv::Mat diff;
    cv::absdiff(screen(win)(top), ren.render(rec.t_begin_s + t)(top), diff);
    const cv::Scalar m = cv::mean(diff);
    return m[0] + m[1] + m[2];
  };
  const double at6 = meanDiff(6.0), at1 = meanDiff(1.0);
  std::printf("mean difference to the frame of 6 s: %.3f, of 1 s: %.3f\n", at6, at1);
  EXPECT_LT(at6, 1.0);
  EXPECT_GT(at1, 3 * at6 + 0.5);
  int checked = 0;
  for (const auto& a : tracksAt(rec.tracks, rec.t_begin_s + 6.0, o)) {
    EXPECT_GT(colorNear(screen, ren.toPixel(a.p) + win.tl(), plot::trackColor(a.id), 4, 30), 30) << "track " << a.id;
    ++checked;
  }
  EXPECT_GE(checked, 1);
}

}  // namespace
}  // namespace laflector::view
