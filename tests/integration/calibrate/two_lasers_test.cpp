// The real two-laser recording (front and back lasers of a parked robot,
// opposite views, extrinsics not in the bag): calibrated, the static points
// coincide and the hand-labelled legs seen by both lasers land together.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "calibration/calibrate_job.h"
#include "two_lasers_site.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

// scan_stamp_ns -> legs (laser frame) from a label CSV.
std::map<int64_t, std::vector<Eigen::Vector2d>> loadLegs(const std::string& path) {
  std::map<int64_t, std::vector<Eigen::Vector2d>> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::string t, frame, x, y;
    if (!std::getline(ss, t, ',') || !std::getline(ss, frame, ',') || !std::getline(ss, x, ',') ||
        !std::getline(ss, y, ','))
      continue;
    out[std::stoll(t)].emplace_back(std::stod(x), std::stod(y));
  }
  return out;
}

TEST(CalibrateRealBag, TwoLasersStaticPointsAndWalkersCoincide) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/two_lasers_walkers.bag");
  LAFLECTOR_REQUIRE_DATA(front_csv, "labels/two_lasers_walkers_front_legs.csv");
  LAFLECTOR_REQUIRE_DATA(back_csv, "labels/two_lasers_walkers_back_legs.csv");
  const std::string dir = testing::makeTempDir("calibrate_two_lasers");
  const calibration::CalibrateJobOptions o = testing::twoLasersCalibration(dir, bag);
  std::ostringstream log;
  const auto job = calibration::runCalibrateJob(o, log);
  std::printf("%s", log.str().c_str());
  const auto& r = job.calibration;
  ASSERT_EQ(r.sensors.size(), 2u);
  EXPECT_TRUE(r.usable);
  const auto& qb = r.quality[1];
  std::printf("static residual RMS: front %.2f cm, back %.2f cm over %d/%d points; people pairs %d, RMS %.1f cm\n",
              r.quality[0].residual_rms_m * 100, qb.residual_rms_m * 100, r.quality[0].residual_points,
              qb.residual_points, qb.people_pairs, qb.people_rms_m * 100);
  // The static points coincide where both lasers see the same surface.
  EXPECT_LT(qb.residual_rms_m, 0.03);
  EXPECT_GT(qb.residual_points, 50);
  EXPECT_TRUE(qb.well_constrained) << qb.warning;
  // Opposite-facing lasers at the two ends of the robot.
  const geometry::Pose2 T = r.T_site_sensor[0].inverse() * r.T_site_sensor[1];
  EXPECT_GT(std::abs(geometry::radToDeg(T.yaw)), 170.0);
  EXPECT_LT(std::hypot(T.x, T.y), 1.5);

  // Labelled legs: each front leg against the back legs of the back scans
  // just before and after it (the lasers scan ~40 ms apart), in the site frame.
  const auto front = loadLegs(front_csv), back = loadLegs(back_csv);
  std::vector<double> d;
  for (const auto& [t, legs] : front) {
    auto hi = back.lower_bound(t);
    std::vector<Eigen::Vector2d> cand;
    for (auto it : {hi, hi == back.begin() ? back.end() : std::prev(hi)}) {
      if (it == back.end() || std::llabs(it->first - t) > 80000000LL) continue;
      for (const auto& b : it->second) cand.push_back(r.T_site_sensor[1] * b);
    }
    if (cand.empty()) continue;
    for (const auto& f : legs) {
      const Eigen::Vector2d p = r.T_site_sensor[0] * f;
      double best = 1e9;
      for (const auto& c : cand) best = std::min(best, (c - p).norm());
      if (best < 0.5) d.push_back(best);  // the same walker, seen by both
    }
  }
  ASSERT_GT(d.size(), 100u);
  std::sort(d.begin(), d.end());
  const double median = d[d.size() / 2];
  std::printf("labelled legs seen by both lasers: %zu; distance median %.3f m, 90th percentile %.3f m\n", d.size(),
              median, d[d.size() * 9 / 10]);
  EXPECT_LT(median, 0.10);
}

}  // namespace
}  // namespace laflector
