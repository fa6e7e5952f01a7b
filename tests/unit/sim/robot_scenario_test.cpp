// The moving platform of `robot` / `robot_empty`: the route, the drive, the
// LiDARs scanning from the platform's pose, the wheel odometry's drift, and
// the outputs (gt_platform.csv, odometry.csv, map.yaml, /odom, /tf, /tf_static).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"
#include "common/skip_counter.h"
#include "common/time.h"
#include "mapping/static_map.h"
#include "sensors/byte_io.h"
#include "sensors/odometry.h"
#include "sensors/ros1_bag.h"
#include "sim/simulate.h"
#include "site/site.h"
#include "testing/test_util.h"

namespace laflector::sim {
namespace {

using Eigen::Vector2d;

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(Route, RoundedRectangleHasTheExpectedLengthAndHeadings) {
  // 11 x 6 m with 1.2 m arcs: perimeter minus (2 - pi/2) R per corner.
  const Route r({{2.5, 2.0}, {13.5, 2.0}, {13.5, 8.0}, {2.5, 8.0}}, true, 1.2);
  EXPECT_NEAR(r.length(), 34.0 - 4.0 * 1.2 * (2.0 - 0.5 * geometry::kPi), 0.01);
  // s = 0 starts the south-west arc (heading south); a quarter arc later it heads east.
  EXPECT_NEAR(r.heading(0.0), -0.5 * geometry::kPi, 1e-3);
  const double east = 1.2 * 0.5 * geometry::kPi + 1.0;
  EXPECT_NEAR(r.heading(east), 0.0, 1e-3);
  EXPECT_NEAR(r.point(east).y(), 2.0, 1e-6);
  EXPECT_NEAR(r.point(east).x(), 2.5 + 1.2 + 1.0, 1e-3);
  // Closed: wraps; left offset of an east heading is north.
  EXPECT_NEAR((r.point(east + r.length()) - r.point(east)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(r.offset(east, 0.7).y(), 2.7, 1e-6);
  // Continuous: no jump anywhere along it.
  for (double s = 0.0; s < r.length(); s += 0.01) ASSERT_LT((r.point(s + 0.01) - r.point(s)).norm(), 0.0101) << s;
  EXPECT_THROW(Route({{0, 0}}, false, 1.0), ConfigError);
}

TEST(RobotScenario, PlatformDrivesTheLoopAndStopsOnce) {
  const Scenario sc = makeScenario("robot", 2);
  const PlatformSpec& pf = sc.platform;
  ASSERT_TRUE(pf.enabled);
  ASSERT_FALSE(pf.states.empty());
  EXPECT_EQ(pf.states.front().v_mps, 0.0);  // starts at rest
  const double driven = pf.states.back().s_m - pf.states.front().s_m;
  EXPECT_GT(driven, 25.0);
  EXPECT_LT(driven, 40.0);
  double vmax = 0.0, wmax = 0.0;
  int stopped_after_start = 0;
  for (const auto& s : pf.states) {
    vmax = std::max(vmax, s.v_mps);
    wmax = std::max(wmax, std::abs(s.w_radps));
    if (s.t_s > 10.0 && s.v_mps == 0.0) ++stopped_after_start;
  }
  EXPECT_LE(vmax, 0.7 + 1e-9);
  EXPECT_LT(wmax, 0.65);  // corners slow it down
  EXPECT_GT(stopped_after_start, static_cast<int>(2.0 * pf.truth_rate_hz));  // the stop lasts >= 3 s
  // Every person stays clear of walls and furniture.
  for (const auto& p : sc.people) {
    for (double t = 0.0; t < sc.duration_s; t += 0.5) {
      const BodyParts b = p.at(t);
      if (b.present) ASSERT_GT(sc.world.clearance(b.center), 0.25) << "person " << p.id << " t " << t;
    }
  }
}

TEST(RobotScenario, ScansAreTakenFromThePlatformPose) {
  // Every return of every scan, placed with the true platform pose at its
  // stamp and the mount, lies on static structure or on a person.
  const Scenario sc = makeScenario("robot", 4);
  ASSERT_EQ(sc.sensors.size(), 2u);  // front and rear
  SimOptions opt;
  opt.duration_s = 20.0;
  const SimOutput out = simulate(sc, opt);
  const mapping::StaticMap map = worldMap(sc);
  int64_t returns = 0, explained = 0, on_people = 0;
  for (const auto& scan : out.scans) {
    const SensorSpec* spec = nullptr;
    for (const auto& s : sc.sensors) if (s.name == scan.sensor) spec = &s;
    ASSERT_TRUE(spec);
    const double t = nsToSeconds(scan.stamp_ns - sc.epoch_ns);
    const geometry::Pose2 T = sc.platform.poseAt(t) * spec->pose;
    std::vector<BodyParts> bodies;
    for (const auto& p : sc.people) bodies.push_back(p.at(t));
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      const float r = scan.ranges_m[i];
      if (!std::isfinite(r) || r <= scan.range_min_m || r >= scan.range_max_m) continue;
      ++returns;
      const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
      const Vector2d p = T * Vector2d(r * std::cos(a), r * std::sin(a));
      bool near_person = false;
      for (const auto& b : bodies) near_person = near_person || (b.present && (b.center - p).norm() < 0.45);
      if (near_person) {
        ++on_people;
        ++explained;
      } else if (map.isStatic(p) || map.rayCast(p, p + Vector2d(0.06, 0), 0.06) < 0.07 ||
                 map.rayCast(p, p - Vector2d(0.06, 0), 0.06) < 0.07 || map.rayCast(p, p + Vector2d(0, 0.06), 0.06) < 0.07 ||
                 map.rayCast(p, p - Vector2d(0, 0.06), 0.06) < 0.07) {
        ++explained;
      }
    }
  }
  ASSERT_GT(returns, 10000);
  EXPECT_GT(on_people, 1000);
  EXPECT_GT(static_cast<double>(explained), 0.995 * static_cast<double>(returns));
}

TEST(RobotScenario, OdometryDriftsLikeWheelsAndIsExactWithoutNoise) {
  Scenario sc = makeScenario("robot", 1);
  const PlatformSpec& pf = sc.platform;
  const geometry::Pose2 T_site_odom = pf.poseAt(0.0);
  auto finalError = [&](const PlatformSpec& spec, double& yaw_err_deg) {
    const auto odo = simulateOdometry(spec, 0.0, sc.duration_s, sc.epoch_ns, 7);
    const double t = nsToSeconds(odo.back().stamp_ns - sc.epoch_ns);
    const geometry::Pose2 est = T_site_odom * odo.back().T_odom_base, truth = spec.poseAt(t);
    yaw_err_deg = geometry::radToDeg(std::abs(geometry::wrapAngle(est.yaw - truth.yaw)));
    EXPECT_EQ(odo.size(), static_cast<std::size_t>(sc.duration_s * spec.odometry_rate_hz));
    return std::hypot(est.x - truth.x, est.y - truth.y);
  };
  double yaw_err = 0.0;
  const double err = finalError(pf, yaw_err);
  // Realistic wheel odometry over ~30 m: off by decimetres and degrees, not by metres.
  EXPECT_GT(err, 0.05);
  EXPECT_LT(err, 2.0);
  EXPECT_GT(yaw_err, 0.2);
  EXPECT_LT(yaw_err, 20.0);
  PlatformSpec exact = pf;
  exact.noise = OdometryNoise{};
  exact.noise.d_sigma_m_per_sqrt_m = exact.noise.yaw_sigma_rad_per_sqrt_m = 0.0;
  EXPECT_LT(finalError(exact, yaw_err), 1e-6);
  EXPECT_LT(yaw_err, 1e-6);
  PlatformSpec none = pf;
  none.odometry = false;
  EXPECT_TRUE(simulateOdometry(none, 0.0, 10.0, sc.epoch_ns, 7).empty());
}

TEST(RobotScenario, EmptyWorldHasTheDriveAndNobody) {
  const Scenario sc = makeScenario("robot_empty", 3);
  EXPECT_TRUE(sc.people.empty());
  EXPECT_TRUE(sc.platform.enabled);
  SimOptions opt;
  opt.duration_s = 5.0;
  const SimOutput out = simulate(sc, opt);
  EXPECT_TRUE(out.ground_truth.empty());
  EXPECT_EQ(out.platform_truth.size(), static_cast<std::size_t>(5.0 * sc.gt_rate_hz));
  EXPECT_EQ(out.odometry.size(), 250u);
}

TEST(RobotScenario, OutputsNameThePlatformAndItsOdometry) {
  const std::string tmp = testing::makeTempDir("robot_outputs");
  const std::string d = tmp + "/r";
  runSimulator("robot", 5, 0, d, 6.0, 0.0, {}, true);
  // gt_platform.csv: one row per ground-truth frame; it starts where the drive starts.
  const std::string gt = slurp(d + "/gt_platform.csv");
  ASSERT_EQ(gt.rfind("t,x,y,yaw_rad\n", 0), 0u);
  EXPECT_EQ(std::count(gt.begin(), gt.end(), '\n'), 1 + 6 * 15);
  const std::string odo = slurp(d + "/odometry.csv");
  ASSERT_EQ(odo.rfind("t,x,y,yaw_rad,v_mps,w_radps\n", 0), 0u);
  EXPECT_EQ(std::count(odo.begin(), odo.end(), '\n'), 1 + 6 * 50);
  // The site names the platform (its odometry on ODOMETRY, its start pose)
  // and the world's map, which loads with walls in it.
  const site::Site site = site::loadSite(d + "/site.yaml");
  EXPECT_EQ(site.map, "map.yaml");
  ASSERT_TRUE(site.platform);
  EXPECT_EQ(site.platform->odometry, "ODOMETRY");
  ASSERT_TRUE(site.platform->initial_pose);
  const Scenario sc5 = makeScenario("robot", 5);
  EXPECT_NEAR(site.platform->initial_pose->x, sc5.platform.poseAt(0.0).x, 1e-6);
  EXPECT_NEAR(site.sensors.at(1).pose->yaw, geometry::kPi, 1e-9);  // rear: its mount
  EXPECT_EQ(site::loadSite(d + "/site_bag.yaml").platform->odometry, "/odom");
  const mapping::StaticMap map = mapping::StaticMap::load(d + "/map.yaml");
  EXPECT_EQ(map.stateAt({8.0, 0.0}), mapping::CellState::kOccupied);  // south wall
  EXPECT_EQ(map.stateAt({8.0, 2.0}), mapping::CellState::kFree);      // the south corridor
  EXPECT_EQ(map.stateAt({8.0, 3.8}), mapping::CellState::kOccupied);  // the south shelf's face
#ifdef LAFLECTOR_SIM_HAVE_BAG
  // scans.bag: the scans, /odom and /tf at 50 Hz, /tf_static once with both mounts.
  sensors::detail::MappedFile file(d + "/scans.bag");
  SkipCounter skips;
  sensors::ros1::Bag bag(file.data(), file.size(), "scans.bag", skips);
  std::map<std::string, int> count;
  std::map<std::string, std::string> type;
  for (const auto& m : bag.messages()) {
    const auto& c = bag.connections().at(m.conn);
    ++count[c.topic];
    type[c.topic] = c.type;
  }
  EXPECT_EQ(count["/odom"], 300);
  EXPECT_EQ(count["/tf"], 300);
  EXPECT_EQ(count["/tf_static"], 1);
  EXPECT_EQ(count["/front/scan"], 90);
  EXPECT_EQ(count["/rear/scan"], 60);
  EXPECT_EQ(type["/odom"], "nav_msgs/Odometry");
  EXPECT_EQ(type["/tf_static"], "tf2_msgs/TFMessage");
  // The odometry reads back (the tracker's reader) from both recordings as
  // odometry.csv has it, and /tf_static gives both mounts.
  const std::string last = odo.substr(odo.rfind('\n', odo.size() - 2) + 1);
  double t = 0, cx = 0, cy = 0, cyaw = 0;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf", &t, &cx, &cy, &cyaw), 4);
  for (const auto& [file, topic] : {std::pair<std::string, std::string>{"scans.bag", "/odom"},
                                    {"scans.bag", "/tf"}, {"scans.lcmlog", "ODOMETRY"}}) {
    SCOPED_TRACE(file + " " + topic);
    sensors::OdometryReadOptions ro;
    ro.topic = topic;
    ro.quiet = true;
    const sensors::OdometryLog log = sensors::readOdometry(d + "/" + file, ro);
    ASSERT_EQ(log.samples.size(), 300u);
    const auto& o = log.samples.back();
    EXPECT_NEAR(o.T_odom_base.x, cx, 1e-6);
    EXPECT_NEAR(o.T_odom_base.y, cy, 1e-6);
    EXPECT_NEAR(o.T_odom_base.yaw, cyaw, 1e-6);
    EXPECT_NEAR(static_cast<double>(o.stamp_ns) * 1e-9, t, 1e-5);
    if (file == "scans.bag") {
      const auto rear = sensors::lookupStatic(log.static_transforms, "base_link", "rear");
      ASSERT_TRUE(rear);
      EXPECT_NEAR(rear->x, -0.30, 1e-9);
      EXPECT_NEAR(std::abs(rear->yaw), geometry::kPi, 1e-9);
    }
  }
  // Without odometry: no /odom, no /tf, and no odometry rows.
  const std::string d2 = tmp + "/none";
  runSimulator("robot", 5, 0, d2, 2.0, 0.0, {}, false);
  sensors::detail::MappedFile file2(d2 + "/scans.bag");
  sensors::ros1::Bag bag2(file2.data(), file2.size(), "scans.bag", skips);
  for (const auto& [id, c] : bag2.connections()) {
    EXPECT_NE(c.topic, "/odom");
    EXPECT_NE(c.topic, "/tf");
  }
  EXPECT_EQ(slurp(d2 + "/odometry.csv"), "t,x,y,yaw_rad,v_mps,w_radps\n");
  EXPECT_EQ(site::loadSite(d2 + "/site.yaml").platform->odometry, "");
  EXPECT_FALSE(std::filesystem::exists(d2 + "/site_bag.yaml"));
#endif
  std::filesystem::remove_all(tmp);
  // --no-odometry on a static scenario is an error naming the scenario.
  try {
    runSimulator("single", 1, 0, tmp + "/x", 1.0, 0.0, {}, false);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'single'"), std::string::npos) << e.what();
  }
}

TEST(RobotScenario, SameRunAndSeedGiveIdenticalOutputs) {
  const std::string tmp = testing::makeTempDir("robot_determinism");
  runSimulator("robot", 3, 5, tmp + "/a", 4.0);
  runSimulator("robot", 3, 5, tmp + "/b", 4.0);
  for (const char* f : {"gt_platform.csv", "odometry.csv", "gt_tracks.csv", "scans.lcmlog", "scans.bag", "map.png"}) {
    EXPECT_EQ(slurp(tmp + "/a/" + f), slurp(tmp + "/b/" + f)) << f;
  }
  runSimulator("robot", 3, 6, tmp + "/c", 4.0);
  EXPECT_NE(slurp(tmp + "/a/odometry.csv"), slurp(tmp + "/c/odometry.csv"));
  std::filesystem::remove_all(tmp);
}

}  // namespace
}  // namespace laflector::sim
