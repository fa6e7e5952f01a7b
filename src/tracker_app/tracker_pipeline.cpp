#include "tracker_app/tracker_pipeline.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <optional>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/time.h"
#include "fusion/reorder_buffer.h"
#include "fusion/site_frame.h"
#include "sensors/site_resolver.h"
#include "tracker_app/bump_guard.h"

namespace laflector::tracker_app {

struct Item {
  int sensor = 0;
  int64_t stamp_ns = 0;
  int64_t seq = 0;
  tracking::MeasurementBatch batch;
  std::shared_ptr<const sensors::Scan> scan;                 // null for detection input
  std::shared_ptr<const std::vector<uint8_t>> person_beams;  // may be null
  std::optional<geometry::Pose2> T_site_sensor;              // a sensor on a moving platform: where it was
};

namespace {

/// The tracker's view of the evidence grid.
class EvidenceView : public tracking::StaticEvidence {
 public:
  explicit EvidenceView(const mapping::EvidenceGrid& g) : g_(g) {}
  bool isStatic(const Eigen::Vector2d& p) const override { return g_.isStatic(p); }
  // "Never seen free" is evidence only where the grid has observed the cell
  // often enough (EvidenceGrid::neverSeenFree): a live start, a viewer
  // without the warm-up pass and sensors that send only detections give no
  // verdict where they have not looked.
  bool seenFree(const Eigen::Vector2d& p) const override { return !g_.neverSeenFree(p); }

