// The whole tracking chain on in-memory scenes with known answers.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "common/error.h"
#include "common/task_pool.h"
#include "common/time.h"
#include "detection/synthetic_scene.h"
#include "sensors/sim_room.h"
#include "testing/test_util.h"
#include "tracker_app/offline.h"
#include "tracker_app/tracker_pipeline.h"

namespace laflector::tracker_app {
namespace {

site::Site oneSensorSite(const std::string& name, site::MountHeight mount) {
  site::Site s;
  s.name = "test";
  site::SensorConfig c;
  c.name = name;
  c.topic = "/" + name + "/scan";
  c.channel = "SCAN_" + name;
  c.mount = mount;
  s.sensors.push_back(c);
  return s;
}

TEST(PipelineTest, SimRoomWalkerIsOneTrackFollowedClosely) {
  sensors::SimRoomOptions ro;
  const int64_t frames = 300;  // 30 s, 2.5 laps, passes the pillar
  sensors::SimRoom room(ro);
  const site::Site site = oneSensorSite("room", site::MountHeight::kTorso);
  OfflineOptions o;
  o.quiet = true;
  o.progress = false;
  const std::string dir = testing::makeTempDir("pipeline_simroom");
  o.tracks_csv = dir + "/tracks.csv";
  o.summary_json = dir + "/summary.json";
  const OfflineResult r =
      runOffline(site, [&] { return std::make_unique<sensors::SimRoomSource>(ro, frames, 0, "room"); }, o);
  EXPECT_EQ(r.scans, frames);
  EXPECT_EQ(r.unique_tracks, 1);
  EXPECT_EQ(r.max_concurrent, 1);
  // Position error against the true path, and how much of the run is covered.
  double sq = 0;
  std::set<int64_t> covered;
  for (const auto& row : r.track_rows) {
    const int64_t k = std::llround(row.t * ro.rate_hz);
    const double e = (Eigen::Vector2d(row.x, row.y) - room.personPosition(k)).norm();
    sq += e * e;
    if (e < 0.3) covered.insert(k);
  }
  ASSERT_FALSE(r.track_rows.empty());
  const double rms = std::sqrt(sq / r.track_rows.size());
  EXPECT_LT(rms, 0.12) << "RMS position error [m]";
  EXPECT_GT(covered.size(), static_cast<std::size_t>(frames * 0.97)) << "frames with the person tracked";
  EXPECT_LT(r.max_on_static_s, 1.0);
  // The CSV holds the same rows, and the summary the required keys.
  const auto rows = readTracksCsv(o.tracks_csv);
  EXPECT_EQ(static_cast<int64_t>(rows.size()), r.rows);
  const std::string js = testing::readFile(o.summary_json);
  for (const char* key : {"\"unique_tracks\": 1", "\"max_concurrent\": 1", "\"scans\": 300", "\"wall_s\""})
    EXPECT_NE(js.find(key), std::string::npos) << key;
}

/// Scans of several synthetic lidars over one scene timeline, in stamp order.
class SceneSource : public sensors::ScanSource {
 public:
  explicit SceneSource(std::vector<sensors::Scan> scans) : scans_(std::move(scans)) {}
  bool next(sensors::Scan& out) override {
    if (k_ >= scans_.size()) return false;
    out = scans_[k_++];
    return true;
  }
  std::string describe() const override { return "synthetic scene"; }

