#pragma once
/// @file While tracking: is a sensor still where it was calibrated? Its
/// current scans are compared with its reference background (a bumped sensor
/// sees through where its walls used to be), and a bumped sensor can be
/// recalibrated in place against the others.

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "calibration/calibrator.h"
#include "calibration/static_environment.h"
#include "sensors/scan.h"

namespace laflector {
class StrictMap;
}
namespace laflector::mapping {
class BackgroundModel;
}

namespace laflector::calibration {

struct BumpCheckOptions {
  /// A return within this of a beam's static range matches it [m].
  double match_tolerance_m = 0.15;
  /// Mismatch fraction above which the sensor is reported bumped. Unmoved
  /// sensors stay below ~0.06 on the real recordings (people walking past,
  /// dropouts); a real laser turned by 1 deg reaches ~0.16, by 3 deg ~0.32.
  double threshold = 0.15;
  /// Fewer compared beams than this: no verdict (mismatch -1).
  int64_t min_beams = 200;
};

struct BumpCheckResult {
  /// Fraction of compared static beams that no longer match: their return
  /// lies behind the static surface, or is missing. Returns in front of it
  /// (people, new objects) are not evidence and are not compared. -1 when
  /// too few beams were compared. This is sensor_status_t.background_mismatch.
  double mismatch_fraction = -1.0;
  bool bumped = false;
  int64_t beams_compared = 0;
};

/// Compares one scan with per-beam static ranges (NaN = no static surface):
/// adds the beams that match and those that lie behind / have no return. A
/// scan with another beam count adds nothing.
void countBumpEvidence(const std::vector<float>& static_range_m, const sensors::Scan& scan, double match_tolerance_m,
                       int64_t& matched, int64_t& mismatched);

/// Accumulates scans of one sensor against its calibration background.
class BumpMonitor {
 public:
  explicit BumpMonitor(StaticEnvironment background, BumpCheckOptions options = {});
  /// Adds one scan (a scan with another beam layout is ignored).
  void add(const sensors::Scan& scan);
  BumpCheckResult result() const;
  void reset();

 private:
  StaticEnvironment bg_;
  BumpCheckOptions o_;
  int64_t matched_ = 0, mismatched_ = 0;
};

/// One-shot form of BumpMonitor.
BumpCheckResult checkBackground(const StaticEnvironment& background, const std::vector<sensors::Scan>& scans,
                                const BumpCheckOptions& options = {});

/// A learnt background (mapping::BackgroundModel, e.g. the
/// background_<sensor>.yaml laflector-calibrate and laflector-map write) as a
/// static environment: per beam the farthest surface the model holds as
/// background (nearer ones are furniture edges the beam flickers onto); no
/// static range where the beam also looks into open space or has no
/// background. Points, normals and segments are filled.
StaticEnvironment staticEnvironmentFromBackground(const mapping::BackgroundModel& background,
                                                  const StaticEnvironmentOptions& options = {});

/// Background file of `sensor` in folder `dir`: dir/background_<sensor>.yaml
/// (laflector-calibrate, laflector-map), else dir/<sensor>.yaml; empty when
/// neither exists.
std::string findBackgroundFile(const std::string& dir, const std::string& sensor);

/// Options of the bump watch over a live or recorded stream.
struct BumpWatchOptions {
  BumpCheckOptions check;  ///< tolerance, threshold; min_beams per window
  /// The mismatch is the fraction over the scans of the last window [s].
  double window_s = 2.0;
  /// BUMPED once the mismatch stays above the threshold this long [s]; a
  /// bumped sensor whose mismatch stays below it this long is OK again (put
  /// back by hand).
  double hold_s = 3.0;
  /// The sensor's detections are left out of tracking as soon as its
  /// mismatch is above the threshold (suspect) and while it is bumped; false
  /// keeps using them (status only).
  bool exclude_bumped = true;
  /// Live / offline: re-estimate a bumped sensor's pose in place from its
  /// scans after the verdict, against the other sensors' reference
  /// backgrounds, then resume using it.
  bool auto_recalibrate = false;
  /// Seconds of the bumped sensor's scans a recalibration uses [s].
  double recalibrate_collect_s = 5.0;
  /// A recalibration is accepted when its static residual RMS is at most
  /// this [m] and at least min_overlap of its points lie on another
  /// sensor's surface; else it is reported and tried again.
  double recalibrate_max_residual_m = 0.05;
  double recalibrate_min_overlap = 0.2;

