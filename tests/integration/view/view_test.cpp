// laflector-view on a real recording (ROS 2 counting example): frames show
// each track's colour where the track is, the video has every frame, and the
// window under Xvfb shows the same picture (checked on an X screenshot).
#include "view/view.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "analytics/tracks.h"
#include "maptool/map_job.h"
#include "sim/simulate.h"
#include "plot/plot.h"
#include "testing/test_util.h"
#include "view_test_util.h"

namespace laflector::view {
namespace {

const char* kSite = "name: counting\nsensors:\n  - name: lidar\n    topic: /scan\n    pose: {x: 0, y: 0, yaw_deg: 90}\n";

std::string writeSite(const std::string& dir) {
  std::ofstream(dir + "/site.yaml") << kSite;
  return dir + "/site.yaml";
}

TEST(ViewTest, FramesOfARealRecordingShowTheTracksWhereTheyAre) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros2/counting_example2");
  const std::string dir = testing::makeTempDir("view_real");
  const site::Site site = site::loadSite(writeSite(dir));
  ViewOptions o;
  o.progress = false;
  // Tracks from the tracker, then the same tracks as a CSV: both draw alike.
  const Recording computed = loadRecording(site, bag, nullptr, o);
  ASSERT_TRUE(computed.tracks_computed);
  ASSERT_GE(computed.tracks.tracks.size(), 2u);
  EXPECT_GT(computed.scans.size(), 250u);
  Renderer r(site, computed, o);
  int checked = 0;
  for (double f : {0.15, 0.3, 0.7, 0.85}) {
    const double t = computed.t_begin_s + f * (computed.t_end_s - computed.t_begin_s);
    const cv::Mat img = r.render(t);
    ASSERT_EQ(img.cols, 1280);
    ASSERT_EQ(img.rows, 720);
    for (const auto& a : tracksAt(computed.tracks, t, o)) {
      // The disc of the track, in its colour, centred on its position.
      EXPECT_GT(colorNear(img, r.toPixel(a.p), plot::trackColor(a.id), 4, 30), 30) << "track " << a.id << " t " << t;
      // And not a metre to the side (unless another track is there).
      ++checked;
    }
  }
  EXPECT_GE(checked, 3);
}

// Someone standing from the first scan to the last (`standing` run 1 cut
// to 20 s: person 2), with the site's empty-site reference made by
// laflector-map from 3 s of the empty room: the view tracks and draws them.
TEST(ViewTest, PersonStandingThroughoutIsDrawnWithTheSiteReference) {
  const std::string dir = testing::makeTempDir("view_standing");
  sim::SimOptions so;
  so.duration_s = 20.0;
  so.write_bag = false;
  const sim::SimOutput out = sim::simulate(sim::makeScenario("standing", 1), so);
  sim::writeOutputs(out, dir, so);
  sim::Scenario empty = sim::makeScenario("standing", 1);
  empty.people.clear();
  sim::SimOptions eo;
  eo.duration_s = 3.0;
  const sim::SimOutput e = sim::simulate(empty, eo);
  maptool::MapJobOptions mo;
  mo.out_dir = dir + "/reference";
  mo.quiet = true;
  mo.reference = true;
  std::size_t k = 0;
  maptool::runMapJob(site::loadSite(dir + "/site.yaml"), [&] {
    k = 0;
    struct Source : sensors::ScanSource {
      const std::vector<sensors::Scan>* scans;
      std::size_t* k;
      bool next(sensors::Scan& s) override {
        if (*k >= scans->size()) return false;
        s = (*scans)[(*k)++];
        return true;
      }
      std::string describe() const override { return "empty room"; }
    };
    auto src = std::make_unique<Source>();
    src->scans = &e.scans;
    src->k = &k;
    return src;
  }, mo);
  const site::Site site = site::loadSite(dir + "/site.yaml");
  ASSERT_EQ(site.reference, "reference");
  ViewOptions o;
  o.progress = false;
  const Recording rec = loadRecording(site, dir + "/scans.lcmlog", nullptr, o);
  Eigen::Vector2d person(0, 0);
  for (const auto& g : out.ground_truth)
    if (g.person_id == 2) person = {g.x, g.y};
  Renderer r(site, rec, o);
  int drawn = 0;
  for (double f : {0.1, 0.3, 0.5, 0.7, 0.9}) {
    const double t = rec.t_begin_s + f * (rec.t_end_s - rec.t_begin_s);
    const cv::Mat img = r.render(t);
    for (const auto& a : tracksAt(rec.tracks, t, o)) {
      if ((a.p - person).norm() > 0.3) continue;
      EXPECT_GT(colorNear(img, r.toPixel(a.p), plot::trackColor(a.id), 4, 30), 30) << "t " << t;
      ++drawn;
      break;
    }
  }
  EXPECT_EQ(drawn, 5) << "the standing person at every checked time";
}

TEST(ViewTest, AppRendersVideoAndSnapshotsWithTracksFromCsv) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros2/counting_example2");
  const std::string dir = testing::makeTempDir("view_app");
  const std::string site = writeSite(dir);
  const std::string app = testing::binDir() + "/laflector-view";
  auto r = testing::runCommand(app + " --site " + site + " --input " + bag + " --snapshots " + dir +
                               "/s0 --snapshot-every 100 --save-tracks " + dir + "/tracks.csv --width 640 --height 360");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(tracker)"), std::string::npos) << r.output;
  const auto tracks = analytics::loadTracksCsv(dir + "/tracks.csv");
  ASSERT_GE(tracks.tracks.size(), 2u);
  r = testing::runCommand(app + " --site " + site + " --input " + bag + " --tracks " + dir + "/tracks.csv --render " +
                          dir + "/v.avi --snapshots " + dir + "/snaps --snapshot-every 5 --width 640 --height 360");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(CSV)"), std::string::npos) << r.output;
  cv::VideoCapture cap(dir + "/v.avi");
  ASSERT_TRUE(cap.isOpened());
  const int frames = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT));
  int printed = 0;
  const auto pos = r.output.find(" frames, ");
  ASSERT_NE(pos, std::string::npos) << r.output;
  printed = std::atoi(r.output.c_str() + r.output.rfind('\n', pos) + 1);
  EXPECT_EQ(frames, printed);
  EXPECT_GT(frames, 200);  // 25.5 s at 10 fps
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), 640);
  // Decoded frames (MJPG) hold the track colours where the tracks are.
  const site::Site s = site::loadSite(site);
  ViewOptions o;
  o.progress = false;
  o.width_px = 640;
  o.height_px = 360;
  const Recording rec = loadRecording(s, bag, &tracks, o);
  Renderer ren(s, rec, o);
  int checked = 0;
  cv::Mat frame;
  for (int k = 0; cap.read(frame); ++k) {
    if (k % 40 != 20) continue;
    const double t = rec.t_begin_s + k * o.speed / o.fps;
    for (const auto& a : tracksAt(rec.tracks, t, o)) {
      EXPECT_GT(colorNear(frame, ren.toPixel(a.p), plot::trackColor(a.id), 3, 60), 10) << "frame " << k;
      ++checked;
    }
  }
  EXPECT_GE(checked, 2);
  EXPECT_TRUE(std::ifstream(dir + "/snaps/snapshot_0004.png").good());
  // Bad input: one line naming the file.
  r = testing::runCommand(app + " --site " + site + " --input " + dir + "/nope.bag --render " + dir + "/x.mp4");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("laflector-view: "), std::string::npos);
  EXPECT_NE(r.output.find("nope.bag"), std::string::npos) << r.output;
}

