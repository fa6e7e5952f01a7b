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
#include <laflector_lcm/tracks_t.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/time.h"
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

Scene makeScene(const std::string& name) {
  Scene s;
  s.dir = testing::makeTempDir(name);
  const std::string bin = testing::binDir();
  auto r = testing::runCommand(bin + "/laflector-sim --scenario two --duration 8 --out " + s.dir + "/sim");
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
  for (const std::string log : {s.dir + "/sim/scans.lcmlog", s.dir + "/tracks.lcmlog"}) {
    lcm::LogFile in(log, "r");
    EXPECT_TRUE(in.good()) << log;
    if (!in.good()) continue;
    while (const lcm::LogEvent* ev = in.readNextEvent()) {
      if (ev->channel == "GROUND_TRUTH") continue;
      events.push_back({ev->timestamp, ev->channel, std::string(static_cast<const char*>(ev->data), ev->datalen)});
    }
  }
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
        if (t.state == laflector_lcm::track_t::STATE_CONFIRMED || t.state == laflector_lcm::track_t::STATE_COASTING)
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

/// The sent TRACKS message of stamp t [s] (printed with 6 decimals).
const std::vector<SentTrack>* sentAt(const Scene& s, double t_s) {
  const auto it = s.tracks.lower_bound(static_cast<int64_t>(std::llround(t_s * 1e6)) - 1);
  if (it == s.tracks.end() || std::abs(static_cast<double>(it->first) * 1e-6 - t_s) > 2e-6) return nullptr;
  return &it->second;
}

const std::vector<double> kBounds{-1, -1, 9, 7};
std::string boundsFlag() { return " --bounds -1 -1 9 7"; }
plot::Bounds bounds() { return plot::Bounds{kBounds[0], kBounds[2], kBounds[1], kBounds[3], true}; }

/// Checks that every track of `tracks` is a disc of its colour at its pixel
/// (+ `offset`, the window's place on a screen), and that a metre beside it
/// the frame holds no more of that colour than the empty background does.
int checkTracks(const cv::Mat& img, cv::Point offset, const std::vector<SentTrack>& tracks, Renderer& r,
                const cv::Mat& empty, const Scene& s, double t_s) {
  int checked = 0;
  for (const auto& a : tracks) {
    const Eigen::Vector2d p(a.x, a.y);
    const cv::Scalar c = plot::trackColor(a.id);
    EXPECT_GT(colorNear(img, r.toPixel(p) + offset, c, 4, 30), 30) << "track " << a.id << " at " << a.x << "," << a.y;
    for (const Eigen::Vector2d d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(-1, 0), Eigen::Vector2d(0, 1),
                                    Eigen::Vector2d(0, -1)}) {
      const Eigen::Vector2d q = p + d;
      // Skip places another disc or this track's trail (last 5 s) may cover.
      bool covered = false;
      for (const auto& b : tracks) covered |= b.id != a.id && (Eigen::Vector2d(b.x, b.y) - q).norm() < 0.8;
      for (auto it = s.tracks.lower_bound(static_cast<int64_t>((t_s - 5.5) * 1e6));
           it != s.tracks.end() && it->first <= static_cast<int64_t>(t_s * 1e6 + 1); ++it)
        for (const auto& b : it->second) covered |= b.id == a.id && (Eigen::Vector2d(b.x, b.y) - q).norm() < 0.6;
      if (covered) continue;
      EXPECT_LE(colorNear(img, r.toPixel(q) + offset, c, 4, 30), colorNear(empty, r.toPixel(q), c, 4, 30))
          << "colour of track " << a.id << " a metre beside it";
    }
    ++checked;
  }
  return checked;
}

