// The per-sensor front end on real recordings from ../shared/data.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "detection/detection_pipeline.h"
#include "sensors/scan_source.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

std::vector<sensors::Scan> readAll(const std::string& path) {
  sensors::SourceOptions o;
  o.quiet = true;
  return sensors::readAllScans(path, o);
}

/// The beams that hit static structure in the first seconds: a return in at
/// least 80 % of the first `seconds` of scans, all within 3 cm of their median,
/// and that range seen in at least half of all scans of the recording (so a
/// person standing still at the start is not taken for structure).
std::map<std::size_t, float> staticBeams(const std::vector<sensors::Scan>& scans, double seconds) {
  const int64_t t0 = scans.front().stamp_ns;
  std::vector<std::vector<float>> r(scans.front().size());
  int n = 0;
  for (const auto& s : scans) {
    if (s.stamp_ns - t0 > static_cast<int64_t>(seconds * 1e9)) break;
    ++n;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.isReturn(i)) r[i].push_back(s.ranges_m[i]);
    }
  }
  std::map<std::size_t, float> out;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i].size() < 0.8 * n) continue;
    std::vector<float> v = r[i];
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    const float med = v[v.size() / 2];
    bool stable = true;
    for (float x : r[i]) stable = stable && std::abs(x - med) < 0.03f;
    if (!stable) continue;
    std::size_t on = 0;
    for (const auto& s : scans) on += s.isReturn(i) && std::abs(s.ranges_m[i] - med) < 0.05f;
    if (on >= scans.size() / 2) out[i] = med;
  }
  return out;
}

struct StaticFigure {
  std::size_t static_beams = 0, ever_moving = 0;
  double fraction() const { return static_beams ? static_cast<double>(ever_moving) / static_beams : 1.0; }
};

/// How many of those beams are ever reported moving while their return lies
/// on the static structure (within 5 cm of its range: noise, not a person in front).
StaticFigure staticReportedMoving(const std::vector<sensors::Scan>& scans, bool offline) {
  const auto beams = staticBeams(scans, 3.0);
  detection::DetectorOptions o;
  o.learn_online = !offline;
  detection::DetectionPipeline p("scan", site::MountHeight::kLeg, o);
  if (offline) {
    for (const auto& s : scans) p.background()->update(s);
  }
  std::vector<bool> moved(scans.front().size(), false);
  for (const auto& s : scans) {
    p.process(s);
    for (int b : p.movingBeams()) {
      const auto it = beams.find(static_cast<std::size_t>(b));
      if (it != beams.end() && std::abs(s.ranges_m[static_cast<std::size_t>(b)] - it->second) < 0.05f) moved[b] = true;
    }
  }
  StaticFigure f;
  f.static_beams = beams.size();
  for (const auto& kv : beams) f.ever_moving += moved[kv.first];
  return f;
}

TEST(DetectionReal, StationaryBagStaticStructureIsNeverMoving) {
  LAFLECTOR_REQUIRE_DATA(path, "ros1/stationary_legs_2to4_people.bag");
  const auto scans = readAll(path);
  ASSERT_GT(scans.size(), 1000u);
  for (bool offline : {true, false}) {
    const StaticFigure f = staticReportedMoving(scans, offline);
    const char* how = offline ? "offline" : "online";
    RecordProperty(std::string("static_beams_ever_moving_") + how, std::to_string(f.fraction()));
    std::printf("stationary bag (%s learning): %zu of %zu static beams ever reported moving (%.3f %%)\n", how,
                f.ever_moving, f.static_beams, 100.0 * f.fraction());
    EXPECT_GT(f.static_beams, 100u);
    EXPECT_LT(f.fraction(), 0.01) << how;
  }
}

struct Label {
  int64_t stamp_ns;
  Eigen::Vector2d p;
};

std::map<int64_t, std::vector<Eigen::Vector2d>> readLabels(const std::string& path) {
  std::map<int64_t, std::vector<Eigen::Vector2d>> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string stamp, frame, x, y;
    if (!std::getline(ss, stamp, ',') || !std::getline(ss, frame, ',') || !std::getline(ss, x, ',') ||
        !std::getline(ss, y, ','))
      continue;
    out[std::stoll(stamp)].push_back({std::stod(x), std::stod(y)});
  }
  return out;
}

TEST(DetectionReal, TwoLaserLabelledLegsAreRecalledByClusters) {
  LAFLECTOR_REQUIRE_DATA(path, "ros1/two_lasers_walkers.bag");
  LAFLECTOR_REQUIRE_DATA(front_labels, "labels/two_lasers_walkers_front_legs.csv");
  LAFLECTOR_REQUIRE_DATA(back_labels, "labels/two_lasers_walkers_back_legs.csv");
  const auto scans = readAll(path);
  for (const auto& [sensor, label_path] : std::vector<std::pair<std::string, std::string>>{
           {"front_laser_link", front_labels}, {"back_laser_link", back_labels}}) {
    const auto labels = readLabels(label_path);
    ASSERT_GT(labels.size(), 100u) << label_path;
    detection::DetectorOptions o;
    o.learn_online = false;
    detection::DetectionPipeline p(sensor, site::MountHeight::kLeg, o);
    std::size_t n = 0;
    for (const auto& s : scans) {
      if (s.sensor == sensor) p.background()->update(s), ++n;
    }
    ASSERT_GT(n, 500u) << sensor;
    std::size_t total = 0, recalled = 0, scans_labelled = 0;
    for (const auto& s : scans) {
      if (s.sensor != sensor) continue;
      p.process(s);
      const auto it = labels.find(s.header_stamp_ns);
      if (it == labels.end()) continue;
      ++scans_labelled;
      for (const auto& leg : it->second) {
        ++total;
        for (const auto& c : p.clusters()) {
          if ((c.centroid - leg).norm() < 0.15) {
            ++recalled;
            break;
          }
        }
      }
    }
    const double recall = total ? static_cast<double>(recalled) / total : 0.0;
    RecordProperty("leg_recall_" + sensor, std::to_string(recall));
    std::printf("%s: %zu labelled legs in %zu scans, recall %.4f\n", sensor.c_str(), total, scans_labelled, recall);
    EXPECT_GT(scans_labelled, 0.9 * labels.size()) << "label stamps tie to header stamps";
    EXPECT_GE(recall, 0.90) << sensor;
  }
}

}  // namespace
}  // namespace laflector
