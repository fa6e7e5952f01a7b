// Calibration on simulated sites (src/sim): random layouts of 2-6 sensors at
// random poses, people walking; errors relative to the true poses, expressed
// relative to the pinned sensor.

#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "calibration/calibrator.h"
#include "sim/rng.h"
#include "sim/scenario.h"
#include "sim/simulate.h"
#include "sim/world.h"
#include "sim_calibration.h"

namespace laflector::calibration {
namespace {

using geometry::degToRad;
using geometry::Pose2;
using simtest::freePoint;

struct Layout {
  sim::Scenario scenario;
  bool low_overlap = false;
};

// Layout k: a procedural room; 2-6 sensors at random free poses. Low-overlap
// layouts put short-range sensors in the middle of a large empty hall, where
// they share nothing static, only the people walking between them.
Layout makeLayout(int k) {
  Layout L;
  L.low_overlap = k >= 10;
  sim::Rng r(sim::mixSeed(0xca11b, static_cast<uint64_t>(k)));
  sim::Scenario& sc = L.scenario;
  sc.name = "calibration_layout";
  sc.run = 1;
  sc.seed = static_cast<uint64_t>(k);
  sc.rng_seed = sim::mixSeed(0x5eed, static_cast<uint64_t>(k));
  sc.duration_s = 30.0;
  const double width = L.low_overlap ? 22.0 : r.uniform(7.0, 12.0);
  const double depth = L.low_overlap ? 16.0 : r.uniform(5.0, 9.0);
  sc.world = sim::makeProceduralWorld(static_cast<uint64_t>(1000 + k), width, depth);
  // An empty hall: the walls are out of range, nothing static is shared.
  if (L.low_overlap) sc.world.obstacles.clear();
  const Eigen::Vector2d lo = sc.world.boundsMin(), hi = sc.world.boundsMax();
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  // Where sensors and people go.
  Eigen::Vector2d slo = lo + Eigen::Vector2d(0.3, 0.3), shi = hi - Eigen::Vector2d(0.3, 0.3);
  Eigen::Vector2d plo = lo + Eigen::Vector2d(0.8, 0.8), phi = hi - Eigen::Vector2d(0.8, 0.8);
  if (L.low_overlap) {
    slo = mid - Eigen::Vector2d(3.0, 2.5);
    shi = mid + Eigen::Vector2d(3.0, 2.5);
    plo = mid - Eigen::Vector2d(2.5, 2.0);
    phi = mid + Eigen::Vector2d(2.5, 2.0);
  }
  const int n = L.low_overlap ? 2 + (k - 10) : 2 + k % 5;
  const double fovs[] = {360.0, 270.0, 270.0, 180.0};
  for (int i = 0; i < n; ++i) {
    sim::SensorSpec s;
    s.name = "s" + std::to_string(i);
    s.topic = "/" + s.name + "/scan";
    s.pose = Pose2(0, 0, r.uniform(-M_PI, M_PI));
    const Eigen::Vector2d p = freePoint(r, sc.world, slo, shi, 0.3);
    s.pose = Pose2(p.x(), p.y(), s.pose.yaw);
    s.fov_deg = fovs[r.uniformInt(4)];
    s.resolution_deg = r.bernoulli(0.5) ? 0.5 : 1.0 / 3.0;
    s.clockwise = r.bernoulli(0.3);
    s.rate_hz = r.bernoulli(0.5) ? 10.0 : 15.0;
    s.phase_s = r.uniform(0.0, 1.0 / s.rate_hz);
    s.range_max_m = L.low_overlap ? 6.0 : r.uniform(12.0, 20.0);
    s.range_sigma_m = 0.01;
    s.mount_height_m = r.uniform(0.2, 0.3);
    sc.sensors.push_back(s);
  }
  for (int id = 1; id <= 3; ++id) {
    sim::Person person;
    person.id = id;
    person.gait_phase0_rad = r.uniform(0.0, 2.0 * M_PI);
    sim::PathBuilder b(freePoint(r, sc.world, plo, phi, 0.6), 0.0);
    while (b.time() < sc.duration_s) {
      const Eigen::Vector2d next = freePoint(r, sc.world, plo, phi, 0.6);
      if ((next - b.position()).norm() < 1.5) continue;
      b.walkTo(next, r.uniform(0.7, 1.4));
    }
    person.phases = b.build();
    sc.people.push_back(person);
  }
  sc.gt_rate_hz = 10.0;
  return L;
}

TEST(SimLayouts, CalibratesRandomLayoutsToCentimetres) {
  std::vector<double> dts, dyaws;
  int low_overlap_people = 0;
  std::printf("layout sensors low_overlap sensor dt_cm dyaw_deg init well_constrained\n");
  const int k0 = getenv("CALIB_LAYOUT") ? atoi(getenv("CALIB_LAYOUT")) : 0;
  const int k1 = getenv("CALIB_LAYOUT") ? k0 + 1 : 12;
  for (int k = k0; k < k1; ++k) {
    const Layout L = makeLayout(k);
    const sim::SimOutput out = sim::simulate(L.scenario);
    const simtest::SimRecordings sr = simtest::recordingsOf(L.scenario, out);
    const std::vector<SensorRecording>& recs = sr.recordings;
    const std::vector<Pose2>& truth = sr.truth;
    CalibrationOptions o;
    o.pinned_pose = truth[0];
    const CalibrationResult r = calibrate(recs, o);
    ASSERT_EQ(r.T_site_sensor.size(), truth.size());
    if (getenv("CALIB_DEBUG")) {
      for (const auto& e : r.edges) {
        const Pose2 t = truth[e.i].inverse() * truth[e.j];
        std::printf("  edge %d-%d %s ov %.2f amb %d ppl %d amb %d tree %d err %.2f m %.1f deg\n", e.i, e.j,
                    e.source.c_str(), e.static_overlap, e.static_ambiguous, e.people_inliers,
                    e.people_ambiguous, e.in_tree, std::hypot(e.T_i_j.x - t.x, e.T_i_j.y - t.y),
                    geometry::radToDeg(geometry::wrapAngle(e.T_i_j.yaw - t.yaw)));
      }
    }
    for (std::size_t i = 1; i < truth.size(); ++i) {
      const simtest::PoseError err = simtest::relativeError(r.T_site_sensor, truth, i);
      const double dt = err.m, dyaw = err.deg;
      dts.push_back(dt);
      dyaws.push_back(dyaw);
      if (L.low_overlap && r.quality[i].initial_from.find("people") != std::string::npos) ++low_overlap_people;
      std::printf("%6d %7zu %11d %6s %5.2f %8.3f %s %d\n", k, truth.size(), L.low_overlap ? 1 : 0,
                  r.sensors[i].c_str(), dt * 100, dyaw, r.quality[i].initial_from.c_str(),
                  r.quality[i].well_constrained ? 1 : 0);
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double med_t = median(dts), med_y = median(dyaws);
  const double max_t = *std::max_element(dts.begin(), dts.end());
  const double max_y = *std::max_element(dyaws.begin(), dyaws.end());
  std::printf("sensor poses: %zu; translation median %.2f cm worst %.2f cm; yaw median %.3f deg worst %.3f deg\n",
              dts.size(), med_t * 100, max_t * 100, med_y, max_y);
  // Measured: median 0.18 cm / 0.008 deg, worst 0.63 cm / 0.080 deg (people
  // pairs of two legs only; before: 0.14 cm / 0.009 deg, worst 1.65 cm / 0.531 deg).
  EXPECT_LE(med_t, 0.005);
  EXPECT_LE(med_y, 0.05);
  EXPECT_LE(max_t, 0.015);
  EXPECT_LE(max_y, 0.2);
  EXPECT_GE(low_overlap_people, 1);  // the low-overlap layouts needed people
}

}  // namespace
}  // namespace laflector::calibration
