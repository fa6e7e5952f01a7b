// Bump detection and recalibration on real scans: the two-laser bag
// (../shared/data/ros1/two_lasers_walkers.bag), calibrated from its first
// 25 s. Untouched, neither laser is flagged while 2-3 people walk past. Then
// the back laser is turned by 3 degrees from t = 30 s on (its beams shifted
// by 6, an exact rotation of the real scans): it alone is flagged, and
// recalibrated in place to the calibrated pose turned by 3 degrees.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "calibration/calibrate_job.h"
#include "../calibrate/two_lasers_site.h"
#include "sensors/ros1_bag_writer.h"
#include "sensors/scan_source.h"
#include "site/site.h"
#include "testing/test_util.h"
#include "tracker_app/offline.h"

namespace laflector {
namespace {

using geometry::Pose2;

constexpr double kTurnT = 30.0;  // seconds after the first scan
constexpr double kTurnDeg = 3.0;

TEST(BumpRealBag, TurnedLaserIsFlaggedAndRecalibratedUntouchedOnesAreNot) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/two_lasers_walkers.bag");
  const std::string dir = testing::makeTempDir("bump_real");
  calibration::CalibrateJobOptions c = testing::twoLasersCalibration(dir, bag);
  c.max_duration_s = 25.0;
  std::ostringstream log;
  const auto cal = calibration::runCalibrateJob(c, log);
  const Pose2 back = *cal.site.findByName("back_laser")->pose;

  // The same recording with the back laser turned by +3 deg from kTurnT on:
  // new beam i sees what old beam i + turn / increment saw.
  int64_t t0 = -1;
  {
    sensors::SourceOptions so;
    so.quiet = true;
    auto src = sensors::openRecording(bag, so);
    sensors::Ros1BagWriter out(dir + "/turned.bag");
    sensors::Scan s;
    while (src->next(s)) {
      if (t0 < 0) t0 = s.stamp_ns;
      if (s.topic == "back_laser_link" && s.stamp_ns - t0 >= static_cast<int64_t>(kTurnT * 1e9)) {
        const long shift = std::lround(geometry::degToRad(kTurnDeg) / s.angle_increment_rad);
        std::vector<float> r(s.ranges_m.size(), std::numeric_limits<float>::quiet_NaN());
        for (long i = 0; i < static_cast<long>(r.size()); ++i) {
          const long j = i + shift;
          if (j >= 0 && j < static_cast<long>(r.size())) r[static_cast<std::size_t>(i)] = s.ranges_m[static_cast<std::size_t>(j)];
        }
        s.ranges_m = r;
        s.intensities.clear();
      }
      out.write(s.topic, s, s.sensor.empty() ? s.topic : s.sensor);
    }
    out.close();
  }

  // Outputs go to this test's folder only (never beside the recording: ../shared is read-only).
  auto track = [&](const std::string& input, bool recal) {
    tracker_app::OfflineOptions o;
    o.site_path = c.out_path;
    o.input = input;
    o.tracks_csv = dir + "/" + std::filesystem::path(input).filename().string() + (recal ? ".recal" : "") + ".tracks.csv";
    o.auto_recalibrate = recal;
    o.progress = false;
    o.quiet = true;
    return tracker_app::runOfflineFile(o);
  };
  const auto plain = track(bag, false);
  for (const auto& s : plain.sensors) {
    std::printf("untouched %-11s mismatch mean %.3f max %.3f\n", s.name.c_str(), s.mismatch_mean, s.mismatch_max);
    EXPECT_GE(s.mismatch_max, 0.0) << s.name;
    EXPECT_LT(s.mismatch_max, 0.1) << s.name;
    EXPECT_EQ(s.bump_excluded, 0) << s.name;
  }
  EXPECT_TRUE(plain.bump_events.empty());

  const auto turned = track(dir + "/turned.bag", true);
  ASSERT_EQ(turned.bump_events.size(), 2u);
  const auto& b = turned.bump_events[0];
  const auto& r = turned.bump_events[1];
  EXPECT_EQ(b.sensor_name, "back_laser");
  EXPECT_EQ(b.kind, calibration::BumpEvent::Kind::kBumped);
  const double after = (b.stamp_ns - t0) * 1e-9 - kTurnT;
  EXPECT_GE(after, 3.0);
  EXPECT_LE(after, 6.0);
  ASSERT_EQ(r.kind, calibration::BumpEvent::Kind::kRecalibrated);
  const Pose2 want = back * Pose2(0, 0, geometry::degToRad(kTurnDeg));
  const double err_m = std::hypot(r.new_pose.x - want.x, r.new_pose.y - want.y);
  const double err_deg = std::abs(geometry::radToDeg(geometry::wrapAngle(r.new_pose.yaw - want.yaw)));
  std::printf("turned back_laser: mismatch %.3f, BUMPED %.2f s after the turn; recalibrated: %.2f cm, %.3f deg from "
              "the calibrated pose turned by %.1f deg (residual %.2f cm)\n",
              b.mismatch, after, err_m * 100, err_deg, kTurnDeg, r.residual_rms_m * 100);
  EXPECT_GT(b.mismatch, calibration::BumpCheckOptions{}.threshold);
  EXPECT_LT(err_m, 0.02);
  EXPECT_LT(err_deg, 0.3);
  for (const auto& s : turned.sensors)
    if (s.name == "front_laser") {
      EXPECT_LT(s.mismatch_max, 0.1);
    }
}

}  // namespace
}  // namespace laflector
