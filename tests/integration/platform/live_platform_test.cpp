// laflector-tracker --live on a moving platform over UDP multicast: scans and
// wheel odometry (laflector_lcm.odometry_t on ODOMETRY) in, the platform's
// pose at every scan out on PLATFORM_POSE, the sensor LOST on STATUS_ while
// the odometry is missing; and a static site's sensor that moves is ERROR
// ("sensor front is moving: declare a platform") with its scans left out.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/odometry_t.hpp>
#include <laflector_lcm/sensor_status_t.hpp>

#include "common/time.h"
#include "mrpt_module/client.h"
#include "sensors/lcm_odometry_codec.h"
#include "sensors/lcm_scan_codec.h"
#include "testing/test_util.h"
#include "tracker_app/live.h"
#include "unit/platform/robot_scene.h"

namespace laflector {
namespace {

using laflector_lcm::sensor_status_t;
const geometry::Pose2 kMount(0.25, 0.0, 0.0);

std::string udpmUrl() {
  return "udpm://239.255.76.69:" + std::to_string(9000 + getpid() % 2000) + "?ttl=0&recv_buf_size=4194304";
}

struct Received {
  std::vector<laflector_lcm::odometry_t> poses;
  std::vector<sensor_status_t> status;
  void onPose(const lcm::ReceiveBuffer*, const std::string&, const laflector_lcm::odometry_t* m) { poses.push_back(*m); }
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const sensor_status_t* m) { status.push_back(*m); }
};

/// Runs the live tracker on `site_yaml` while `publish(lcm, pump)` sends; pump() handles received messages.
template <typename Publish>
tracker_app::LiveResult runLiveWith(const std::string& site_yaml, double duration_s, Received& rx, Publish&& publish) {
  const std::string dir = testing::makeTempDir("live_platform");
  std::ofstream(dir + "/site.yaml") << site_yaml;
  tracker_app::LiveOptions o;
  o.site_path = dir + "/site.yaml";
  o.lcm_url = udpmUrl();
  o.duration_s = duration_s;
  o.status_period_s = 0.25;
  o.quiet = true;
  lcm::LCM lcm(o.lcm_url);
  EXPECT_TRUE(lcm.good());
  lcm.subscribe(sensors::kPlatformPoseChannel, &Received::onPose, &rx);
  lcm.subscribe("STATUS_front", &Received::onStatus, &rx);
  tracker_app::LiveResult result;
  std::atomic<bool> done{false};
  // The MRPT module (scan matching) is loaded here, as an app's start did
  // before it was a module: the 300 ms below are for subscribing only.
  mrpt_module::api();
  std::thread t([&] {
    result = tracker_app::runLive(o);
    done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // subscribed
  publish(lcm, [&] { while (lcm.handleTimeout(0) > 0) {} });
  while (!done) lcm.handleTimeout(20);  // receive until the tracker stops
  t.join();
  while (lcm.handleTimeout(50) > 0) {}
  std::filesystem::remove_all(dir);
  return result;
}

void publishScan(lcm::LCM& lcm, sensors::Scan s) {
  s.sensor = "front";
  const laflector_lcm::scan_t m = sensors::toLcm(s);
  lcm.publish("SCAN_front", &m);
}

TEST(LivePlatform, PosesOnPlatformPoseAndLostWithoutOdometry) {
  const auto run = platform::testscene::driveThrough(platform::testscene::furnishedRoom(), 4.5, kMount);
  Received rx;
  int64_t t_lost_from = 0;
  const auto res = runLiveWith(
      "platform: {odometry: ODOMETRY}\nsensors:\n  - name: front\n    pose: {x: 0.25, y: 0, yaw_deg: 0}\n", 6.5, rx,
      [&](lcm::LCM& lcm, auto pump) {
        const auto start = std::chrono::steady_clock::now();
        std::size_t oi = 0;
        for (std::size_t k = 0; k < run.scans.size(); ++k) {
          std::this_thread::sleep_until(start + std::chrono::duration<double>(run.t[k]));
          if (run.t[k] < 2.5) {  // odometry for the first 2.5 s only
            for (; oi < run.odometry.size() && run.odometry[oi].stamp_ns <= run.scans[k].stamp_ns; ++oi) {
              sensors::OdometrySample o = run.odometry[oi];
              o.T_odom_base = platform::testscene::robotAt(nsToSeconds(o.stamp_ns) - 1000.0);  // no drift here
              const laflector_lcm::odometry_t m = sensors::toLcm(o);
              lcm.publish(sensors::kOdometryChannel, &m);
            }
          } else if (t_lost_from == 0) {
            t_lost_from = wallUtime() + 500000;  // after the 0.25 s of extrapolation and a status period
          }
          publishScan(lcm, run.scans[k]);
          pump();
        }
      });
  std::printf("live: %lld scans, %lld odometry, %lld PLATFORM_POSE, %lld scans without a pose\n",
              static_cast<long long>(res.scans), static_cast<long long>(res.odometry_msgs),
              static_cast<long long>(rx.poses.size()), static_cast<long long>(res.no_pose_scans));
  EXPECT_EQ(res.scans, static_cast<int64_t>(run.scans.size()));
  EXPECT_GE(rx.poses.size(), 24u);
  double max_err = 0;
  for (const auto& p : rx.poses) {
    EXPECT_EQ(p.frame_id, "site");
    const geometry::Pose2 truth = platform::testscene::robotAt(static_cast<double>(p.utime) * 1e-6 - 1000.0);
    max_err = std::max(max_err, std::hypot(p.x - truth.x, p.y - truth.y));
  }
  std::printf("PLATFORM_POSE error: max %.4f m\n", max_err);
  EXPECT_LT(max_err, 0.01);
  EXPECT_GE(res.no_pose_scans, 15);
  bool ok = false, lost = false;
  for (const auto& s : rx.status) {
    ok |= s.state == sensor_status_t::STATE_OK;
    if (s.state == sensor_status_t::STATE_LOST && s.utime >= t_lost_from) {
      lost = true;
      EXPECT_NE(s.last_error.find("ODOMETRY"), std::string::npos) << s.last_error;
    }
  }
  EXPECT_TRUE(ok);
  EXPECT_TRUE(lost);
}

TEST(LivePlatform, AMovingSensorInAStaticSiteIsAnError) {
  const auto run = platform::testscene::driveThrough(platform::testscene::furnishedRoom(), 4.0, kMount);
  Received rx;
  const auto res = runLiveWith("sensors:\n  - name: front\n", 5.0, rx, [&](lcm::LCM& lcm, auto pump) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < run.scans.size(); ++k) {
      std::this_thread::sleep_until(start + std::chrono::duration<double>(run.t[k]));
      publishScan(lcm, run.scans[k]);
      pump();
    }
  });
  EXPECT_GT(res.moving_sensor_scans, 10);
  EXPECT_EQ(res.unique_tracks, 0);
  bool error = false;
  for (const auto& s : rx.status)
    if (s.state == sensor_status_t::STATE_ERROR) {
      error = true;
      EXPECT_NE(s.last_error.find("sensor front is moving: declare a platform"), std::string::npos) << s.last_error;
    }
  EXPECT_TRUE(error);
}

TEST(LivePlatform, ScanMatchingWithoutStructureIsPoorOnStatus) {
  // Scan matching alone; after 1.5 s in the room the scans see nothing (an
  // open field past the laser's range): the ego-motion is a guess, POOR on
  // STATUS_ saying since when, never OK at a made-up pose.
  auto run = platform::testscene::driveThrough(platform::testscene::furnishedRoom(), 4.0, kMount);
  for (std::size_t k = 0; k < run.scans.size(); ++k)
    if (run.t[k] >= 1.5) std::fill(run.scans[k].ranges_m.begin(), run.scans[k].ranges_m.end(), 0.0f);
  Received rx;
  int64_t t_poor_from = 0;
  runLiveWith("platform: {ego_motion: scan_matching}\nsensors:\n  - name: front\n    pose: {x: 0.25, y: 0, yaw_deg: 0}\n",
              5.0, rx, [&](lcm::LCM& lcm, auto pump) {
                const auto start = std::chrono::steady_clock::now();
                for (std::size_t k = 0; k < run.scans.size(); ++k) {
                  std::this_thread::sleep_until(start + std::chrono::duration<double>(run.t[k]));
                  if (t_poor_from == 0 && run.t[k] >= 1.5) t_poor_from = wallUtime() + 2000000;  // 1 s + a status period
                  publishScan(lcm, run.scans[k]);
                  pump();
                }
              });
  bool ok = false, poor = false;
  for (const auto& s : rx.status) {
    ok |= s.state == sensor_status_t::STATE_OK;
    if (s.state == sensor_status_t::STATE_POOR) {
      poor = true;
      EXPECT_NE(s.last_error.find("ego-motion poor since t="), std::string::npos) << s.last_error;
    }
    if (s.utime >= t_poor_from && s.utime < t_poor_from + 1000000) {
      EXPECT_NE(s.state, sensor_status_t::STATE_OK) << "OK while the scans see nothing";
    }
  }
  EXPECT_TRUE(ok);
  EXPECT_TRUE(poor);
}

}  // namespace
}  // namespace laflector
