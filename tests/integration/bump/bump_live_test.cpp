// laflector-tracker live over UDP multicast: a simulated site whose sensor
// lab_se is knocked by 10 cm / 3 deg at t = 15 s is replayed (4x real time)
// on SCAN_<name>; the STATUS_<name> messages carry the real
// background_mismatch and STATE_BUMPED for lab_se only, and with
// --auto-recalibrate the sensor is recalibrated in place and OK again.

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/sensor_status_t.hpp>

#include "calibration/calibrate_job.h"
#include "mrpt_module/client.h"
#include "node/node_app.h"
#include "sensors/lcm_scan_codec.h"
#include "sim/simulate.h"
#include "site/site.h"
#include "testing/test_util.h"
#include "tracker_app/live.h"

namespace laflector {
namespace {

using geometry::Pose2;
using laflector_lcm::sensor_status_t;

constexpr double kBumpT = 15.0;
constexpr double kSpeed = 4.0;
const double kThreshold = calibration::BumpCheckOptions{}.threshold;

struct StatusRow {
  std::string sensor;
  int state = 0;
  double mismatch = -1;
  double scene_t = 0;  // scenario time of the newest scan published when it arrived [s]
  std::string last_error;
  int64_t scans_total = 0;
};

struct StatusSink {
  std::vector<StatusRow>* rows;
  const double* scene_t;
  void onStatus(const lcm::ReceiveBuffer*, const std::string&, const sensor_status_t* m) {
    rows->push_back({m->sensor, m->state, m->background_mismatch, *scene_t, m->last_error, m->scans_total});
  }
};

struct LiveRun {
  std::vector<StatusRow> status;
  tracker_app::LiveResult result;
};

class BumpLive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = testing::makeTempDir("bump_live");
    sim::SimOptions so;
    so.duration_s = 40.0;
    so.bumps.push_back({"lab_se", kBumpT, Pose2(0.10, 0.0, geometry::degToRad(3.0))});
    so.write_bag = false;
    out_ = new sim::SimOutput(sim::simulate(sim::makeScenario("multi", 1), so));
    sim::writeOutputs(*out_, dir_ + "/sim", so);
    calibration::CalibrateJobOptions c;
    c.site_path = dir_ + "/sim/site.yaml";
    c.input_path = dir_ + "/sim/scans.lcmlog";
    c.out_path = dir_ + "/cal/site.yaml";
    c.max_duration_s = 12.0;
    std::ostringstream log;
    calibration::runCalibrateJob(c, log);
  }
  static void TearDownTestSuite() { delete out_; }

  // Replays the simulated scans on `url` while the tracker runs live on it.
  static LiveRun run(bool auto_recalibrate, int port_offset) {
    const std::string url = "udpm://239.255.76.67:" + std::to_string(7000 + (getpid() + port_offset) % 2000) +
                            "?ttl=0&recv_buf_size=4194304";
    tracker_app::LiveOptions o;
    o.site_path = dir_ + "/cal/site.yaml";
    o.lcm_url = url;
    o.status_period_s = 0.25;  // one status per scene second at 4x
    o.auto_recalibrate = auto_recalibrate;
    o.quiet = true;
    LiveRun r;
    std::atomic<bool> stop{false};
    mrpt_module::api();  // loaded before the tracker starts, as an app's start did (the 300 ms are for subscribing)
    std::thread tracker([&] { r.result = tracker_app::runLive(o, &stop); });
    lcm::LCM lc(url);
    EXPECT_TRUE(lc.good());
    double scene_t = -1;
    StatusSink sink{&r.status, &scene_t};
    lc.subscribe("STATUS_.*", &StatusSink::onStatus, &sink);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the tracker subscribes
    const auto wall0 = std::chrono::steady_clock::now();
    auto pump_until = [&](std::chrono::steady_clock::time_point t) {
      while (std::chrono::steady_clock::now() < t) {
        const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t - std::chrono::steady_clock::now());
        lc.handleTimeout(static_cast<int>(std::max<int64_t>(1, ms.count())));
      }
    };
    for (const auto& s : out_->scans) {
      const double t = (s.stamp_ns - out_->scenario.epoch_ns) * 1e-9;
      pump_until(wall0 + std::chrono::microseconds(static_cast<int64_t>(t / kSpeed * 1e6)));
      const auto m = sensors::toLcm(s);
      lc.publish("SCAN_" + s.sensor, &m);
      scene_t = t;
    }
    pump_until(std::chrono::steady_clock::now() + std::chrono::milliseconds(800));
    stop = true;
    tracker.join();
    return r;
  }
  static std::string dir_;
  static sim::SimOutput* out_;
};
std::string BumpLive::dir_;
sim::SimOutput* BumpLive::out_ = nullptr;

