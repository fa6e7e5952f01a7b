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

struct Site {
  std::string name;                ///< defaults to the file's stem
  std::string map;                 ///< optional static map (.gridmap.gz or map.yaml), relative to the file
  /// Optional empty-site reference: a folder of background_<sensor>.yaml
  /// (laflector-map --reference), relative to the file. The tracker and the
  /// view find people in front of it however long they stand.
  std::string reference;
  std::vector<SensorConfig> sensors;
  std::vector<Zone> zones;
  std::vector<CountingLine> lines;
  std::string source_path;         ///< where it was loaded from (for messages and relative paths)

  const SensorConfig* findByName(const std::string& name) const;
  /// Topic match ignores a missing/extra leading slash.
  const SensorConfig* findByTopic(const std::string& topic) const;
  const SensorConfig* findByChannel(const std::string& channel) const;
  bool allPosesKnown() const;
};

/// The site's `reference:` folder resolved against the site file's folder
/// (absolute paths as given); empty when the site names none.
std::string referenceDir(const Site& site);

/// Site-frame pose of every sensor, in site order (identity where the site has none).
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
