#pragma once
/// @file Bumped-sensor guard of the tracking pipeline: every sensor's scans
/// are compared with its reference background (calibration::BumpWatch); a
/// sensor whose scans no longer match is left out of tracking (its poses
/// would put its people in the wrong place), reported, and optionally
/// recalibrated in place from its next scans against the others' references.

#include <memory>
#include <string>
#include <vector>

#include "calibration/bump_check.h"
#include "site/site.h"

namespace laflector::tracker_app {

/// Folder of the reference backgrounds: `explicit_dir` if given, else
/// `background_dir` (--background), else the folder of the site's `map:`
/// file (where laflector-calibrate writes background_<sensor>.yaml).
std::string bumpReferenceDir(const site::Site& site, const std::string& explicit_dir,
                             const std::string& background_dir);

class BumpGuard {
 public:
  /// Loads background_<sensor>.yaml (or <sensor>.yaml) of every sensor from
  /// `reference_dir`; a sensor without one is not watched (mismatch -1).
  /// Throws ConfigError for an unreadable reference.
  BumpGuard(const site::Site& site, calibration::BumpWatchOptions options, const std::string& reference_dir);

  struct Verdict {
    bool use = true;                    ///< track this scan's detections
    bool recalibrated = false;          ///< a new pose was accepted at this scan
    geometry::Pose2 pose;               ///< the new T_site_sensor when recalibrated
    std::vector<sensors::Scan> scans;   ///< the scans it was estimated from (to relearn the background)
  };
  /// One valid scan of sensor k (site: the site with its current poses,
  /// read only when recalibrating). Events are appended to events().
  Verdict add(int k, const sensors::Scan& scan, const site::Site& site);

  /// Whether one scan of sensor k matches its reference (true without a
  /// reference or a verdict): the offline warm-up learns only such scans, so
  /// a bump later in a recording does not leak into the start's background.
  bool matchesReference(int k, const sensors::Scan& scan) const;

  const calibration::BumpWatch& watch(int k) const { return sensors_[static_cast<std::size_t>(k)].watch; }
  const std::string& referencePath(int k) const { return sensors_[static_cast<std::size_t>(k)].reference_path; }
  /// Accepted in-place recalibrations of sensor k so far.
  int recalibrations(int k) const { return sensors_[static_cast<std::size_t>(k)].recalibrations; }
  const std::vector<calibration::BumpEvent>& events() const { return events_; }
  /// Events since the last call (for logging as they happen).
  std::vector<calibration::BumpEvent> takeNewEvents();

 private:
  struct PerSensor {
    std::string name, reference_path;
    calibration::BumpWatch watch;
    std::vector<sensors::Scan> collected;  ///< scans since BUMPED (auto-recalibration)
    int recalibrations = 0;
  };
  calibration::BumpWatchOptions o_;
  std::vector<PerSensor> sensors_;
  std::vector<calibration::BumpEvent> events_;
  std::size_t reported_ = 0;
};

}  // namespace laflector::tracker_app