 private:
  const mapping::EvidenceGrid& g_;
};

}  // namespace

struct TrackerPipeline::Impl {
  explicit Impl(int64_t window_ns, SkipCounter* skips) : buffer(window_ns, skips) {}
  fusion::ReorderBuffer<Item> buffer;
  /// The site's extent as the sensors see it: convex hull of the sensors and
  /// of every learnt background surface (site frame), refreshed every
  /// kHullPeriodNs of stamps. Hidden people are looked for inside it only.
  std::vector<cv::Point2f> hull;
  int64_t hull_ns = -1;
};

namespace {
constexpr int64_t kHullPeriodNs = 2000000000;
constexpr double kHullMedianRad = 15.0 * 3.14159265358979 / 180.0;
}  // namespace

void TrackerPipeline::refreshSiteHull(int64_t now_ns) {
  if (impl_->hull_ns >= 0 && now_ns - impl_->hull_ns < kHullPeriodNs && now_ns >= impl_->hull_ns) return;
  impl_->hull_ns = now_ns;
  std::vector<cv::Point2f> pts;
  const auto poses = site::sensorPoses(site_);
  for (std::size_t s = 0; s < site_.sensors.size(); ++s) {
    pts.emplace_back(static_cast<float>(poses[s].x), static_cast<float>(poses[s].y));
    const auto* det = detector(static_cast<int>(s));
    const auto* bg = det ? det->background() : nullptr;
    if (!bg || bg->beams() == 0) continue;
    // Median over +-kHullMedianRad of beams: a door or a gap between shelves
    // (a narrow run of far beams) does not widen the site to the outside.
    std::vector<float> ranges(bg->beams());
    for (std::size_t k = 0; k < ranges.size(); ++k) ranges[k] = bg->nearestBackground(k);
    const double inc = std::abs(static_cast<double>(bg->angleIncrementRad()));
    const int w = inc > 0 ? std::max(2, static_cast<int>(kHullMedianRad / inc)) : 2;
    // The window slides one beam at a time, kept sorted (its median is the
    // same order statistic nth_element gave, for a tenth of the work).
    std::vector<float> win;
    const int n = static_cast<int>(ranges.size());
    auto finite = [&](int k) { return k >= 0 && k < n && std::isfinite(ranges[k]); };
    for (int k = -w; k <= w; ++k)
      if (finite(k)) win.insert(std::upper_bound(win.begin(), win.end(), ranges[k]), ranges[k]);
    for (std::size_t b = 0; b < bg->beams(); ++b) {
      if (b > 0) {
        const int out = static_cast<int>(b) - w - 1, in = static_cast<int>(b) + w;
        if (finite(out)) win.erase(std::lower_bound(win.begin(), win.end(), ranges[out]));
        if (finite(in)) win.insert(std::upper_bound(win.begin(), win.end(), ranges[in]), ranges[in]);
      }
      if (win.size() <= static_cast<std::size_t>(w)) continue;  // mostly no return around: no surface
      const float range = win[win.size() / 2];
      const double a = bg->angleMinRad() + static_cast<double>(b) * bg->angleIncrementRad();
      const Eigen::Vector2d p = poses[s] * Eigen::Vector2d(range * std::cos(a), range * std::sin(a));
      pts.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
  }
  impl_->hull.clear();
  if (pts.size() >= 3) cv::convexHull(pts, impl_->hull);
}

TrackerPipeline::TrackerPipeline(site::Site site, PipelineOptions options)
    : site_(std::move(site)),
      options_(std::move(options)),
      skips_("laflector-tracker", 3),
      tracker_(options_.tracker) {
  if (site_.sensors.empty()) throw ConfigError(site_.source_path + ": the site has no sensors");
  if (site_.sensors.size() > 64) throw ConfigError(site_.source_path + ": at most 64 sensors are supported");
  counters_.resize(site_.sensors.size());
  detectors_.resize(site_.sensors.size());
  has_scans_.assign(site_.sensors.size(), 0);
  posed_.assign(site_.sensors.size(), 0);
  platform_motion_.resize(site_.sensors.size());
  visibility_ = std::make_unique<fusion::ScanVisibility>(site::sensorPoses(site_), options_.visibility);
  tracker_.setOracle(visibility_.get());
  tracker_.setClutterMap(&clutter_);
  impl_ = std::make_unique<Impl>(secondsToNs(options_.reorder_window_s), &skips_);
  tracker_.setInsideSite([impl = impl_.get()](const Eigen::Vector2d& p) {
    return impl->hull.size() < 3 ||
           cv::pointPolygonTest(impl->hull, cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y())), false) >= 0;
  });
  options_.detector.validate("detector options");
  if (options_.moving_platform) {
    // What is a person when the sensor moves (detection/moving_sensor.h):
    // no per-beam background; the site's map and a local evidence grid in
    // the platform's frame say what stays put.
    const bool use_map = !site_.map.empty() && options_.detector.moving.use_map;
    options_.detector = detection::forMovingSensor(options_.detector, use_map);
    if (use_map) {
      mapping::StaticMapOptions mo;
      mo.static_radius_m = options_.detector.moving.map_static_radius_m;
      std::filesystem::path path(site_.map);
      if (path.is_relative() && !site_.source_path.empty())
        path = std::filesystem::path(site_.source_path).parent_path() / path;
      map_ = std::make_shared<const mapping::StaticMap>(mapping::StaticMap::load(path.string(), mo));
    }
  }
  references_.resize(site_.sensors.size());
  reference_paths_.resize(site_.sensors.size());
  if (options_.use_reference && options_.detector.use_background) {
    const std::string dir = options_.reference_dir.empty() ? site::referenceDir(site_) : options_.reference_dir;
    const std::string source = options_.reference_dir.empty()
                                   ? "site key 'reference' of " + site_.source_path
                                   : "--reference " + options_.reference_dir;
    if (!dir.empty()) {
      if (!std::filesystem::is_directory(dir))
        throw ConfigError(dir + " (" + source + "): not a folder of background_<sensor>.yaml files");
      for (std::size_t i = 0; i < site_.sensors.size(); ++i) {
        const std::string& name = site_.sensors[i].name;
        const std::string path = calibration::findBackgroundFile(dir, name);
        if (path.empty())
          throw ConfigError(dir + " (" + source + "): no background_" + name + ".yaml for sensor '" + name +
                            "' (laflector-map --reference writes one per sensor)");
        try {
          references_[i] = std::make_shared<const mapping::BackgroundModel>(
              mapping::BackgroundModel::load(path, options_.detector.background));
        } catch (const ConfigError& e) {
          throw ConfigError(std::string(e.what()) + " (" + source + ")");
        }
        reference_paths_[i] = path;
      }
      reference_source_ = source;
    }
  }
  if (options_.detector.evidence.enabled) {
    evidence_ = std::make_unique<mapping::EvidenceGrid>(options_.detector.evidence);
    evidence_view_ = std::make_unique<EvidenceView>(*evidence_);
    tracker_.setStaticEvidence(evidence_view_.get());
  }
  if (options_.bump_check && !options_.moving_platform)
    bump_ = std::make_unique<BumpGuard>(
        site_, options_.bump, bumpReferenceDir(site_, options_.bump_reference_dir, options_.background_dir));
}

