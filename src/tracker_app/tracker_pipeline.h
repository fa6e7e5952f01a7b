#pragma once
/// @file The whole tracking chain of laflector-tracker, without any I/O:
/// per-sensor detection (background learnt online) -> site frame -> bounded
/// reorder window -> multi-target tracker with scan-based occlusion
/// reasoning. Offline and live runners feed it; tests drive it directly.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "calibration/bump_check.h"
#include "common/task_pool.h"
#include "common/skip_counter.h"
#include "detection/detection.h"
#include "detection/detection_pipeline.h"
#include "fusion/visibility_oracles.h"
#include "mapping/evidence_grid.h"
#include "mapping/static_map.h"
#include "sensors/scan.h"
#include "site/site.h"
#include "tracking/tracker.h"

namespace laflector::tracker_app {

struct Item;  // one released unit of the reorder window (tracker_pipeline.cpp)
class BumpGuard;

struct PipelineOptions {
  tracking::TrackerOptions tracker;
  detection::DetectorOptions detector;
  /// Items are released this long after the newest stamp seen [s]. Offline
  /// runs use a larger window (latency costs nothing there).
  double reorder_window_s = 0.1;
  fusion::VisibilityOptions visibility;
  /// Optional folder of learnt backgrounds (laflector-map, laflector-calibrate):
  /// <dir>/background_<sensor>.yaml, or <dir>/<sensor>.yaml.
  std::string background_dir;
  /// Bumped-sensor guard (see tracker_app/bump_guard.h); active for every
  /// sensor with a reference background.
  calibration::BumpWatchOptions bump;
  /// Folder of the reference backgrounds; empty: background_dir, else the
  /// folder of the site's `map:` (laflector-calibrate's output).
  std::string bump_reference_dir;
  bool bump_check = true;  ///< false: no guard at all
  /// Folder of the empty-site reference (background_<sensor>.yaml, written
  /// by laflector-map --reference); empty: the site's `reference:` key.
  std::string reference_dir;
  bool use_reference = true;  ///< false: --no-reference (shape and motion only)
  /// Without a reference: a person shape among the returns the learnt
  /// background absorbed (DetectionPipeline::absorbedDetections) is tracked
  /// as a person by shape when another sensor, looking at it from a
  /// direction at least shape_agree_angle_deg apart, saw one within
  /// shape_agree_m of it in the last shape_agree_s. Two legs (or a torso)
  /// in one place from two really different sides: a person's legs centre on
  /// the person from every side, while the leg pairs of a chair or a table
  /// seen from two sides are different legs at different places. Two
  /// sensors side by side (one robot's front and back lasers) never agree.
  double shape_agree_m = 0.25;
  double shape_agree_s = 0.5;
  double shape_agree_angle_deg = 60.0;
  /// The sensors ride on a moving platform (a site with `platform:` and
  /// odometry or ego-motion): their poses change scan by scan
  /// (setSensorPose), so the bumped-sensor guard, which compares each scan
  /// with a fixed reference view, is off.
  bool moving_platform = false;
};

struct SensorCounters {
  int64_t scans = 0;          ///< scans accepted
  int64_t detection_msgs = 0; ///< detection messages accepted (no scan)
  int64_t detections = 0;     ///< person detections produced/received
  int64_t dropped = 0;        ///< late, duplicated, or bad
  int64_t last_stamp_ns = -1; ///< newest stamp accepted
  int64_t bump_excluded = 0;  ///< scans left out of tracking: the sensor is bumped (or suspect)
  std::string last_error;
};

struct UpdateEvent {
  int64_t stamp_ns = 0;
  int sensor = 0;              ///< whose data this update was
  int64_t update_seq = 0;      ///< 1, 2, ...
  const std::vector<tracking::TrackView>* tracks = nullptr;  ///< confirmed + coasting, by id
  /// The scan this update judged visibility against (null for detection
  /// input), its person beams (fusion::ScanVisibility::setScan), and the
  /// sensor's pose when it rides on a moving platform (else null).
  std::shared_ptr<const sensors::Scan> scan;
  std::shared_ptr<const std::vector<uint8_t>> person_beams;
  const geometry::Pose2* T_site_sensor = nullptr;
};

class TrackerPipeline {
 public:
  /// Throws ConfigError (bad options, unreadable background).
  TrackerPipeline(site::Site site, PipelineOptions options);
  ~TrackerPipeline();