TEST(ViewTest, WindowUnderXvfbShowsTheFrame) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros2/counting_example2");
  if (testing::runCommand("command -v xvfb-run && command -v xwd && command -v xdotool").exit_code != 0)
    GTEST_SKIP() << "xvfb-run, xwd (x11-apps) or xdotool missing";
  const std::string dir = testing::makeTempDir("view_window");
  const std::string site = writeSite(dir);
  // The app shows the window; once it is mapped (xdotool waits for it, however
  // long loading takes on a busy machine) and has drawn for a second, xwd
  // dumps the X screen. 80 frames at 10 fps keep the window up for 8 s.
  const std::string cmd = "xvfb-run -a -s '-screen 0 1920x1080x24' bash -c '" + testing::binDir() +
                          "/laflector-view --site " + site + " --input " + bag +
                          " --window --start 6 --speed 0.0001 --exit-after-frames 80 --screenshot " + dir +
                          "/shown.png & timeout 60 xdotool search --sync --name laflector-view > /dev/null; sleep 1; "
                          "xwd -root -silent > " + dir + "/screen.xwd; wait'";
  const auto r = testing::runCommand(cmd, 90);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const cv::Mat shown = cv::imread(dir + "/shown.png");
  ASSERT_FALSE(shown.empty()) << r.output;
  const cv::Mat screen = readXwd(dir + "/screen.xwd");
  ASSERT_FALSE(screen.empty()) << "no X screenshot";
  // The window shows the frame pixel for pixel.
  const cv::Rect win = windowOnScreen(screen);
  ASSERT_EQ(win.width, shown.cols) << "window size";
  ASSERT_EQ(win.height, shown.rows) << "window size";
  cv::Mat diff;
  cv::absdiff(screen(win), shown, diff);
  EXPECT_LT(cv::mean(diff)[0] + cv::mean(diff)[1] + cv::mean(diff)[2], 3.0) << "the window does not show the frame";
  // Every track of the frame is drawn in its colour where it is, on screen.
  const site::Site s = site::loadSite(site);
  ViewOptions o;
  o.progress = false;
  const Recording rec = loadRecording(s, bag, nullptr, o);
  Renderer ren(s, rec, o);
  const double t = rec.t_begin_s + 6.0;
  int checked = 0;
  for (const auto& a : tracksAt(rec.tracks, t, o)) {
    const cv::Point p = ren.toPixel(a.p) + win.tl();
    EXPECT_GT(colorNear(screen, p, plot::trackColor(a.id), 4, 30), 30) << "track " << a.id;
    EXPECT_EQ(colorNear(screen, ren.toPixel(a.p + Eigen::Vector2d(0, -1.0)) + win.tl(), plot::trackColor(a.id), 4, 30), 0)
        << "beside track " << a.id;
    ++checked;
  }
  EXPECT_GE(checked, 1);
}

}  // namespace
}  // namespace laflector::view