TrackerPipeline::~TrackerPipeline() = default;

int TrackerPipeline::sensorFor(const sensors::Scan& scan) const {
  return sensors::matchSiteSensor(site_, scan.topic, scan.sensor);
}

const detection::DetectionPipeline* TrackerPipeline::detector(int sensor) const {
  if (sensor < 0 || sensor >= static_cast<int>(detectors_.size())) return nullptr;
  return detectors_[sensor].get();
}

std::size_t TrackerPipeline::pending() const { return impl_->buffer.pending(); }

std::unique_ptr<detection::DetectionPipeline> TrackerPipeline::newDetector(int sensor) const {
  const site::SensorConfig& cfg = site_.sensors[sensor];
  auto det = std::make_unique<detection::DetectionPipeline>(cfg.name, cfg.mount, options_.detector);
  if (references_[static_cast<std::size_t>(sensor)]) det->setReference(references_[static_cast<std::size_t>(sensor)]);
  if (evidence_) det->setEvidence(evidence_.get(), cfg.poseOrIdentity());
  if (map_) det->setStaticMap(map_, cfg.poseOrIdentity());
  return det;
}

void TrackerPipeline::addEvidence(int sensor, const sensors::Scan& scan) {
  if (!evidence_) return;
  const auto& det = detectors_[sensor];
  evidence_->insertScan(sensor, scan, site_.sensors[sensor].poseOrIdentity(), det ? det->background() : nullptr);
}

std::string TrackerPipeline::referenceNote() const {
  if (reference_source_ != "none") return {};
  if (!options_.use_reference) return "empty-site reference off (--no-reference): standing people are found from shape only";
  return "the site has no empty-site reference (site key 'reference'; laflector-map --reference makes one): "
         "standing people are found from shape only";
}

void TrackerPipeline::checkReference(int sensor, const sensors::Scan& scan) const {
  const auto& ref = references_[static_cast<std::size_t>(sensor)];
  if (!ref) return;
  const std::string bad = ref->geometryMismatch(scan);
  if (bad.empty()) return;
  throw ConfigError(reference_paths_[static_cast<std::size_t>(sensor)] + " (" + reference_source_ +
                    "): the empty-site reference does not match sensor '" + site_.sensors[sensor].name +
                    "': " + bad);
}

detection::DetectionPipeline& TrackerPipeline::detectorFor(int sensor) {
  auto& det = detectors_[sensor];
  if (!det) {
    const site::SensorConfig& cfg = site_.sensors[sensor];
    det = newDetector(sensor);
    if (!options_.background_dir.empty() && options_.detector.use_background) {
      const std::string path = calibration::findBackgroundFile(options_.background_dir, cfg.name);
      if (!path.empty())
        det->setBackground(mapping::BackgroundModel::load(path, options_.detector.background));
    }
  }
  return *det;
}

void TrackerPipeline::setSensorPose(int sensor, const geometry::Pose2& T_site_sensor) {
  if (sensor < 0 || sensor >= static_cast<int>(site_.sensors.size())) return;
  site_.sensors[sensor].pose = T_site_sensor;
  posed_[sensor] = 1;
  if (evidence_ && detectors_[sensor]) detectors_[sensor]->setEvidence(evidence_.get(), T_site_sensor);
  if (map_ && detectors_[sensor]) detectors_[sensor]->setStaticMap(map_, T_site_sensor);
}

void TrackerPipeline::setPlatformMotion(int sensor, const geometry::Pose2& T_site_platform,
                                        const Eigen::Matrix3d& step_covariance, bool estimated) {
  if (sensor < 0 || sensor >= static_cast<int>(site_.sensors.size())) return;
  PlatformMotion& m = platform_motion_[static_cast<std::size_t>(sensor)];
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const double c = std::cos(T_site_platform.yaw), s = std::sin(T_site_platform.yaw);
  R.topLeftCorner<2, 2>() << c, -s, s, c;
  m.cov_site = R * step_covariance * R.transpose();
  m.xy = T_site_platform.translation();
  // Turning poor: what the grid learnt is in a frame no longer known (and
  // from here on what moves with the platform would look static): it is
  // emptied, and fed again once the ego-motion is measured.
  if (!estimated && m.estimated && evidence_) *evidence_ = mapping::EvidenceGrid(options_.detector.evidence);
  m.estimated = estimated;
}

