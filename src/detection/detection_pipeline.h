#pragma once
/// @file The per-sensor front end: Scan in, SensorDetections out. Moving
/// points (returns in front of the learnt background), clusters along the
/// scan, then a PersonDetector. Without a background model every return is
/// clustered and classified, which is what a sensor on a moving platform
/// needs.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "detection/clustering.h"
#include "detection/cnn_options.h"
#include "detection/detection.h"
#include "detection/moving_sensor.h"
#include "detection/person_detector.h"
#include "geometry/pose2.h"
#include "mapping/background_model.h"
#include "mapping/evidence_grid.h"
#include "mapping/static_map.h"
#include "sensors/scan.h"
#include "site/site.h"

namespace laflector {
class StrictMap;
}

namespace laflector::detection {

struct DetectorOptions {
  /// Person detector by name (makePersonDetector): "heuristic", "trees", "cnn".
  std::string detector = "heuristic";
  /// Compare with a per-beam background model; false = every valid return
  /// is clustered and handed to the detector (a sensor on a moving platform,
  /// as the PeTra and leg_detector evaluations ran). Works with every detector.
  bool use_background = true;
  /// Keep learning the background from every scan processed.
  bool learn_online = true;
  /// With a static map: a moving point must also lie in the map's known
  /// free space (points on static structure are always rejected).
  bool map_require_free = true;
  /// With a background: returns within max(range_limit_margin_m,
  /// range_limit_margin_rel * range_max) of the sensor's range_max are never
  /// moving points. A surface at the range limit returns in some scans only,
  /// and where adjacent beams meet it at very different ranges (a wall seen
  /// at grazing incidence) the background model cannot learn it; the few
  /// centimetres lost at the edge of the range are seen by any other sensor.
  double range_limit_margin_m = 0.05;
  double range_limit_margin_rel = 0.01;
  /// Without an empty-site reference: also look for person shapes among the
  /// returns the learnt background has absorbed (someone standing for the
  /// whole recording). Only clusters that stand free (every neighbouring
  /// return at least absorbed_free_m farther, or none) and score at least
  /// absorbed_min_likelihood (two legs, legs together, a torso; not a lone
  /// leg) are kept, apart from the detections (absorbedDetections()): one
  /// view cannot tell two legs of a person from two legs of a chair, so
  /// the tracker pipeline uses them only where two sensors agree. Off by
  /// default: in bench_tracker's hall (16 sensors, 50 m) it confirmed
  /// false tracks (mean 9.3 -> 15.6 for 10 people) and cost ~7x the CPU;
  /// make an empty-site reference instead.
  bool absorbed_shape = false;
  double absorbed_free_m = 0.3;
  double absorbed_min_likelihood = 0.65;
  /// Detection::attached: a cluster of the detection whose end, past at
  /// most this many beams without a return, meets a nearer moving cluster
  /// (-1 = off). 3: the counting examples' 512-beam sensor repeats each
  /// range over 3 beams, so 3 no-returns are one missing measurement.
  int attached_gap_beams = 3;
  mapping::BackgroundOptions background;
  /// The site's evidence grid (mapping/evidence_grid.h), kept by the
  /// tracker pipeline from every sensor: returns on static structure are
  /// never moving points.
  mapping::EvidenceGridOptions evidence;
  ClusterOptions cluster;
  HeuristicOptions heuristic;
  /// Learned detectors: model file (empty = the shipped one) and min_score.
  LearnedDetectorOptions learned;
  /// The "cnn" detector: threshold, leg pairing, image window.
  CnnOptions cnn;
  /// A sensor on a moving platform (detection/moving_sensor.h): how its
  /// returns are told static (the site's map, the evidence grid).
  MovingSensorOptions moving;

  /// Keys: detector, use_background, learn_online, map_require_free,
  /// range_limit_margin_m, range_limit_margin_rel, model,
  /// min_score, leg_centre_offset_m, background: {...}, evidence: {...}, cluster: {...}, heuristic: {...},
  /// cnn: {..., image: {...}}, moving: {...}; every key optional, unknown keys are a
  /// ConfigError naming the key and file. A relative `model` path is taken
  /// relative to the YAML file's folder.
  static DetectorOptions fromYaml(const std::string& path);
  static DetectorOptions fromMap(StrictMap& m);
  void validate(const std::string& where) const;
};

class DetectionPipeline {
 public:
  /// @param mount scan plane height (legs are paired at leg height).
  DetectionPipeline(std::string sensor, site::MountHeight mount, DetectorOptions options = {});
  ~DetectionPipeline();
  DetectionPipeline(DetectionPipeline&&) noexcept;
  DetectionPipeline& operator=(DetectionPipeline&&) noexcept;

