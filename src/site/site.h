#pragma once
/// @file The site file: which sensors a site has, where they are, and the
/// named zones and counting lines analytics use.
///
/// Minimal form written by outside tools (accepted as is):
///   sensors:
///     - name: lidar_a                          # unique, [a-z0-9_]+
///       topic: /lidar_a/scan                   # default /<name>/scan
///       pose: {x: 1.0, y: 2.0, yaw_deg: 30.0}  # may be absent until calibrated
/// Unknown keys are a ConfigError naming the key and the file.
///
/// Sensors on a moving body (a robot) add `platform:` (`platform: {}` is
/// valid); each sensor's `pose:` is then its mount on the platform
/// (T_platform_sensor) and the platform's pose in the site comes from its
/// odometry, scan matching or localization (src/platform, docs/platform.md):
///   platform:
///     odometry: /odom                          # nav_msgs/Odometry topic, /tf, or LCM channel ODOMETRY
///     initial_pose: {x: 0, y: 0, yaw_deg: 0}   # platform in the site at the first pose

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/pose2.h"

namespace laflector::site {

enum class MountHeight { kLeg, kTorso };

struct SensorConfig {
  std::string name;                        ///< unique, [a-z0-9_]+
  std::string topic;                       ///< ROS topic; default "/<name>/scan"
  std::string channel;                     ///< LCM channel; default "SCAN_<name>"
  std::optional<geometry::Pose2> pose;     ///< T_site_sensor; absent until calibrated
  MountHeight mount = MountHeight::kLeg;   ///< scan plane height class
  double mount_height_m = 0.0;             ///< 0 = unknown
  std::string driver_ini;                  ///< MRPT hwdrivers .ini for live use (optional)
  std::string driver_section;              ///< section in driver_ini

  geometry::Pose2 poseOrIdentity() const { return pose.value_or(geometry::Pose2()); }
  /// "DETECTIONS_<name>" / "STATUS_<name>".
  std::string detectionsChannel() const { return "DETECTIONS_" + name; }
  std::string statusChannel() const { return "STATUS_" + name; }
};

struct Zone {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;  ///< site frame [m], closed implicitly
};

/// A counting line from a to b; crossing it from its right to its left side
/// (looking from a to b) is an entry, the other way an exit.
struct CountingLine {
  std::string name;
  Eigen::Vector2d a{0, 0}, b{0, 0};
};

/// Where a platform's pose in the site comes from (`platform: {ego_motion: ...}`).
enum class EgoMotion {
  kParked,        ///< "parked": it does not move (at initial_pose)
  kOdometry,      ///< "odometry": wheel odometry interpolated to each scan
  kScanMatching,  ///< "scan_matching": ICP against a local map of recent scans, odometry as prior when given
  kMap,           ///< "map": localization in the site's `map:` (odometry or scan matching as the motion)
};
/// "parked", "odometry", "scan_matching", "map".
std::string egoMotionName(EgoMotion m);

/// The moving body the sensors are mounted on (site key `platform:`).
struct PlatformConfig {
  /// Where its odometry comes from: a nav_msgs/Odometry topic of a ROS bag,
  /// `/tf` (tf2_msgs/TFMessage, odom_frame -> base_frame), the label of an
  /// MRPT rawlog's CObservationOdometry, or an LCM channel of
  /// laflector_lcm.odometry_t. Empty: no odometry.
  std::string odometry;
  std::string odom_frame = "odom";  ///< parent frame of the odometry in /tf
  /// The platform's frame (the odometry's child frame, e.g. base_link);
  /// empty: the odometry's own child_frame_id.
  std::string base_frame;
  /// The platform's pose in the site frame at the first pose the odometry
  /// gives; absent: the site frame is the odometry frame.
  std::optional<geometry::Pose2> initial_pose;
  /// Default: odometry when `odometry` is given, else parked.
  EgoMotion ego_motion = EgoMotion::kParked;
  bool moves() const { return ego_motion != EgoMotion::kParked; }
};

struct Site {
  std::string name;                ///< defaults to the file's stem
  std::string map;                 ///< optional static map (.gridmap.gz or map.yaml), relative to the file
  /// Optional empty-site reference: a folder of background_<sensor>.yaml
  /// (laflector-map --reference), relative to the file. The tracker and the
  /// view find people in front of it however long they stand.
  std::string reference;
  std::vector<SensorConfig> sensors;
  /// Present: the sensors ride on one moving platform and SensorConfig::pose
  /// is each one's mount on it (T_platform_sensor).
  std::optional<PlatformConfig> platform;
  std::vector<Zone> zones;
  std::vector<CountingLine> lines;
  std::string source_path;         ///< where it was loaded from (for messages and relative paths)

  const SensorConfig* findByName(const std::string& name) const;
  /// Topic match ignores a missing/extra leading slash.
  const SensorConfig* findByTopic(const std::string& topic) const;
  const SensorConfig* findByChannel(const std::string& channel) const;
  bool allPosesKnown() const;
  bool hasPlatform() const { return platform.has_value(); }
};

/// The site's `reference:` folder resolved against the site file's folder
/// (absolute paths as given); empty when the site names none.
std::string referenceDir(const Site& site);

/// Site-frame pose of every sensor, in site order (identity where the site
/// has none). With a platform: each sensor's mount on it (T_platform_sensor).
std::vector<geometry::Pose2> sensorPoses(const Site& site);

/// Loads and validates a site file; throws ConfigError naming the file and key.
Site loadSite(const std::string& path);
/// Parses from a string (tests); `where` names it in messages.
Site parseSite(const std::string& yaml_text, const std::string& where);
/// Writes a site file that loadSite() reads back identically.
void saveSite(const Site& site, const std::string& path);
std::string siteToYaml(const Site& site);

/// Turns a ROS topic into a sensor name: slashes to underscores, trimmed,
/// lower-cased, other characters to '_' (e.g. "/front/scan" -> "front_scan").
std::string sensorNameFromTopic(const std::string& topic);
bool isValidSensorName(const std::string& name);

}  // namespace laflector::site