void TrackerPipeline::warmUp(int sensor, const sensors::Scan& scan) {
  detection::SensorDetections dets;
  const WarmUpStep step = warmUpExtract(sensor, scan, dets);
  warmUpMerge(sensor, scan, step, dets);
}

TrackerPipeline::WarmUpStep TrackerPipeline::warmUpExtract(int sensor, const sensors::Scan& scan,
                                                           detection::SensorDetections& dets) {
  if (sensor < 0 || sensor >= static_cast<int>(site_.sensors.size())) return WarmUpStep::kNothing;
  if (!sensors::checkScan(scan).empty()) return WarmUpStep::kNothing;
  checkReference(sensor, scan);
  if (bump_ && !bump_->matchesReference(sensor, scan)) return WarmUpStep::kNothing;  // moved since calibration: not this background
  auto& det = detectorFor(sensor);
  // A sensor on a moving platform learns no background: the warm-up pass
  // builds what stays put in the evidence grid (not while its ego-motion is poor).
  if (!det.background())
    return options_.moving_platform && platform_motion_[static_cast<std::size_t>(sensor)].estimated ? WarmUpStep::kEvidenceOnly
                                                                                                    : WarmUpStep::kNothing;
  try {
    dets = det.process(scan);
  } catch (const InputError&) {
    // Geometry changed mid-recording: the tracking pass restarts it anyway.
    return WarmUpStep::kNothing;
  }
  return WarmUpStep::kLearnt;
}

void TrackerPipeline::warmUpMerge(int sensor, const sensors::Scan& scan, WarmUpStep step,
                                  const detection::SensorDetections& dets) {
  if (step == WarmUpStep::kNothing) return;
  addEvidence(sensor, scan);
  if (step == WarmUpStep::kEvidenceOnly) return;
  // Clutter counts from 3 s on: people standing at the very start walk
  // off soon; clutter stays.
  if (warmup_first_ns_.empty()) warmup_first_ns_.assign(site_.sensors.size(), -1);
  if (warmup_first_ns_[sensor] < 0) warmup_first_ns_[sensor] = scan.stamp_ns;
  if (scan.stamp_ns - warmup_first_ns_[sensor] < 3 * kNsPerS) return;
  clutter_.addScan();
  const auto T = site_.sensors[sensor].poseOrIdentity();
  for (const auto& d : dets.detections)
    if (!d.off_reference) clutter_.addDetection(T * d.position_m);  // a person off the empty site is no clutter
}

void TrackerPipeline::bySegments(const std::vector<SensorScan>& scans, TaskPool& pool,
                                 const std::function<bool(std::size_t)>& extract,
                                 const std::function<void(std::size_t)>& merge) {
  // What couples the sensors is the evidence grid, which the extraction
  // reads: it changes only at a scan whose insertion is due (wouldInsert),
  // so the scans up to and including the next such scan form a segment that
  // reads one grid. A segment's scans are extracted on the pool, each
  // sensor's in order (a sensor's stop at its first extract() saying
  // false), then merged in scan order.
  const std::size_t n = scans.size();
  const std::size_t sensors = site_.sensors.size();
  std::vector<std::vector<std::size_t>> groups(sensors + 1);  // by sensor; the last: not a site sensor
  std::vector<std::size_t> used;
  std::size_t i = 0;
  while (i < n) {
    std::size_t end = i;
    while (end < n) {
      const SensorScan& x = scans[end++];
      if (evidence_ && evidence_->wouldInsert(x.sensor, *x.scan)) break;
    }
    used.clear();
    for (std::size_t k = i; k < end; ++k) {
      const int s = scans[k].sensor;
      const std::size_t g = s >= 0 && static_cast<std::size_t>(s) < sensors ? static_cast<std::size_t>(s) : sensors;
      if (groups[g].empty()) used.push_back(g);
      groups[g].push_back(k);
    }
    pool.run(used.size(), [&](std::size_t u) {
      for (std::size_t k : groups[used[u]])
        if (!extract(k)) return;
    });
    for (std::size_t g : used) groups[g].clear();
    for (std::size_t k = i; k < end; ++k) merge(k);
    i = end;
  }
}