 private:
  std::vector<sensors::Scan> scans_;
  std::size_t k_ = 0;
};

struct Walker {
  Eigen::Vector2d start, velocity;
  Eigen::Vector2d at(double t) const { return start + velocity * t; }
};

// Two sensors at opposite corners of a 10 x 6 m room, three walkers, two of
// them crossing in the middle, one walking through both fields of view: the
// site and its scans in stamp order (3 s of empty room first).
struct TwoSensorScene {
  std::vector<Walker> walkers;
  site::Site site;
  std::vector<sensors::Scan> scans;
};

TwoSensorScene twoSensorScene() {
  TwoSensorScene out;
  const std::vector<Walker> walkers{
      {{1.5, 1.5}, {0.8, 0.35}}, {{0.7, 4.5}, {0.8, -0.35}}, {{8.5, 3.0}, {-0.6, 0.0}}};
  site::Site site;
  site.name = "two";
  for (int s = 0; s < 2; ++s) {
    site::SensorConfig c;
    c.name = s == 0 ? "a" : "b";
    c.topic = "/" + c.name + "/scan";
    c.channel = "SCAN_" + c.name;
    c.pose = s == 0 ? geometry::Pose2(0.2, 0.2, geometry::kPi / 4) : geometry::Pose2(9.8, 5.8, -3 * geometry::kPi / 4);
    site.sensors.push_back(c);
  }
  const auto scene0 = detection::SyntheticScene::room(0, 0, 10, 6);
  std::mt19937 rng(11);
  std::vector<sensors::Scan> scans;
  const double duration = 10.0;
  for (int s = 0; s < 2; ++s) {
    auto lidar = detection::SyntheticLidar::make(541, 1.5 * geometry::kPi, 12.0);
    lidar.sensor = site.sensors[s].name;
    lidar.T_world_sensor = *site.sensors[s].pose;
    const double rate = s == 0 ? 10.0 : 12.5, phase = s == 0 ? 0.0 : 0.031;
    int64_t seq = 0;
    for (double t = phase; t < duration; t += 1.0 / rate) {
      auto scene = scene0;
      const bool walking = t > 3.0;  // 3 s of empty room to learn the background
      if (walking)
        for (const auto& w : walkers) {
          const double tt = t - 3.0;
          const Eigen::Vector2d p = w.at(tt);
          const double heading = std::atan2(w.velocity.y(), w.velocity.x());
          // Legs swing +-0.15 m along the heading at ~1 Hz.
          const Eigen::Vector2d fwd(std::cos(heading), std::sin(heading));
          const double swing = 0.15 * std::sin(2 * geometry::kPi * tt);
          scene.circles.push_back({p + swing * fwd + 0.1 * Eigen::Vector2d(-fwd.y(), fwd.x()), 0.06});
          scene.circles.push_back({p - swing * fwd - 0.1 * Eigen::Vector2d(-fwd.y(), fwd.x()), 0.06});
        }
      sensors::Scan sc = detection::renderScan(scene, lidar, secondsToNs(t), rng);
      sc.topic = site.sensors[s].topic;
      sc.seq = ++seq;
      scans.push_back(sc);
    }
  }
  std::stable_sort(scans.begin(), scans.end(), [](auto& a, auto& b) { return a.stamp_ns < b.stamp_ns; });
  out.walkers = walkers;
  out.site = site;
  out.scans = std::move(scans);
  return out;
}

// The sensors' extraction spread over a pool (warmUpScans, addScans) with
// bad input among the scans: an invalid scan (counted, skipped) and a
// sensor whose scans change geometry mid-run and back (its background
// restarted each time) give every update, track and counter of the scans
// fed one by one (warmUp, addScan), for any pool size.
TEST(PipelineTest, ParallelExtractionMatchesOneByOneWithBadScans) {
  TwoSensorScene scene = twoSensorScene();
  int a_scans = 0;
  for (auto& sc : scene.scans) {
    if (sc.topic != "/a/scan") continue;
    ++a_scans;
    if (a_scans == 40) sc.angle_increment_rad = 0.0f;  // invalid
    if (a_scans >= 60 && a_scans < 70) {               // another scan geometry for 1 s
      sc.ranges_m.resize(481);
      if (!sc.intensities.empty()) sc.intensities.resize(481);
    }
  }
  auto run = [&](int threads) {
    TrackerPipeline pipe(scene.site, PipelineOptions{});
    std::string log;
    char buf[160];
    pipe.on_update = [&](const UpdateEvent& ev) {
      std::snprintf(buf, sizeof buf, "%lld %lld %d:", static_cast<long long>(ev.stamp_ns),
                    static_cast<long long>(ev.update_seq), ev.sensor);
      log += buf;
      for (const auto& t : *ev.tracks) {
        std::snprintf(buf, sizeof buf, " %lld %.17g %.17g %.17g %.17g", static_cast<long long>(t.id), t.x(0), t.x(1),
                      t.x(2), t.x(3));
        log += buf;
      }
      log += "\n";
    };
    std::vector<TrackerPipeline::SensorScan> all;
    for (const auto& sc : scene.scans) all.push_back({pipe.sensorFor(sc), &sc});
    TaskPool pool(threads);
    if (threads == 1) {
      for (const auto& x : all) pipe.warmUp(x.sensor, *x.scan);
      for (const auto& x : all) pipe.addScan(x.sensor, *x.scan);
    } else {
      pipe.warmUpScans(all, pool);
      for (std::size_t k = 0; k < all.size(); k += 37)  // several calls, segments across their ends
        pipe.addScans({all.begin() + static_cast<std::ptrdiff_t>(k),
                       all.begin() + static_cast<std::ptrdiff_t>(std::min(all.size(), k + 37))},
                      pool);
    }
    pipe.flush();
    for (const auto& c : pipe.counters()) {
      std::snprintf(buf, sizeof buf, "scans %lld detections %lld dropped %lld last %lld: ",
                    static_cast<long long>(c.scans), static_cast<long long>(c.detections),
                    static_cast<long long>(c.dropped), static_cast<long long>(c.last_stamp_ns));
      log += buf + c.last_error + "\n";
    }
    log += pipe.skips().summary() + "\n";
    return log;
  };
  const std::string one = run(1);
  // The bad scans did what they should: sensor a lost 1 invalid scan and the
  // first one of each geometry change; people were tracked.
  EXPECT_NE(one.find("invalid scan"), std::string::npos) << one.substr(one.size() - 600);
  EXPECT_NE(one.find("background restarted"), std::string::npos) << one.substr(one.size() - 600);
  EXPECT_NE(one.find(" 3 "), std::string::npos);
  EXPECT_GT(std::count(one.begin(), one.end(), '\n'), 200);
  for (int threads : {2, 3}) {
    const std::string other = run(threads);
    EXPECT_EQ(other.size(), one.size()) << threads << " threads";
    EXPECT_TRUE(other == one) << threads << " threads: the first difference at byte "
                              << std::mismatch(one.begin(), one.end(), other.begin(), other.end()).first - one.begin();
  }
}

TEST(PipelineTest, TwoSensorsThreeWalkersGiveThreeTracks) {
  TwoSensorScene scene = twoSensorScene();
  const std::vector<Walker>& walkers = scene.walkers;
  const site::Site& site = scene.site;
  const std::vector<sensors::Scan>& scans = scene.scans;
  OfflineOptions o;
  o.quiet = true;
  o.progress = false;
  o.tracks_csv = testing::makeTempDir("pipeline_two") + "/tracks.csv";
  o.warmup_s = 0.0;  // the empty room at the start is the warm-up here
  const OfflineResult r = runOffline(site, [&] { return std::make_unique<SceneSource>(scans); }, o);
  EXPECT_EQ(r.unique_tracks, 3);
  EXPECT_EQ(r.max_concurrent, 3);
  // Every row is within 0.3 m of some walker; each walker is followed by one
  // id (rows where two walkers are closer than 0.6 m are ambiguous, skipped).
  std::map<int, std::map<int64_t, int>> rows_of_walker;  // walker -> id -> rows
  int far_rows = 0;
  for (const auto& row : r.track_rows) {
    if (row.t < 4.0) continue;
    std::vector<double> d;
    for (const auto& w : walkers) d.push_back((w.at(row.t - 3.0) - Eigen::Vector2d(row.x, row.y)).norm());
    const int best = static_cast<int>(std::min_element(d.begin(), d.end()) - d.begin());
    bool ambiguous = false;
    for (std::size_t w = 0; w < walkers.size(); ++w)
      if (static_cast<int>(w) != best && (walkers[w].at(row.t - 3.0) - walkers[best].at(row.t - 3.0)).norm() < 0.6)
        ambiguous = true;
    if (d[best] > 0.3) ++far_rows;
    else if (!ambiguous) rows_of_walker[best][row.id]++;
  }
  EXPECT_LT(far_rows, static_cast<int>(r.track_rows.size() / 50)) << "rows far from every walker";
  ASSERT_EQ(rows_of_walker.size(), 3u);
  std::set<int64_t> main_ids;
  for (const auto& [w, ids] : rows_of_walker) {
    int total = 0, best = 0;
    int64_t best_id = -1;
    for (const auto& [id, n] : ids) {
      total += n;
      if (n > best) {
        best = n;
        best_id = id;
      }
    }
    EXPECT_GE(best, total * 0.98) << "walker " << w << " followed by " << ids.size() << " ids";
    main_ids.insert(best_id);
  }
  EXPECT_EQ(main_ids.size(), 3u) << "one id per walker";
}

// The empty-site reference named by the site file: a missing per-sensor
// file and a reference of another scan layout are errors naming the file
// and the key; a site without one says so (stderr once, summary JSON).
site::Site siteWithReference(const std::string& dir, const std::string& reference) {
  const std::string path = dir + "/site.yaml";
  std::ofstream(path) << "reference: " << reference << "\nsensors:\n  - name: room\n    mount: torso\n";
  return site::loadSite(path);
}

sensors::Scan scanOfBeams(int beams) {
  sensors::Scan s;
  s.sensor = "room";
  s.stamp_ns = 1'000'000'000;
  s.ranges_m.assign(static_cast<std::size_t>(beams), 5.0f);
  s.angle_min_rad = -1.5f;
  s.angle_increment_rad = 3.0f / static_cast<float>(beams);
  s.range_max_m = 10.0f;
  return s;
}

TEST(PipelineReference, MissingReferenceFileNamesTheFolderAndTheKey) {
  const std::string dir = testing::makeTempDir("pipeline_ref_missing");
  std::filesystem::create_directories(dir + "/ref");
  const site::Site site = siteWithReference(dir, "ref");
  try {
    TrackerPipeline pipe(site, PipelineOptions{});
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no background_room.yaml for sensor 'room'"), std::string::npos) << m;
    EXPECT_NE(m.find("site key 'reference' of " + dir + "/site.yaml"), std::string::npos) << m;
  }
  const site::Site nowhere = siteWithReference(dir, "no_such_folder");
  EXPECT_THROW(TrackerPipeline(nowhere, PipelineOptions{}), ConfigError);
  PipelineOptions off;
  off.use_reference = false;  // --no-reference: not even looked at
  EXPECT_NO_THROW(TrackerPipeline(nowhere, off));
}

TEST(PipelineReference, ReferenceOfAnotherScanLayoutIsAnErrorNamingFileAndKey) {
  const std::string dir = testing::makeTempDir("pipeline_ref_mismatch");
  std::filesystem::create_directories(dir + "/ref");
  mapping::BackgroundModel ref;
  ref.update(scanOfBeams(100));
  ref.promoteSteady();
  ref.save(dir + "/ref/background_room.yaml");
  const site::Site site = siteWithReference(dir, "ref");
  TrackerPipeline pipe(site, PipelineOptions{});
  EXPECT_EQ(pipe.referencePath(0), dir + "/ref/background_room.yaml");
  EXPECT_EQ(pipe.referenceNote(), "");
  EXPECT_NO_THROW(pipe.addScan(0, scanOfBeams(100)));
  try {
    pipe.addScan(0, scanOfBeams(120));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(dir + "/ref/background_room.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("site key 'reference'"), std::string::npos) << m;
    EXPECT_NE(m.find("scans have 120 beams, the model 100"), std::string::npos) << m;
  }
  // The offline warm-up checks too (before any tracking).
  TrackerPipeline again(site, PipelineOptions{});
  sensors::Scan turned = scanOfBeams(100);
  turned.angle_min_rad = 0.5f;
  EXPECT_THROW(again.warmUp(0, turned), ConfigError);
}

TEST(PipelineReference, SiteWithoutReferenceSaysSoOnceAndInTheSummary) {
  sensors::SimRoomOptions ro;
  const site::Site site = oneSensorSite("room", site::MountHeight::kTorso);
  OfflineOptions o;
  o.progress = false;
  const std::string dir = testing::makeTempDir("pipeline_ref_none");
  o.summary_json = dir + "/summary.json";
  ::testing::internal::CaptureStderr();
  const OfflineResult r =
      runOffline(site, [&] { return std::make_unique<sensors::SimRoomSource>(ro, 20, 0, "room"); }, o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string note = "the site has no empty-site reference";
  ASSERT_NE(err.find(note), std::string::npos) << err;
  EXPECT_EQ(err.find(note, err.find(note) + 1), std::string::npos) << "once: " << err;
  EXPECT_EQ(r.reference, "none");
  std::ifstream js(o.summary_json);
  const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"reference\": \"none\""), std::string::npos) << text;
}

}  // namespace
}  // namespace laflector::tracker_app