  const site::Site& site() const { return site_; }
  const PipelineOptions& options() const { return options_; }
  /// Sensor index of a scan: by topic, then by sensor name, then by LCM
  /// channel; -1 when the site has no such sensor.
  int sensorFor(const sensors::Scan& scan) const;

  /// One scan of sensor `sensor` (in arrival order): detection now, tracking
  /// when the reorder window releases it.
  void addScan(int sensor, const sensors::Scan& scan);
  /// Places `sensor` in the site for its scans that follow (a sensor on a
  /// moving platform: T_site_sensor = T_site_platform(stamp) * mount, set
  /// before each addScan/warmUp). Detections, the evidence grid and the
  /// occlusion reasoning (when the scan is released) use it. Static sites
  /// never call it.
  void setSensorPose(int sensor, const geometry::Pose2& T_site_sensor);
  /// How sure the platform's ego-motion is for the sensor's next scan (set
  /// with setSensorPose): `step_covariance` (x, y, yaw in the platform frame
  /// at T_site_platform) of its motion since the previous scan goes into
  /// every track's prediction (tracking::MeasurementBatch::platform_motion_cov);
  /// `estimated` false (ego-motion poor: the pose is the motion prior's) keeps
  /// the scan out of the evidence grid, which would otherwise learn what
  /// moves with the platform (the person it follows) as what stays put; on
  /// turning poor the grid is emptied (learnt in a frame no longer known).
  void setPlatformMotion(int sensor, const geometry::Pose2& T_site_platform, const Eigen::Matrix3d& step_covariance,
                         bool estimated);
  /// Learns the background of `sensor` from a scan, and the clutter map from
  /// its detections, without tracking (offline warm-up pass over the start
  /// of a recording).
  void warmUp(int sensor, const sensors::Scan& scan);
  /// warmUp() of every scan in `scans` (in that order; each Scan stays
  /// valid during the call), the per-sensor extraction spread over `pool`:
  /// the same backgrounds, grid and clutter as warmUp() one by one, for any
  /// pool size. Not for sensors on a moving platform (their pose is set
  /// scan by scan).
  struct SensorScan {
    int sensor;
    const sensors::Scan* scan;
  };
  void warmUpScans(const std::vector<SensorScan>& scans, TaskPool& pool);
  /// addScan() of every scan in `scans`, in that order, the per-sensor
  /// extraction spread over `pool` (segments that read one evidence grid,
  /// as warmUpScans): the same updates, tracks and counters as addScan()
  /// one by one. One by one anyway on a moving platform or with a
  /// bumped-sensor reference (the guard may restart a detector before its
  /// scan).
  void addScans(const std::vector<SensorScan>& scans, TaskPool& pool);
  /// Detections computed elsewhere (DETECTIONS_<name>); ignored for a sensor
  /// whose scans are tracked (counted).
  void addDetections(int sensor, const detection::SensorDetections& dets);
  /// Releases what the window holds if `now_ns` is window past it (live:
  /// the wall clock mapped onto the stamps' clock).
  void releaseUntil(int64_t now_ns);
  /// Releases everything (end of the input).
  void flush();

  /// Called after every tracker update.
  std::function<void(const UpdateEvent&)> on_update;
  /// Called at every bump event (bumped, cleared, recalibrated, refused).
  std::function<void(const calibration::BumpEvent&)> on_bump;
  /// The bumped-sensor guard, nullptr when off.
  const BumpGuard* bumpGuard() const { return bump_.get(); }

  const tracking::Tracker& tracker() const { return tracker_; }
  const std::vector<SensorCounters>& counters() const { return counters_; }
  /// Detection front end of sensor i (its background), nullptr if none yet.
  const detection::DetectionPipeline* detector(int sensor) const;
  const SkipCounter& skips() const { return skips_; }
  /// The site's evidence grid (every sensor's scans, site frame), nullptr
  /// when detector.evidence.enabled is false.
  const mapping::EvidenceGrid* evidence() const { return evidence_.get(); }
  /// The site's map as the moving-platform detection reads it (null: none or a static site).
  const mapping::StaticMap* staticMap() const { return map_.get(); }
  std::size_t pending() const;
  /// The empty-site reference file of a sensor ("" without one).
  const std::string& referencePath(int sensor) const { return reference_paths_[static_cast<std::size_t>(sensor)]; }
  /// Where the reference came from ("site key 'reference' of site.yaml",
  /// "--reference DIR"), or "none" when there is none.
  const std::string& referenceSource() const { return reference_source_; }
  /// One line for stderr when there is no reference (else empty).
  std::string referenceNote() const;
  int64_t updates() const { return updates_; }