void TrackerPipeline::warmUpScans(const std::vector<SensorScan>& scans, TaskPool& pool) {
  std::vector<detection::SensorDetections> dets(scans.size());
  std::vector<WarmUpStep> steps(scans.size(), WarmUpStep::kNothing);
  std::vector<std::exception_ptr> errors(scans.size());
  bySegments(
      scans, pool,
      [&](std::size_t k) {
        try {
          steps[k] = warmUpExtract(scans[k].sensor, *scans[k].scan, dets[k]);
          return true;
        } catch (...) {
          errors[k] = std::current_exception();
          return false;  // as one by one: nothing of this sensor after its error
        }
      },
      [&](std::size_t k) {
        if (errors[k]) std::rethrow_exception(errors[k]);
        warmUpMerge(scans[k].sensor, *scans[k].scan, steps[k], dets[k]);
        dets[k] = {};
      });
}

/// One scan's extraction done ahead (addScans): what addScan reads of the
/// detector right after process().
struct TrackerPipeline::Extracted {
  bool done = false;  ///< false: extract in order (addScan does it all)
  bool failed = false;  ///< process() threw InputError (done stays true: addScan handles it so)
  std::string input_error;
  detection::SensorDetections dets;
  std::shared_ptr<std::vector<uint8_t>> person;
  std::vector<detection::Detection> absorbed;
};

bool TrackerPipeline::extractAhead(int sensor, const sensors::Scan& scan, Extracted& x) {
  if (sensor < 0 || sensor >= static_cast<int>(site_.sensors.size())) return true;
  if (!sensors::checkScan(scan).empty()) return true;  // addScan counts it
  checkReference(sensor, scan);  // (throws: addScan throws it in order)
  auto& det = detectorFor(sensor);
  try {
    x.dets = det.process(scan);
  } catch (const InputError& e) {
    x.failed = x.done = true;
    x.input_error = e.what();
    return false;  // addScan restarts the detector: this sensor's next scans in order
  }
  x.person = personBeams(det, scan);
  x.absorbed = det.absorbedDetections();
  x.done = true;
  return true;
}

std::shared_ptr<std::vector<uint8_t>> TrackerPipeline::personBeams(const detection::DetectionPipeline& det,
                                                                    const sensors::Scan& scan) {
  auto person = std::make_shared<std::vector<uint8_t>>(scan.size(), 1);
  const auto& states = det.beamStates();
  if (states.size() == scan.size())
    for (std::size_t i = 0; i < states.size(); ++i)
      (*person)[i] = states[i] == mapping::BeamState::kForeground || states[i] == mapping::BeamState::kUnknown;
  return person;
}

bool TrackerPipeline::canExtractAhead() const {
  if (options_.moving_platform) return false;
  if (bump_)
    for (std::size_t k = 0; k < site_.sensors.size(); ++k)
      if (bump_->watch(static_cast<int>(k)).hasReference()) return false;  // it may restart a detector before its scan
  return true;
}

void TrackerPipeline::addScans(const std::vector<SensorScan>& scans, TaskPool& pool) {
  if (!canExtractAhead() || pool.threads() < 2) {
    for (const SensorScan& x : scans) addScan(x.sensor, *x.scan);
    return;
  }
  std::vector<Extracted> ex(scans.size());
  bySegments(
      scans, pool,
      [&](std::size_t k) {
        try {
          return extractAhead(scans[k].sensor, *scans[k].scan, ex[k]);
        } catch (...) {
          return false;  // addScan meets the same error at that scan, in order
        }
      },
      [&](std::size_t k) {
        addScan(scans[k].sensor, *scans[k].scan, ex[k].done ? &ex[k] : nullptr);
        ex[k] = {};
      });
}

void TrackerPipeline::addScan(int sensor, const sensors::Scan& scan) { addScan(sensor, scan, nullptr); }