TEST_F(BumpLive, StatusCarriesTheMismatchAndBumpedForTheBumpedSensorOnly) {
  const LiveRun r = run(false, 0);
  std::map<std::string, double> max_before, max_after;
  std::map<std::string, int> bumped, with_value;
  double first_bumped_t = -1;
  for (const auto& s : r.status) {
    if (s.mismatch >= 0) ++with_value[s.sensor];
    auto& mx = s.scene_t < kBumpT ? max_before[s.sensor] : max_after[s.sensor];
    mx = std::max(mx, s.mismatch);
    if (s.state == sensor_status_t::STATE_BUMPED) {
      ++bumped[s.sensor];
      if (s.sensor == "lab_se" && first_bumped_t < 0) {
        first_bumped_t = s.scene_t;
        EXPECT_NE(s.last_error.find("BUMPED"), std::string::npos) << s.last_error;
      }
    }
  }
  for (const std::string name : {"lab_sw", "lab_ne", "lab_se", "lab_torso"}) {
    std::printf("%-10s STATUS: %d with a mismatch, max %.3f before the bump, %.3f after; %d BUMPED\n", name.c_str(),
                with_value[name], max_before[name], max_after[name], bumped[name]);
    EXPECT_GT(with_value[name], 20) << name;
    EXPECT_LT(max_before[name], kThreshold) << name;
    if (name == "lab_se") {
      EXPECT_GT(max_after[name], kThreshold);
      EXPECT_GT(bumped[name], 5);
    } else {
      EXPECT_LT(max_after[name], kThreshold) << name;
      EXPECT_EQ(bumped[name], 0) << name;
    }
  }
  std::printf("first STATUS_lab_se BUMPED at scene t = %.2f s (bump at %.1f s)\n", first_bumped_t, kBumpT);
  EXPECT_GT(first_bumped_t, kBumpT + 2.5);
  EXPECT_LT(first_bumped_t, kBumpT + 8.0);
  EXPECT_GT(r.result.tracks_published, 500);
}

TEST_F(BumpLive, AutoRecalibrationPutsTheSensorBackWithItsNewPose) {
  const LiveRun r = run(true, 1000);
  const calibration::BumpEvent* recal = nullptr;
  for (const auto& e : r.result.bump_events)
    if (e.kind == calibration::BumpEvent::Kind::kRecalibrated) recal = &e;
  ASSERT_NE(recal, nullptr);
  const Pose2 t = *out_->site_bumped.findByName("lab_se")->pose;
  const double err_m = std::hypot(recal->new_pose.x - t.x, recal->new_pose.y - t.y);
  const double err_deg = std::abs(geometry::radToDeg(geometry::wrapAngle(recal->new_pose.yaw - t.yaw)));
  const double recal_t = (recal->stamp_ns - out_->scenario.epoch_ns) * 1e-9;
  std::printf("live recalibration at scene t = %.2f s: error %.2f cm, %.3f deg\n", recal_t, err_m * 100, err_deg);
  EXPECT_LT(err_m, 0.02);
  EXPECT_LT(err_deg, 0.3);
  // Its STATUS is OK again, with a small mismatch, from a second after it on.
  int ok_after = 0, bumped_after = 0;
  double max_after = -1;
  for (const auto& s : r.status) {
    if (s.sensor != "lab_se" || s.scene_t < recal_t + 1.0) continue;
    ok_after += s.state == sensor_status_t::STATE_OK;
    bumped_after += s.state == sensor_status_t::STATE_BUMPED;
    max_after = std::max(max_after, s.mismatch);
  }
  std::printf("after it: %d OK, %d BUMPED, max mismatch %.3f\n", ok_after, bumped_after, max_after);
  EXPECT_GT(ok_after, 5);
  EXPECT_EQ(bumped_after, 0);
  EXPECT_LT(max_after, 0.1);
}