 private:
  struct Impl;
  detection::DetectionPipeline& detectorFor(int sensor);
  /// A fresh detector (no background) for sensor `sensor` with the pipeline's options.
  std::unique_ptr<detection::DetectionPipeline> newDetector(int sensor) const;
  void runReleased(std::vector<Item>&& items);
  /// The segments of warmUpScans/addScans: extract(k) on the pool, each
  /// sensor's scans in order until one says false, merge(k) in scan order.
  void bySegments(const std::vector<SensorScan>& scans, TaskPool& pool, const std::function<bool(std::size_t)>& extract,
                  const std::function<void(std::size_t)>& merge);
  struct Extracted;
  /// The extraction half of addScan (this sensor's detector only); false:
  /// process() threw InputError (x says so: addScan restarts the detector,
  /// and this sensor's later scans of the segment are extracted in order).
  bool extractAhead(int sensor, const sensors::Scan& scan, Extracted& x);
  void addScan(int sensor, const sensors::Scan& scan, Extracted* pre);
  bool canExtractAhead() const;
  static std::shared_ptr<std::vector<uint8_t>> personBeams(const detection::DetectionPipeline& det,
                                                           const sensors::Scan& scan);
  /// warmUp() in two halves: the sensor's own extraction (reads the grid,
  /// touches only this sensor's detector: parallel across sensors), then the
  /// shared grid and clutter map (in scan order).
  enum class WarmUpStep { kNothing, kEvidenceOnly, kLearnt };
  WarmUpStep warmUpExtract(int sensor, const sensors::Scan& scan, detection::SensorDetections& dets);
  void warmUpMerge(int sensor, const sensors::Scan& scan, WarmUpStep step, const detection::SensorDetections& dets);
  /// Adds a scan of `sensor` (already processed by its detector) to the evidence grid.
  void addEvidence(int sensor, const sensors::Scan& scan);
  void refreshSiteHull(int64_t now_ns);
  site::Site site_;
  PipelineOptions options_;
  SkipCounter skips_;
  std::vector<SensorCounters> counters_;
  std::vector<std::unique_ptr<detection::DetectionPipeline>> detectors_;
  std::vector<char> has_scans_;
  std::vector<char> posed_;  ///< setSensorPose was called for the sensor: items carry their pose
  struct PlatformMotion {
    Eigen::Matrix3d cov_site = Eigen::Matrix3d::Zero();  ///< step covariance, site axes
    Eigen::Vector2d xy{0, 0};
    bool estimated = true;
  };
  std::vector<PlatformMotion> platform_motion_;  ///< per sensor, for its next scan
  std::unique_ptr<fusion::ScanVisibility> visibility_;
  tracking::ClutterMap clutter_;
  std::unique_ptr<mapping::EvidenceGrid> evidence_;
  /// The site's map, for a sensor on a moving platform (returns it explains are static).
  std::shared_ptr<const mapping::StaticMap> map_;
  std::unique_ptr<tracking::StaticEvidence> evidence_view_;  ///< the tracker's view of evidence_
  std::vector<int64_t> warmup_first_ns_;
  tracking::Tracker tracker_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<BumpGuard> bump_;
  std::vector<std::shared_ptr<const mapping::BackgroundModel>> references_;
  std::vector<std::string> reference_paths_;
  std::string reference_source_ = "none";
  struct ShapeSeen {
    int64_t stamp_ns;
    int sensor;
    Eigen::Vector2d p_site;
    Eigen::Vector2d dir;  ///< unit bearing from the sensor to it, site frame
  };
  std::vector<ShapeSeen> shapes_seen_;  ///< absorbed person shapes of the last shape_agree_s
  /// The absorbed person shapes of sensor's scan that another sensor confirms.
  void addAgreedShapes(int sensor, int64_t stamp_ns, const std::vector<detection::Detection>& shapes,
                       tracking::MeasurementBatch& batch);
  /// Throws ConfigError naming the file and its source when `scan` cannot be
  /// compared with the sensor's reference.
  void checkReference(int sensor, const sensors::Scan& scan) const;
  int64_t updates_ = 0;
  std::vector<tracking::TrackView> published_;
};

/// Site-frame pose of every sensor (site::sensorPoses; kept here for existing callers).
using site::sensorPoses;

}  // namespace laflector::tracker_app
