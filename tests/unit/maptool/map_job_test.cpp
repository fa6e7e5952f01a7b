// laflector-map's job on an in-memory two-sensor recording of a synthetic
// room with people walking: files, map content, moving points on people.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/error.h"
#include "detection/synthetic_scene.h"
#include "maptool/map_job.h"
#include "testing/test_util.h"

namespace laflector::maptool {
namespace {

using detection::SyntheticLidar;
using detection::SyntheticScene;

/// Two people walking across a room seen by two lidars, 10 Hz each.
class WalkersSource : public sensors::ScanSource {
 public:
  /// Nobody in the room for frames [empty_from, empty_to).
  explicit WalkersSource(int frames, int sensors = 2, int empty_from = -1, int empty_to = -1)
      : frames_(frames), sensors_(sensors), empty_from_(empty_from), empty_to_(empty_to) {
    room_ = SyntheticScene::room(-1, -3, 7, 3);
    room_.circles.push_back({{3.0, 1.5}, 0.25});  // pillar
    lidars_[0] = SyntheticLidar::make(512, 3.14159265, 10.0);
    lidars_[0].sensor = "front";
    lidars_[0].T_world_sensor = geometry::Pose2(-0.8, 0.0, 0.0);
    lidars_[1] = SyntheticLidar::make(512, 3.14159265, 10.0);
    lidars_[1].sensor = "back";
    lidars_[1].T_world_sensor = geometry::Pose2(6.8, -2.8, 2.356);
  }
  /// Person centres at frame k.
  static std::vector<Eigen::Vector2d> people(int k) {
    const double t = k * 0.1;
    return {{0.5 + 5.0 * std::abs(std::fmod(t / 20.0, 2.0) - 1.0), -1.0},
            {4.5, -2.5 + 5.0 * std::abs(std::fmod(t / 16.0, 2.0) - 1.0)}};
  }
  bool next(sensors::Scan& out) override {
    if (k_ >= sensors_ * frames_) return false;
    const int frame = k_ / sensors_, which = k_ % sensors_;
    SyntheticScene s = room_;
    if (frame < empty_from_ || frame >= empty_to_)
      for (const auto& p : people(frame)) s.addLegs(p, 0.3 * frame);
    out = renderScan(s, lidars_[which], (frame + 1) * 100'000'000LL + which * 1'000'000, rng_);
    out.topic = "/" + lidars_[which].sensor + "/scan";
    out.seq = frame;
    ++k_;
    return true;
  }
  std::string describe() const override { return "synthetic walkers"; }