  /// Replaces the background model (e.g. one loaded from a file).
  void setBackground(mapping::BackgroundModel model);
  /// nullptr when use_background is false.
  const mapping::BackgroundModel* background() const { return background_.get(); }
  mapping::BackgroundModel* background() { return background_.get(); }

  /// The empty-site reference of this sensor (laflector-map --reference):
  /// frozen, never learnt. Returns in front of it are kept for clustering
  /// even when the learnt background has absorbed them (a person standing
  /// for the whole recording), and detections made mostly of such returns
  /// are marked off_reference. Throws InputError when a scan's geometry
  /// does not match it (see referenceMismatch).
  void setReference(std::shared_ptr<const mapping::BackgroundModel> reference);
  const mapping::BackgroundModel* reference() const { return reference_.get(); }

  /// Uses a static map (site frame) to reject returns from static structure;
  /// T_site_sensor places this sensor in it. nullptr removes it.
  void setStaticMap(std::shared_ptr<const mapping::StaticMap> map, const geometry::Pose2& T_site_sensor);
  const mapping::StaticMap* staticMap() const { return map_.get(); }

  /// Uses the site's evidence grid (not owned; must outlive this pipeline, or
  /// be removed with nullptr): returns on cells it holds as static structure
  /// are never moving points, however the per-beam background sees them.
  void setEvidence(const mapping::EvidenceGrid* grid, const geometry::Pose2& T_site_sensor);
  const mapping::EvidenceGrid* evidence() const { return evidence_; }

  /// Replaces the person detector built from options().detector (a detector
  /// made outside, e.g. with its own model); nullptr is ignored.
  void setPersonDetector(std::unique_ptr<PersonDetector> detector);
  const PersonDetector& personDetector() const { return *detector_; }

  /// Processes one scan of this sensor.
  SensorDetections process(const sensors::Scan& scan);

  /// Views of the last processed scan.
  const std::vector<mapping::BeamState>& beamStates() const { return states_; }
  /// Per beam of the last scan, 1 where the return lies in front of the
  /// reference (empty without one).
  const std::vector<uint8_t>& offReferenceBeams() const { return off_ref_; }
  const std::vector<int>& movingBeams() const { return moving_beams_; }
  const std::vector<Eigen::Vector2d>& movingPoints() const { return moving_points_; }  ///< sensor frame
  const std::vector<Cluster>& clusters() const { return clusters_; }
  /// Person-shaped free-standing clusters of the last scan among the returns
  /// the learnt background absorbed (DetectorOptions::absorbed_shape; empty
  /// with a reference, which finds them itself).
  const std::vector<Detection>& absorbedDetections() const { return absorbed_detections_; }

  const DetectorOptions& options() const { return options_; }
  const std::string& sensor() const { return sensor_; }
  site::MountHeight mount() const { return mount_; }

 private:
  std::string sensor_;
  site::MountHeight mount_;
  DetectorOptions options_;
  std::unique_ptr<mapping::BackgroundModel> background_;
  std::unique_ptr<PersonDetector> detector_;
  std::shared_ptr<const mapping::StaticMap> map_;
  std::shared_ptr<const mapping::BackgroundModel> reference_;
  std::vector<mapping::BeamState> ref_states_;
  std::vector<uint8_t> off_ref_;
  std::vector<uint8_t> absorbed_;
  std::vector<Detection> absorbed_detections_;
  geometry::Pose2 T_site_sensor_;
  const mapping::EvidenceGrid* evidence_ = nullptr;
  geometry::Pose2 T_evidence_sensor_;
  std::vector<mapping::BeamState> states_;
  std::vector<uint8_t> moving_;
  std::vector<int> moving_beams_;
  std::vector<Eigen::Vector2d> moving_points_;
  std::vector<Cluster> clusters_;
  std::vector<Cluster> spare_clusters_;  ///< buffers reused by the next scan's clusters
  /// cos and sin of every beam's angle for the geometry of the last scan
  /// (scan.point() without trigonometry per beam and scan).
  void refreshDirections(const sensors::Scan& scan);
  Eigen::Vector2d point(const sensors::Scan& scan, std::size_t i) const {
    const double r = scan.ranges_m[i];
    return {r * cos_[i], r * sin_[i]};
  }
  std::vector<double> cos_, sin_;
  float dir_angle_min_rad_ = 0.0f, dir_increment_rad_ = 0.0f;
};

}  // namespace laflector::detection