void TrackerPipeline::addScan(int sensor, const sensors::Scan& scan, Extracted* pre) {
  if (sensor < 0 || sensor >= static_cast<int>(site_.sensors.size())) {
    skips_.skip("scan of a sensor not in the site", scan.topic);
    return;
  }
  const site::SensorConfig& cfg = site_.sensors[sensor];
  SensorCounters& c = counters_[sensor];
  const std::string bad = sensors::checkScan(scan);
  if (!bad.empty()) {
    ++c.dropped;
    c.last_error = bad;
    skips_.skip("invalid scan", cfg.name + ": " + bad);
    return;
  }
  checkReference(sensor, scan);
  auto& det = detectors_[sensor];
  detectorFor(sensor);
  if (bump_) {
    BumpGuard::Verdict v = bump_->add(sensor, scan, site_);
    if (v.recalibrated) {
      // Resume with the new pose and a background learnt from the scans it
      // was estimated from (the old one describes the old view).
      site_.sensors[sensor].pose = v.pose;
      visibility_->setPose(sensor, v.pose);
      // The sensor looks at the site from elsewhere now: its empty-site
      // reference no longer describes what it sees.
      if (references_[sensor]) skips_.skip("empty-site reference dropped after recalibration", cfg.name);
      references_[sensor].reset();
      det = newDetector(sensor);
      if (options_.detector.use_background) {
        mapping::BackgroundModel bg(options_.detector.background);
        for (const auto& s : v.scans) bg.update(s);
        det->setBackground(std::move(bg));
      }
    }
    // Reported once the pipeline runs with the new pose and background.
    for (const auto& e : bump_->takeNewEvents())
      if (on_bump) on_bump(e);
    if (!v.use) {
      // A bumped sensor's detections would be placed wrong and its scan would
      // mislead the occlusion reasoning: neither is used.
      ++c.bump_excluded;
      c.last_stamp_ns = std::max(c.last_stamp_ns, scan.stamp_ns);
      visibility_->setScan(sensor, nullptr);
      return;
    }
  }
  detection::SensorDetections dets;
  PlatformMotion& motion = platform_motion_[static_cast<std::size_t>(sensor)];
  try {
    if (pre && pre->failed) throw InputError(pre->input_error);
    if (pre) dets = std::move(pre->dets);
    else dets = det->process(scan);
    if (motion.estimated) addEvidence(sensor, scan);
  } catch (const InputError& e) {
    // The scan geometry changed (a sensor replaced or reconfigured): start a
    // fresh background for it rather than stop tracking.
    ++c.dropped;
    c.last_error = e.what();
    skips_.skip("scan geometry changed: background restarted", cfg.name);
    det = newDetector(sensor);
    return;
  }
  std::shared_ptr<std::vector<uint8_t>> person = pre ? std::move(pre->person) : personBeams(*det, scan);
  has_scans_[sensor] = 1;
  Item item;
  tracking::MeasurementBatch shapes;
  addAgreedShapes(sensor, scan.stamp_ns, pre ? pre->absorbed : det->absorbedDetections(), shapes);
  if (!shapes.measurements.empty()) {
    // Their returns are a person's, not static structure: a beam ending on
    // them hides what is behind (occlusion reasoning).
    const geometry::Pose2 T_inv = cfg.poseOrIdentity().inverse();
    for (const auto& m : shapes.measurements) {
      const Eigen::Vector2d p = T_inv * m.z_m;
      for (std::size_t i = 0; i < scan.size(); ++i)
        if (scan.isReturn(i) && (scan.point(i) - p).norm() < 0.35) (*person)[i] = 1;
    }
  }
  item.sensor = sensor;
  item.stamp_ns = scan.stamp_ns;
  item.seq = scan.seq;
  item.batch = fusion::toSiteFrame(dets, cfg.poseOrIdentity(), sensor);
  item.batch.stamp_ns = scan.stamp_ns;
  item.batch.platform_motion_cov = motion.cov_site;
  item.batch.platform_xy = motion.xy;
  motion.cov_site.setZero();  // one scan's step
  for (auto& m : shapes.measurements) item.batch.measurements.push_back(m);
  item.scan = std::make_shared<const sensors::Scan>(scan);
  item.person_beams = std::move(person);
  if (posed_[sensor]) item.T_site_sensor = cfg.poseOrIdentity();
  const auto ndet = static_cast<int64_t>(dets.detections.size());
  if (impl_->buffer.push(std::move(item))) {
    ++c.scans;
    c.detections += ndet;
    c.last_stamp_ns = std::max(c.last_stamp_ns, scan.stamp_ns);
  } else {
    ++c.dropped;
  }
  runReleased(impl_->buffer.popReady());
}