 private:
  int frames_, sensors_, empty_from_, empty_to_, k_ = 0;
  SyntheticScene room_;
  SyntheticLidar lidars_[2];
  std::mt19937 rng_{11};
};

TEST(MapJob, TwoSensorsWritesMapBackgroundsAndPicture) {
  const site::Site site = site::parseSite(R"(
sensors:
  - name: front
    pose: {x: -0.8, y: 0.0, yaw_deg: 0.0}
  - name: back
    pose: {x: 6.8, y: -2.8, yaw_deg: 134.9}
)", "inline site");
  MapJobOptions o;
  o.out_dir = testing::makeTempDir() + "/out";
  o.quiet = true;
  const int frames = 600;  // 60 s
  const MapJobResult r = runMapJob(site, [&] { return std::make_unique<WalkersSource>(frames); }, o);
  for (const char* f : {"map.gridmap.gz", "map.png", "map.yaml", "background_front.yaml", "background_back.yaml",
                        "moving_points.png", "moving_points.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(o.out_dir + "/" + f)) << f;
  }
  ASSERT_EQ(r.sensors.size(), 2u);
  for (const auto& s : r.sensors) {
    EXPECT_EQ(s.scans, frames);
    EXPECT_GT(s.learnt_fraction, 0.99) << s.name;
  }
  // The map: walls static, room free; reloaded from disk identically.
  const auto loaded = mapping::StaticMap::load(o.out_dir + "/map.yaml");
  EXPECT_TRUE(loaded.isStatic({2.0, 3.0}));
  EXPECT_TRUE(loaded.isStatic({7.0, 0.5}));
  EXPECT_TRUE(loaded.isFree({2.0, 0.5}));
  EXPECT_TRUE(loaded.isBlocked({-0.8, 0.0}, {5.0, 2.5})) << "behind the pillar from the front sensor";
  // Moving points lie on people: within 0.15 m of a leg surface.
  ASSERT_GT(r.moving_points.size(), 10000u);
  int64_t on_people = 0;
  for (const auto& m : r.moving_points) {
    const int frame = static_cast<int>(m.stamp_ns / 100'000'000LL) - 1;
    double best = 1e9;
    for (const auto& p : WalkersSource::people(frame)) best = std::min(best, (m.p_site - p).norm());
    on_people += best < 0.1 + 0.06 + 0.15;  // leg offset + radius + tolerance
  }
  const double fraction = static_cast<double>(on_people) / r.moving_points.size();
  RecordProperty("moving_points_on_people", std::to_string(fraction));
  EXPECT_GT(fraction, 0.99) << "fraction of moving points on people";
  const auto bg = mapping::BackgroundModel::load(o.out_dir + "/background_front.yaml");
  EXPECT_EQ(bg.beams(), 512u);
}

TEST(MapJob, OneSensorWithoutPoseUsesIdentity) {
  const site::Site site = site::parseSite("sensors:\n  - name: front\n", "inline site");
  MapJobOptions o;
  o.out_dir = testing::makeTempDir() + "/out";
  o.quiet = true;
  const MapJobResult r = runMapJob(site, [&] { return std::make_unique<WalkersSource>(100); }, o);
  ASSERT_TRUE(r.sensors[0].in_map);
  EXPECT_EQ(r.sensors[0].scans, 100);
  EXPECT_EQ(r.scans_skipped, 100) << "the other topic's scans";
  // A single sensor whose topic is not in a one-topic recording takes that topic.
  const site::Site other = site::parseSite("sensors:\n  - name: lidar\n", "inline site");
  const MapJobResult r2 = runMapJob(other, [&] { return std::make_unique<WalkersSource>(50, 1); }, o);
  EXPECT_EQ(r2.sensors[0].scans, 50);
  EXPECT_EQ(r2.scans_skipped, 0);
  // Identity pose: the wall 7.8 m ahead of the front sensor is at x = 7.8 in the map.
  EXPECT_TRUE(r.map.isStatic({7.8, 0.3}));
}

TEST(MapJob, QuietestWindowIsTheStretchWithTheFewestReturns) {
  EXPECT_EQ(quietestWindow({5, 3, 0, 0, 1, 7}, 2), 2u);
  EXPECT_EQ(quietestWindow({5, 3, 0, 0, 1, 7}, 3), 2u);
  EXPECT_EQ(quietestWindow({0, 0, 0, 0}, 2), 0u) << "the earliest of equals";
  EXPECT_EQ(quietestWindow({9, 9, 1}, 1), 2u);
  EXPECT_EQ(quietestWindow({4, 2}, 2), 0u) << "no longer than the window: all of it";
  EXPECT_EQ(quietestWindow({4, 2}, 0), 0u);
}

// People walk for 40 s except for 6 s in the middle: --quietest 5 learns
// the reference from those seconds, --reference makes it the site's.
TEST(MapJob, ReferenceFromTheQuietestSecondsIsSavedWithTheSite) {
  const std::string dir = testing::makeTempDir("map_reference");
  const std::string site_path = dir + "/site.yaml";
  std::ofstream(site_path) << "sensors:\n  - name: front\n    pose: {x: -0.8, y: 0.0, yaw_deg: 0.0}\n"
                              "  - name: back\n    pose: {x: 6.8, y: -2.8, yaw_deg: 134.9}\n";
  const site::Site site = site::loadSite(site_path);
  MapJobOptions o;
  o.out_dir = dir + "/reference";
  o.quiet = true;
  o.quietest_s = 5.0;
  o.reference = true;
  const MapJobResult r = runMapJob(site, [] { return std::make_unique<WalkersSource>(400, 2, 220, 280); }, o);
  // Frames 220-279 are 22.1-28.0 s on the scan clock (frame k at (k + 1) / 10 s).
  const double from_s = (r.learnt_from_ns - r.first_stamp_ns) * 1e-9;
  EXPECT_GE(from_s, 21.9);
  EXPECT_LE(from_s, 23.1);
  EXPECT_EQ(r.quietest_foreground, 0) << "nobody walks in the chosen stretch";
  for (const auto& s : r.sensors) {
    EXPECT_NEAR(static_cast<double>(s.scans), 50.0, 1.0) << s.name << ": learnt from 5 s";
    EXPECT_GT(s.learnt_fraction, 0.99) << s.name << ": complete although short (promoteSteady)";
  }
  EXPECT_EQ(r.site_written, site_path);
  const site::Site again = site::loadSite(site_path);
  EXPECT_EQ(again.reference, "reference");
  EXPECT_EQ(site::referenceDir(again), (std::filesystem::path(dir) / "reference").lexically_normal().string());
  ASSERT_EQ(again.sensors.size(), 2u);
  EXPECT_TRUE(again.sensors[1].pose.has_value());
  // The reference sees the walkers as foreground at any time.
  const auto ref = mapping::BackgroundModel::load(dir + "/reference/background_front.yaml");
  WalkersSource src(100, 2);
  sensors::Scan scan;
  std::vector<mapping::BeamState> st;
  int fg = 0;
  while (src.next(scan))
    if (scan.topic == "/front/scan") {
      ref.classify(scan, st);
      for (auto x : st) fg += x == mapping::BeamState::kForeground;
    }
  EXPECT_GT(fg, 100 * 4);
}

TEST(MapJob, QuietestMustBeANonNegativeNumber) {
  const site::Site site = site::parseSite("sensors:\n  - name: front\n", "inline site");
  MapJobOptions o;
  o.out_dir = testing::makeTempDir("map_quietest_bad") + "/out";
  o.quiet = true;
  o.quietest_s = -1.0;
  EXPECT_THROW(runMapJob(site, [] { return std::make_unique<WalkersSource>(20, 1); }, o), ConfigError);
}

}  // namespace
}  // namespace laflector::maptool
