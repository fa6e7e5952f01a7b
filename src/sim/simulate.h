#pragma once
/// @file Runs a scenario: every sensor's scans in time order, the ground truth
/// at the ground-truth rate, and the true site file; writes them to a folder.
///
/// Clock: scenario time 0 is Scenario::epoch_ns (1700000000 s after the UNIX
/// epoch by default). Scan::stamp_ns = header_stamp_ns = epoch + the scan's
/// acquisition time (+ jitter when a kJitter fault adds it); record_stamp_ns
/// is the true acquisition time (what a recorder would see).
/// Ground-truth frame k is at epoch + k / gt_rate_hz; its CSV `t` is the same
/// clock in seconds (stamp_ns * 1e-9).

#include <cstdint>
#include <string>
#include <vector>

#include "mapping/static_map.h"
#include "sensors/scan.h"
#include "sim/scenario.h"
#include "site/site.h"

namespace laflector::sim {

/// A sensor knocked to another pose mid-recording: from scenario time t_s on
/// it scans from T_site_sensor * delta (delta in its own frame), while the
/// site file keeps the pose it had.
struct SensorBump {
  std::string sensor;
  double t_s = 0.0;       ///< scenario time (after any lead-in) [s]
  geometry::Pose2 delta;  ///< T_before_after
};

/// Parses "SENSOR,T_S,DX_M,DY_M,DYAW_DEG" (laflector-sim --bump); throws ConfigError.
SensorBump parseSensorBump(const std::string& text);

struct SimOptions {
  double duration_s = 0.0;       ///< 0 = the scenario's own duration
  /// Seconds of empty scene (no people) before the scenario starts, e.g. for
  /// a background model to learn from; everything else (people, faults) moves
  /// later by this much. Scans and ground-truth frames run from epoch over
  /// lead_in_s + duration.
  double lead_in_s = 0.0;
  bool write_bag = true;         ///< writeOutputs(): also DIR/scans.bag
  bool write_lcmlog = true;      ///< writeOutputs(): DIR/scans.lcmlog
  /// runSimulator()/runTrajectories(): also DIR/empty_scans.lcmlog, this many
  /// seconds of the same world and sensors with nobody in it, stamped just
  /// before the scene (the empty-site reference); 0 = none.
  double empty_s = 10.0;
  /// Sensors bumped mid-recording (at most one bump per sensor); each must
  /// name a scenario sensor (ConfigError otherwise).
  std::vector<SensorBump> bumps;
  /// A scenario with a platform: simulate its wheel odometry (false:
  /// laflector-sim --no-odometry, a robot that reports none).
  bool odometry = true;
  /// The odometry reports the true motion (no bias, noise or slips:
  /// laflector-sim --exact-odometry), to tell detection and tracking errors
  /// from the platform pose's.
  bool exact_odometry = false;
};

/// The platform's true pose at one ground-truth frame.
struct PlatformTruthRow {
  int64_t stamp_ns = 0;   ///< frame time on the scan clock
  geometry::Pose2 pose;   ///< T_site_base
};

/// One person in one ground-truth frame.
struct GroundTruthRow {
  int64_t stamp_ns = 0;   ///< frame time on the scan clock
  int64_t person_id = 0;
  double x = 0.0, y = 0.0;    ///< body centre, site frame [m]
  double vx = 0.0, vy = 0.0;  ///< [m/s]
  int64_t group = 0;          ///< people walking together share it (0: alone)
  bool sitting = false;       ///< seated: in no scan plane
  int hits = 0;               ///< beams hitting this person in each sensor's scan nearest to the frame (within half its period), summed
  bool visible() const { return hits > 0; }
  double t() const { return static_cast<double>(stamp_ns) * 1e-9; }
};

struct SimOutput {
  Scenario scenario;
  site::Site site;                        ///< the true site (sensor names, topics, poses, zones, door line)
  /// The true site after every bump (same as `site` without bumps).
  site::Site site_bumped;
  std::vector<sensors::Scan> scans;       ///< all sensors, sorted by (stamp_ns, sensor index)
  std::vector<GroundTruthRow> ground_truth;  ///< sorted by (stamp_ns, person_id)
  /// Per scan (same index as `scans`): person ids hit by at least one beam.
  std::vector<std::vector<int64_t>> scan_hits;
  /// With a platform: its true pose at every ground-truth frame, and its wheel
  /// odometry (T_odom_base, odom = the pose at scenario time 0; empty
  /// without odometry).
  std::vector<PlatformTruthRow> platform_truth;
  std::vector<sensors::OdometrySample> odometry;
};

/// Simulates the whole scenario (deterministic; no I/O).
SimOutput simulate(const Scenario& scenario, const SimOptions& options = {});

/// One scan of sensor `sensor_index` at scenario time t_s (no faults, no
/// dropouts; noise per the sensor). `hits` receives ids of people hit.
sensors::Scan simulateScan(const Scenario& scenario, std::size_t sensor_index, double t_s,
                           uint64_t noise_seed, std::vector<int64_t>* hits = nullptr);

/// The true site file of a scenario: sensors (topics, poses, mount), every
/// world zone plus a `room` zone, and one counting line per door.
site::Site makeSite(const Scenario& scenario);

/// Writes DIR/scans.lcmlog (SCAN_<name> and GROUND_TRUTH), DIR/scans.bag,
/// DIR/gt_tracks.csv, DIR/site.yaml and DIR/world.yaml (and, with bumps,
/// DIR/site_bumped.yaml: the true poses after them); creates DIR. With a
/// platform also DIR/gt_platform.csv, DIR/odometry.csv, DIR/map.yaml +
/// map.png (the site's `map:`), and in scans.bag /odom (nav_msgs/Odometry),
/// /tf (odom -> base_link) at the odometry rate and /tf_static (base_link ->
/// each sensor's frame = its name) before the first scan.
void writeOutputs(const SimOutput& out, const std::string& dir, const SimOptions& options = {});
/// The same world and sensors with nobody in it for `seconds`, stamped in
/// [epoch - seconds, epoch) (before the scene), with other noise; faults and
/// bumps are left out. Its scans are what an empty-site recording gives.
SimOutput simulateEmpty(const Scenario& scenario, double seconds);
/// gt_platform.csv: header `t,x,y,yaw_rad`, the platform's true pose (site frame) per ground-truth frame.
std::string platformTruthCsv(const std::vector<PlatformTruthRow>& rows);
/// odometry.csv: header `t,x,y,yaw_rad,v_mps,w_radps`, the wheel odometry as reported (odom frame).
std::string odometryCsv(const std::vector<sensors::OdometrySample>& rows);
/// The world's occupancy map in the lowest sensor's scan plane (occupied:
/// walls and what stands in the plane; free: inside the walls' bounds;
/// unknown around them), as written to DIR/map.yaml for a platform scenario.
mapping::StaticMap worldMap(const Scenario& scenario, double resolution_m = 0.05);
/// Writes the scans (SCAN_<name>) and ground truth (GROUND_TRUTH) of `out` as an LCM log.
void writeScanLog(const SimOutput& out, const std::string& path);
/// The gt CSV text: header `t,person_id,x,y,vx,vy,sitting,visible,hits`,
/// plus `group` when some person walks in a group.
std::string groundTruthCsv(const std::vector<GroundTruthRow>& rows);

/// What the app does: makeScenario + simulate + writeOutputs (+ the empty
/// recording). Returns a one-line summary.
std::string runSimulator(const std::string& scenario, int run, uint64_t seed, const std::string& out_dir,
                         double duration_s = 0.0, double lead_in_s = 0.0,
                         const std::vector<SensorBump>& bumps = {}, bool odometry = true,
                         bool exact_odometry = false);

/// laflector-sim --trajectories FILE [--window START,DUR] [--sensors N]
/// [--seed S]: reads FILE (sim/trajectories.h), simulates the window (the
/// densest 60 s when `window` is empty) and writes the outputs and the empty
/// recording. Returns a one-line summary naming the window.
std::string runTrajectories(const std::string& file, const std::string& window, int sensors, uint64_t seed,
                            const std::string& out_dir, double lead_in_s = 0.0,
                            const std::vector<SensorBump>& bumps = {});

}  // namespace laflector::sim