TEST_F(BumpLive, NodeStatusCarriesTheMismatchOfItsOwnSensor) {
  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(7000 + (getpid() + 500) % 2000) + "?ttl=0&recv_buf_size=4194304";
  lcm::LCM lc(url);
  ASSERT_TRUE(lc.good());
  std::vector<StatusRow> rows;
  double unused = 0;
  StatusSink sink{&rows, &unused};
  lc.subscribe("STATUS_.*", &StatusSink::onStatus, &sink);
  std::atomic<bool> done{false};
  auto node = [&](const std::string& sensor) {
    node::NodeAppOptions o;
    o.node.sensor = sensor;
    o.node.lcm_url = url;
    o.node.speed = kSpeed;
    o.node.status_period_s = 0.25;
    o.node.quiet = true;
    o.input = dir_ + "/sim/scans.lcmlog";
    o.topic = "SCAN_" + sensor;
    o.bump_reference = dir_ + "/cal/background_" + sensor + ".yaml";
    node::runNodeApp(o);
  };
  std::thread se([&] { node("lab_se"); });
  std::thread ne([&] { node("lab_ne"); });
  std::thread wait([&] {
    se.join();
    ne.join();
    done = true;
  });
  while (!done) lc.handleTimeout(50);
  wait.join();
  // Scene time of the newest scan a status counted.
  std::map<std::string, std::vector<double>> stamps;
  for (const auto& s : out_->scans) stamps[s.sensor].push_back((s.stamp_ns - out_->scenario.epoch_ns) * 1e-9);
  std::map<std::string, double> max_before, max_after;
  std::map<std::string, int> bumped, with_value;
  double first_bumped_t = -1;
  for (const auto& s : rows) {
    const int64_t n = s.scans_total;
    if (n <= 0 || n > static_cast<int64_t>(stamps[s.sensor].size())) continue;
    const double t = stamps[s.sensor][static_cast<std::size_t>(n - 1)];
    if (s.mismatch >= 0) ++with_value[s.sensor];
    auto& mx = t < kBumpT ? max_before[s.sensor] : max_after[s.sensor];
    mx = std::max(mx, s.mismatch);
    if (s.state == sensor_status_t::STATE_BUMPED) {
      ++bumped[s.sensor];
      if (first_bumped_t < 0 && s.sensor == "lab_se") first_bumped_t = t;
    }
  }
  for (const std::string name : {"lab_se", "lab_ne"}) {
    std::printf("laflector-node %-7s STATUS: %d with a mismatch, max %.3f before the bump, %.3f after; %d BUMPED\n",
                name.c_str(), with_value[name], max_before[name], max_after[name], bumped[name]);
    EXPECT_GT(with_value[name], 20) << name;
    EXPECT_LT(max_before[name], kThreshold) << name;
  }
  EXPECT_GT(max_after["lab_se"], kThreshold);
  EXPECT_GT(bumped["lab_se"], 5);
  EXPECT_LT(max_after["lab_ne"], kThreshold);
  EXPECT_EQ(bumped["lab_ne"], 0);
  std::printf("laflector-node: first BUMPED at scene t = %.2f s\n", first_bumped_t);
  EXPECT_GT(first_bumped_t, kBumpT + 2.5);
  EXPECT_LT(first_bumped_t, kBumpT + 8.0);
}

}  // namespace
}  // namespace laflector