void TrackerPipeline::addAgreedShapes(int sensor, int64_t stamp_ns, const std::vector<detection::Detection>& shapes,
                                      tracking::MeasurementBatch& batch) {
  const int64_t keep_ns = secondsToNs(options_.shape_agree_s);
  shapes_seen_.erase(std::remove_if(shapes_seen_.begin(), shapes_seen_.end(),
                                    [&](const ShapeSeen& x) {
                                      return x.stamp_ns < stamp_ns - keep_ns || x.sensor == sensor;
                                    }),
                     shapes_seen_.end());
  if (shapes.empty()) return;
  const geometry::Pose2 T = site_.sensors[sensor].poseOrIdentity();
  const std::size_t others = shapes_seen_.size();
  const double min_cos = std::cos(geometry::degToRad(options_.shape_agree_angle_deg));
  // A person by shape already tracked keeps being seen by one view alone
  // (the other may be hidden behind someone walking past).
  std::vector<Eigen::Vector2d> tracked;
  for (const auto& t : tracker_.confirmedTracks())
    if (t.by_shape) tracked.push_back(t.x.head<2>());
  for (const auto& d : shapes) {
    tracking::Measurement m = fusion::toSiteFrame(d, T, sensor);
    const Eigen::Vector2d dir = (m.z_m - T.translation()).normalized();
    shapes_seen_.push_back({stamp_ns, sensor, m.z_m, dir});
    bool agreed = false;
    for (std::size_t k = 0; k < others && !agreed; ++k)
      agreed = (shapes_seen_[k].p_site - m.z_m).norm() <= options_.shape_agree_m &&
               shapes_seen_[k].dir.dot(dir) <= min_cos;
    for (std::size_t k = 0; k < tracked.size() && !agreed; ++k)
      agreed = (tracked[k] - m.z_m).norm() <= options_.shape_agree_m;
    if (!agreed) continue;
    m.by_shape = true;  // two views of one person shape, or the one tracked there
    batch.measurements.push_back(m);
  }
}

void TrackerPipeline::addDetections(int sensor, const detection::SensorDetections& dets) {
  if (sensor < 0 || sensor >= static_cast<int>(site_.sensors.size())) {
    skips_.skip("detections of a sensor not in the site", dets.sensor);
    return;
  }
  SensorCounters& c = counters_[sensor];
  if (has_scans_[sensor]) {
    skips_.skip("detections ignored: this sensor's scans are tracked", dets.sensor);
    return;
  }
  Item item;
  item.sensor = sensor;
  item.stamp_ns = dets.stamp_ns;
  item.seq = dets.seq;
  item.batch = fusion::toSiteFrame(dets, site_.sensors[sensor].poseOrIdentity(), sensor);
  if (impl_->buffer.push(std::move(item))) {
    ++c.detection_msgs;
    c.detections += static_cast<int64_t>(dets.detections.size());
    c.last_stamp_ns = std::max(c.last_stamp_ns, dets.stamp_ns);
  } else {
    ++c.dropped;
  }
  runReleased(impl_->buffer.popReady());
}

void TrackerPipeline::releaseUntil(int64_t now_ns) { runReleased(impl_->buffer.popReady(now_ns)); }

void TrackerPipeline::flush() { runReleased(impl_->buffer.flush()); }

void TrackerPipeline::runReleased(std::vector<Item>&& items) {
  for (Item& item : items) {
    if (item.T_site_sensor) visibility_->setPose(item.sensor, *item.T_site_sensor);
    if (item.scan) visibility_->setScan(item.sensor, item.scan, item.person_beams);
    refreshSiteHull(item.stamp_ns);
    tracker_.update(item.batch);
    ++updates_;
    if (on_update) {
      published_ = tracker_.confirmedTracks();
      UpdateEvent ev;
      ev.stamp_ns = tracker_.nowNs();
      ev.sensor = item.sensor;
      ev.update_seq = updates_;
      ev.tracks = &published_;
      ev.scan = item.scan;
      ev.person_beams = item.person_beams;
      ev.T_site_sensor = item.T_site_sensor ? &*item.T_site_sensor : nullptr;
      on_update(ev);
    }
  }
}

}  // namespace laflector::tracker_app
