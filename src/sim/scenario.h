#pragma once
/// @file Simulated sensors and the built-in scenarios. A scenario is fully
/// determined by (name, run, seed): the world, the sensors and every person's
/// trajectory are made from a seed derived from all three.

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/pose2.h"
#include "sim/person.h"
#include "sim/platform.h"
#include "sim/world.h"

namespace laflector::sim {

/// How a driver writes a beam without a return.
enum class NoReturnStyle { kNaN, kInf, kZero };

/// A fault injected into one sensor's output.
struct Fault {
  enum class Kind {
    kStop,      ///< no scans at all in [t0_s, t1_s)
    kJitter,    ///< stamps in [t0_s, t1_s) get N(0, jitter_sigma_s) added (the scene is still sampled on time)
    kTruncate,  ///< in [t0_s, t1_s) each scan is cut to a random 30-90 % of its beams with probability `probability`
  };
  Kind kind = Kind::kStop;
  double t0_s = 0.0, t1_s = 0.0;  ///< scenario time [s]
  double jitter_sigma_s = 0.005;
  double probability = 0.1;
};

/// One simulated LiDAR.
struct SensorSpec {
  std::string name;                 ///< [a-z0-9_]+, also the site sensor name
  std::string topic;                ///< ROS topic; default "/<name>/scan"
  geometry::Pose2 pose;             ///< T_site_sensor; on a platform T_base_sensor (its mount)
  double fov_deg = 270.0;           ///< 360, 270, 180, ...
  double resolution_deg = 0.5;      ///< angular step between beams
  bool clockwise = false;           ///< true: angle_min = +fov/2 and a negative increment
  double range_min_m = 0.05;
  double range_max_m = 12.0;
  double range_sigma_m = 0.01;      ///< Gaussian range noise on returns
  double rate_hz = 10.0;            ///< scans per second
  double phase_s = 0.0;             ///< first scan at epoch + phase_s, 0 <= phase < 1/rate
  double mount_height_m = 0.25;     ///< leg height ~0.2-0.3, torso ~1.0-1.2
  NoReturnStyle no_return = NoReturnStyle::kInf;
  double dropout_probability = 0.0; ///< random no-return per beam
  std::vector<Fault> faults;

  int beamCount() const;
  float angleMinRad() const;
  float angleIncrementRad() const;
  bool isTorso() const { return mount_height_m >= 0.7; }
};

struct Scenario {
  std::string name;       ///< e.g. "crossing"
  int run = 1;            ///< 1..5
  uint64_t seed = 0;      ///< the seed the caller asked for
  uint64_t rng_seed = 0;  ///< derived from (name, run, seed); drives noise
  double duration_s = 40.0;
  double gt_rate_hz = 10.0;      ///< ground-truth frames per second
  int64_t epoch_ns = 1700000000LL * 1000000000LL;  ///< scenario time 0 on the scan clock
  World world;
  std::vector<SensorSpec> sensors;
  std::vector<Person> people;
  /// A moving platform carrying every sensor (robot, robot_empty); disabled
  /// for the static scenarios.
  PlatformSpec platform;
  std::string description;  ///< one line: what it tests
  /// Scenario-specific figures tests check (e.g. the crossing angle) [deg or s].
  double crossing_angle_deg = 0.0;
  /// pairs: centre-to-centre separation of the people walking side by side;
  /// closepass: the closest centre-to-centre distance of the pass [m].
  double design_distance_m = 0.0;
};

/// Built-in scenario names in docs/simulator.md order: single, two, crossing, behind,
/// multi, crowd, standing, faults, then what breaks real flows: pairs (pairs
/// walking side by side), queue (people in single file passing one sensor),
/// groups (people standing in groups for minutes among walkers), closepass
/// (two people passing 0.3 m apart), then the moving platform: robot (a
/// robot with one or two LiDARs drives through a furnished floor among
/// people) and robot_empty (the same drive with nobody there).
const std::vector<std::string>& scenarioNames();
/// "built-in scenario: single, two, ..." for the --scenario help text.
std::string scenarioHelp();
/// Throws ConfigError for an unknown name or a run outside 1..5.
Scenario makeScenario(const std::string& name, int run, uint64_t seed = 0);

/// LiDARs around the rectangle [lo, hi] as the crowd scenario places them:
/// first the corners (south-west, north-east, south-east, north-west; 0.2 m in,
/// 270 deg facing the room's diagonal), then the middles of the walls (south,
/// north, west, east; 0.15 m in, 180 deg facing in); 0.5 deg, 15 Hz, leg
/// height 0.25 m, staggered phases and mixed no-return conventions.
/// Names are `<prefix>_sw`, ... Throws ConfigError unless 1 <= n <= 8.
std::vector<SensorSpec> perimeterSensors(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, int n,
                                         const std::string& prefix, double range_max_m = 30.0);

/// A person with a random body, gait phase and sway (the scenarios' draw),
/// deterministic given `seed`.
Person makeRandomPerson(int64_t id, uint64_t seed);

/// Crossing angle of `crossing` run k (1..5): 180, 180, 120, 90, 60 degrees.
double crossingAngleDeg(int run);

}  // namespace laflector::sim
