#pragma once
/// @file laflector-tracker live: scans (SCAN_<name>) or detections
/// (DETECTIONS_<name>) of the site's sensors from an LCM URL in, tracks_t on
/// TRACKS at every update and sensor_status_t on STATUS_<name> once a second
/// out. A sensor that stops goes STALE (its tracks coast, hand over to the
/// sensors still seeing them, or end); one that comes back is OK again.
/// A site with `platform:` also takes laflector_lcm.odometry_t on its
/// odometry channel, places each scan at the platform's pose at its stamp,
/// and publishes that pose (odometry_t, frame "site") on PLATFORM_POSE; a
/// sensor whose scans find no platform pose is LOST. In a static site a
/// sensor found moving is ERROR ("sensor X is moving: declare a platform")
/// and its scans are left out.

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "tracker_app/offline.h"

namespace laflector::tracker_app {

struct LiveOptions {
  std::string site_path;
  std::string lcm_url;            ///< empty: LCM_DEFAULT_URL, else LCM's default
  std::string options_path;
  std::string detector_options_path;
  std::string background_dir;
  std::string reference_dir;      ///< see OfflineOptions
  bool use_reference = true;
  std::string bump_options_path;  ///< see OfflineOptions
  std::string bump_reference_dir;
  bool auto_recalibrate = false;
  bool bump_check = true;
  std::string recalibrated_out;
  std::string model;
  std::string tracks_csv;         ///< optional copy of what is published
  double reorder_window_s = 0.1;  ///< live latency/robustness trade-off [s]
  double duration_s = 0.0;        ///< stop after this long (0 = until stopped)
  double status_period_s = 1.0;
  double stale_after_s = 1.0;     ///< a sensor silent this long is STALE [s]
  bool quiet = false;
};

struct LiveResult {
  int64_t scans = 0;
  int64_t detection_msgs = 0;
  int64_t updates = 0;
  int64_t tracks_published = 0;   ///< TRACKS messages
  int64_t status_published = 0;
  int64_t unique_tracks = 0;
  int64_t bad_messages = 0;
  int64_t odometry_msgs = 0;            ///< odometry_t accepted (a site with platform:)
  int64_t no_pose_scans = 0;            ///< scans left out: no platform pose at their stamp (STATUS_ LOST)
  int64_t platform_poses_published = 0; ///< PLATFORM_POSE messages
  int64_t moving_sensor_scans = 0;      ///< scans of a static site's sensor found moving (STATUS_ ERROR), left out
  std::vector<calibration::BumpEvent> bump_events;
};

/// Runs until duration_s elapses or *stop becomes true.
LiveResult runLive(const LiveOptions& o, const std::atomic<bool>* stop = nullptr);

}  // namespace laflector::tracker_app