  static BumpWatchOptions fromYaml(const std::string& path);
  static BumpWatchOptions fromMap(StrictMap& m);
  void validate(const std::string& where) const;
};

enum class BumpState {
  kNoReference,  ///< no reference background: mismatch unknown
  kOk,           ///< matches its reference (or no verdict yet)
  kSuspect,      ///< mismatch above the threshold, not yet for hold_s
  kBumped,       ///< mismatch above the threshold for hold_s
};
const char* bumpStateName(BumpState s);

/// What changed at one scan.
struct BumpEvent {
  enum class Kind { kBumped, kCleared, kRecalibrated, kRecalibrationFailed };
  Kind kind = Kind::kBumped;
  int64_t stamp_ns = 0;
  int sensor = -1;
  std::string sensor_name;
  double mismatch = -1.0;
  geometry::Pose2 old_pose, new_pose;  ///< recalibration events
  double residual_rms_m = -1.0;        ///< recalibration events
  std::string message;                 ///< one line for logs
};
const char* bumpEventName(BumpEvent::Kind k);

/// Watches one sensor's scans against its reference background: windowed
/// mismatch and the OK / suspect / bumped state.
class BumpWatch {
 public:
  BumpWatch() = default;  ///< no reference
  BumpWatch(StaticEnvironment reference, BumpWatchOptions options);

  bool hasReference() const { return state_ != BumpState::kNoReference; }
  const StaticEnvironment& reference() const { return ref_; }
  /// Adds one scan; true when the state changed (see state()).
  bool add(const sensors::Scan& scan);
  /// Mismatch over the last window; -1 without a verdict.
  double mismatch() const { return mismatch_; }
  BumpState state() const { return state_; }
  /// Whether the sensor's detections should feed tracking.
  bool useDetections() const;
  /// A new reference (after recalibration): state OK, window cleared.
  void setReference(StaticEnvironment reference);
  /// Figures over the whole stream.
  double maxMismatch() const { return max_mismatch_; }
  int64_t verdicts() const { return verdicts_; }  ///< scans with a windowed verdict
  double sumMismatch() const { return sum_mismatch_; }

 private:
  struct Entry {
    int64_t stamp_ns;
    int64_t matched, mismatched;
  };
  StaticEnvironment ref_;
  BumpWatchOptions o_;
  std::deque<Entry> window_;
  int64_t matched_ = 0, mismatched_ = 0;
  double mismatch_ = -1.0;
  BumpState state_ = BumpState::kNoReference;
  int64_t above_since_ns_ = -1, below_since_ns_ = -1;
  double max_mismatch_ = -1.0, sum_mismatch_ = 0.0;
  int64_t verdicts_ = 0;
};

/// Re-runs the refinement of sensor `k` alone from `current` scans, against
/// the others' fields at `poses` (held fixed): a local correlative search
/// from its old pose (bumps of up to ~0.5 m / 10 deg), then Ceres. models[k]
/// is replaced by the new model; the result has every pose (only k moved)
/// with k's quality.
CalibrationResult recalibrateSensor(std::vector<std::unique_ptr<SensorModel>>& models,
                                    const std::vector<geometry::Pose2>& poses, std::size_t k,
                                    const SensorRecording& current, const CalibrationOptions& options = {});

/// A calibration model from a static environment alone (no people term).
SensorModel sensorModelFromEnvironment(StaticEnvironment env, const CalibrationOptions& options = {});

struct InPlaceRecalibration {
  bool accepted = false;
  geometry::Pose2 pose;          ///< new T_site_sensor of k (accepted or not)
  SensorQuality quality;         ///< of k
  StaticEnvironment reference;   ///< k's new background (from `current`)
  std::string message;           ///< why it was refused, or the figures
};

/// In place, while tracking: sensor k's pose from its recent scans against
/// the other sensors' reference backgrounds (`references`, one per sensor;
/// k's entry and entries without points are not used) at `poses`.
InPlaceRecalibration recalibrateInPlace(const std::vector<const StaticEnvironment*>& references,
                                        const std::vector<geometry::Pose2>& poses, std::size_t k,
                                        const SensorRecording& current, const BumpWatchOptions& watch,
                                        const CalibrationOptions& options = {});

}  // namespace laflector::calibration
