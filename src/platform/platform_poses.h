#pragma once
/// @file A site's sensors placed on its platform scan by scan, the mounts
/// resolved from the site file or the recording's static transforms, and
/// the platform poses CSV (`--platform-poses-csv`).

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platform/map_localizer.h"
#include "platform/pose_provider.h"
#include "platform/scan_matcher.h"
#include "sensors/odometry.h"
#include "site/site.h"

namespace laflector::platform {

/// Each sensor's mount on the platform (T_platform_sensor), in site order:
/// its `pose:` when the site gives one, else the recording's static
/// transforms from the platform frame (platform.base_frame, else the
/// odometry's child frame, else base_link) to the frame_id of the sensor's
/// scans, else identity. `notes` (optional) gets one line per sensor whose
/// mount did not come from the site file.
std::vector<geometry::Pose2> resolveMounts(const site::Site& site, const sensors::OdometryLog& log,
                                           std::vector<std::string>* notes = nullptr);

/// The platform frame the recording's odometry names (platform.base_frame,
/// else the first sample's child frame, else "base_link").
std::string platformFrame(const site::Site& site, const sensors::OdometryLog& log);

/// Options of the recording's pose provider (the `platform:` key decides which).
struct PlatformRunOptions {
  OdometryInterpolationOptions odometry;
  ScanMatchingOptions scan_matching;
  MapLocalizationOptions localization;
};

/// The pose provider for an offline run over a recording whose odometry
/// (possibly none) is in `log`, as the site's platform.ego_motion says:
/// parked at platform.initial_pose, the odometry interpolated, or scan
/// matching (with the odometry as its prior when the site names one), or
/// localization in the site's `map:` (motion from the odometry, else scan
/// matching; a global search when the site gives no initial_pose).
std::unique_ptr<PoseProvider> makeRecordingProvider(const site::Site& site, const sensors::OdometryLog& log,
                                                    const PlatformRunOptions& options = {});

/// Places the sensors per scan: T_site_sensor = T_site_platform(stamp) * mount.
class PlatformPoser {
 public:
  PlatformPoser(std::vector<geometry::Pose2> mounts, std::unique_ptr<PoseProvider> provider);
  /// Feeds the scan to the provider; the sensor's site pose at the scan's
  /// stamp, nullopt when the platform has no usable pose then (counted in
  /// noPose()).
  std::optional<geometry::Pose2> place(int sensor, const sensors::Scan& scan);
  /// The platform pose of the last place() call.
  const PlatformPose& last() const { return last_; }
  const std::vector<geometry::Pose2>& mounts() const { return mounts_; }
  PoseProvider& provider() { return *provider_; }
  int64_t noPose() const { return no_pose_; }
  int64_t placed() const { return placed_; }

 private:
  std::vector<geometry::Pose2> mounts_;
  std::unique_ptr<PoseProvider> provider_;
  PlatformPose last_;
  int64_t no_pose_ = 0, placed_ = 0;
};

/// Watches the ego-motion's state scan by scan: when it turns poor
/// (PoseStatus::kPoor: no trusted scan match, the pose is the motion prior's
/// guess) and when it is measured again, for stderr, STATUS_ and the summary.
class EgoMotionWatch {
 public:
  /// The line to say now, "" when nothing changed: "ego-motion poor since
  /// t=...: ..." on turning poor, "ego-motion measured again at t=... after
  /// N s poor" on recovering.
  std::string add(const PlatformPose& pose);
  bool poor() const { return poor_; }
  int64_t poorScans() const { return poor_scans_; }
  int64_t poorSpells() const { return spells_; }
  double poorSeconds() const;  ///< total time spent poor [s] (up to the last scan)

 private:
  bool poor_ = false;
  int64_t since_ns_ = 0, last_ns_ = 0, poor_ns_ = 0, poor_scans_ = 0, spells_ = 0;
};

/// `t,x,y,yaw_rad`: the platform's site pose at each scan used (t on the
/// scan stamp clock [s], %.6f; x, y [m] %.4f; yaw [rad] %.6f).
class PlatformPosesCsv {
 public:
  /// Throws InputError naming the path when it cannot be created.
  explicit PlatformPosesCsv(const std::string& path);
  ~PlatformPosesCsv();
  PlatformPosesCsv(const PlatformPosesCsv&) = delete;
  PlatformPosesCsv& operator=(const PlatformPosesCsv&) = delete;
  void write(int64_t stamp_ns, const geometry::Pose2& T_site_platform);
  /// Throws InputError when the file could not be written completely.
  void close();
  int64_t rows() const { return rows_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  int64_t rows_ = 0;
};

}  // namespace laflector::platform