TEST(LiveViewTest, LastFrameShowsTheTracksAndEachSensorsPointsWhereTheyAre) {
  const Scene s = makeScene("live_view");
  ASSERT_GT(s.tracks.size(), 100u);
  ASSERT_GT(s.scans.size(), 150u);
  ASSERT_EQ(s.site.sensors.size(), 2u);
  const std::string url = udpmUrl();
  // The view listens 6 s; the player starts 1 s in and plays 8 s: the last
  // frame is drawn while data still flow.
  std::ofstream(s.dir + "/run.sh") << testing::binDir() << "/laflector-view --site " << s.site_path
                                   << " --live --lcm-url '" << url << "' --live-tracker never --duration 6"
                                   << boundsFlag() << " --render " << s.dir << "/live.avi --snapshot " << s.dir
                                   << "/last.png --save-tracks " << s.dir << "/recv.csv > " << s.dir
                                   << "/view.out 2>&1 &\nsleep 1\nlcm-logplayer -l '" << url << "' " << s.play_log
                                   << " > /dev/null\nwait %1\n";
  const auto r = testing::runCommand("bash " + s.dir + "/run.sh", 60);
  const std::string out = testing::readFile(s.dir + "/view.out");
  ASSERT_EQ(r.exit_code, 0) << r.output << out;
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
  Frame none;
  none.sensor_state.assign(s.site.sensors.size(), "");
  const cv::Mat empty = ren.draw(none);
  const auto* shown = sentAt(s, t_last);
  ASSERT_NE(shown, nullptr);
  ASSERT_GE(shown->size(), 1u);
  EXPECT_EQ(checkTracks(last, {0, 0}, *shown, ren, empty, s, t_last), static_cast<int>(shown->size()));

  // Returns of sensor k in sensor k's colour: its newest scan at that time,
  // where no person is and no later-drawn sensor's return lies on top; and
  // not in the other sensor's colour where that one sees nothing near.
  const auto poses = tracker_app::sensorPoses(s.site);
  std::vector<const sensors::Scan*> newest(s.site.sensors.size(), nullptr);
  for (const auto& [k, scan] : s.scans)
    if (nsToSeconds(scan.stamp_ns) <= t_last + 0.05) newest[static_cast<std::size_t>(k)] = &scan;
  const auto returns = [&](std::size_t k) {
    std::vector<Eigen::Vector2d> out;
    for (std::size_t b = 0; b < newest[k]->size(); ++b)
      if (newest[k]->isReturn(b)) out.push_back(poses[k] * newest[k]->point(b));
    return out;
  };
  const auto near = [](const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& q, double d) {
    for (const auto& p : pts)
      if ((p - q).norm() < d) return true;
    return false;
  };
  for (std::size_t k = 0; k < newest.size(); ++k) {
    ASSERT_NE(newest[k], nullptr);
    const std::size_t j = 1 - k;  // the other sensor
    const auto mine = returns(k), theirs = returns(j);
    int n = 0, own = 0, n_alone = 0, other = 0;
    const cv::Scalar ck = Renderer::sensorColor(static_cast<int>(k)), cj = Renderer::sensorColor(static_cast<int>(j));
    for (const auto& q : mine) {
      if (q.x() < kBounds[0] + 0.5 || q.x() > kBounds[2] - 0.5 || q.y() < kBounds[1] + 0.5 || q.y() > kBounds[3] - 0.5)
        continue;
      bool person = false;
      for (const auto& a : *shown) person |= (Eigen::Vector2d(a.x, a.y) - q).norm() < 0.8;
      if (person) continue;
      const cv::Point px = ren.toPixel(q);
      // (Where the site's drawing already has a sensor's colour, e.g. a zone
      // outline on a wall, the colour tells nothing.)
      if ((j < k || !near(theirs, q, 0.06)) && colorNear(empty, px, ck, 2, 45) == 0) {  // drawn in site order
        ++n;
        own += colorNear(last, px, ck, 2, 45) > 0;
      }
      if (!near(theirs, q, 0.08) && colorNear(empty, px, cj, 2, 45) == 0) {
        ++n_alone;
        other += colorNear(last, px, cj, 2, 45) > 0;
      }
    }
    const std::string name = s.site.sensors[k].name;
    ASSERT_GT(n, 40) << name;
    EXPECT_GT(own, 0.8 * n) << name << ": " << own << " of " << n;
    ASSERT_GT(n_alone, 10) << name;
    EXPECT_LT(other, 0.1 * n_alone) << name << ": " << other << " of " << n_alone;
    std::printf("%s: own colour at %d of %d returns, other colour at %d of %d\n", name.c_str(), own, n, other, n_alone);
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
                                   << "sleep 1\nlcm-logplayer -l '" << url << "' " << s.play_log << " > /dev/null &\n"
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
  cv::Mat grey, mask;
  cv::cvtColor(screen, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 8, 255, cv::THRESH_BINARY);
  const cv::Rect win = cv::boundingRect(mask);
  ASSERT_EQ(win.width, 1280) << "window size";
  ASSERT_EQ(win.height, 720) << "window size";
  cv::absdiff(screen(win), frozen, diff);
  const cv::Scalar mean = cv::mean(diff);
  EXPECT_LT(mean[0] + mean[1] + mean[2], 6.0) << "the window does not show the paused frame (MJPG-decoded)";
  ViewOptions o;
  Renderer ren(s.site, bounds(), o);
  Frame none;
  const cv::Mat empty = ren.draw(none);
  const auto* shown = sentAt(s, t_paused);
  ASSERT_NE(shown, nullptr) << t_paused;
  ASSERT_GE(shown->size(), 1u);
  EXPECT_EQ(checkTracks(screen, win.tl(), *shown, ren, empty, s, t_paused), static_cast<int>(shown->size()));
  EXPECT_NE(out.find("(TRACKS)"), std::string::npos) << out;
}

}  // namespace
}  // namespace laflector::view
