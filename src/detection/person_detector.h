#pragma once
/// @file Person detectors: from the clusters of one scan to person
/// detections. The interface lets learned detectors (random trees, CNN) plug
/// in beside the heuristic; makePersonDetector() selects one by name.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "detection/clustering.h"
#include "detection/cnn_options.h"
#include "detection/detection.h"
#include "sensors/scan.h"
#include "site/site.h"

namespace laflector::detection {

/// LaFlector's classification heuristic: a person (torso height) or a leg
/// (leg height) is a cluster whose width is person-like and whose point
/// count matches what a solid object of that width yields at that range,
/// n_expected = width / (r * |dtheta|) + 1. Sparse clusters (mixed pixels,
/// noise, rain of spurious returns) and walls fail one test or the other.
struct HeuristicOptions {
  /// Torso-height person: plausible widths [m] (shoulders seen from any side).
  double torso_width_min_m = 0.18;
  double torso_width_max_m = 0.75;
  /// Leg-height: one leg [m].
  double leg_width_min_m = 0.04;
  double leg_width_max_m = 0.28;
  /// Leg-height: both legs seen as one cluster (feet together) [m].
  double legs_together_max_m = 0.60;
  /// Legs whose centroids are closer than this are paired into one person [m].
  double leg_pair_max_m = 0.50;
  /// Likelihood factor of a leg without a partner (the other one occluded).
  double single_leg_factor = 0.6;
  /// Point-count ratio n / n_expected accepted as solid; below the low
  /// bound the score falls linearly to zero at half of it.
  double count_ratio_min = 0.6;
  double count_ratio_max = 1.8;
  /// Widths beyond the bounds fall linearly to zero over this fraction of
  /// the bound (soft edges instead of a hard cut).
  double width_softness = 0.5;
  /// The centroid of the visible surface lies in front of the body's centre;
  /// it is moved back along the ray by this much [m].
  double torso_center_offset_m = 0.10;
  double leg_center_offset_m = 0.03;
  /// Detections below this likelihood are not reported.
  double min_likelihood = 0.1;

  void validate(const std::string& where) const;
};

/// Everything a detector knows about the scan besides its clusters.
struct DetectorContext {
  const sensors::Scan* scan = nullptr;  ///< the scan the clusters came from
  site::MountHeight mount = site::MountHeight::kLeg;
  /// Per beam (size scan->size()), 1 where the front end kept the return:
  /// in front of the background, or every return when there is no
  /// background model (moving platform). Detectors that look at the scan
  /// itself rather than at the clusters (an occupancy-image network) use only
  /// these beams. nullptr = every return.
  const std::vector<uint8_t>* kept_beams = nullptr;
};

/// Options of the learned detectors ("trees", "cnn").
struct LearnedDetectorOptions {
  /// Model file; empty = the model shipped in the source tree for that
  /// detector (defaultModelPath). A missing or unreadable file is a
  /// ConfigError naming it.
  std::string model;
  /// Detections whose score (person probability) is below this are dropped.
  double min_score = 0.5;
  /// Leg height: a leg cluster's centroid (the visible arc) lies in front of
  /// the leg's centre; the part is moved back along the ray by this much [m].
  /// 0.05: with 0.03 the trees detector's people sat 0.02 m (median) in front
  /// of the labels on the training half of person_following_outdoor.
  double leg_centre_offset_m = 0.05;

  void validate(const std::string& where) const;
};

class PersonDetector {
 public:
  virtual ~PersonDetector() = default;
  /// Name it is selected by ("heuristic").
  virtual std::string name() const = 0;
  /// Person detections (sensor frame) from one scan's clusters.
  virtual std::vector<Detection> detect(const std::vector<Cluster>& clusters, const DetectorContext& context) = 0;
};

class HeuristicDetector : public PersonDetector {
 public:
  explicit HeuristicDetector(HeuristicOptions options = {});
  std::string name() const override { return "heuristic"; }
  std::vector<Detection> detect(const std::vector<Cluster>& clusters, const DetectorContext& context) override;

  /// Scores of one cluster in [0, 1] (exposed for tests and learned detectors).
  double torsoScore(const Cluster& c, double angle_increment_rad) const;
  double legScore(const Cluster& c, double angle_increment_rad) const;
  double legsTogetherScore(const Cluster& c, double angle_increment_rad) const;
  /// Expected points of a solid object of width w at range r.
  static double expectedPoints(double width_m, double range_m, double angle_increment_rad);

  const HeuristicOptions& options() const { return options_; }

 private:
  double score(const Cluster& c, double angle_increment_rad, double wmin, double wmax) const;
  HeuristicOptions options_;
};

/// "heuristic" -> HeuristicDetector, "trees" -> RTreesDetector, "cnn" ->
/// CnnDetector (models from `learned`; a missing or unreadable model is a
/// ConfigError naming it); an unknown name is a ConfigError that lists the
/// known ones. Defined in detector_factory.cpp.
std::unique_ptr<PersonDetector> makePersonDetector(const std::string& name, const HeuristicOptions& heuristic = {},
                                                   const LearnedDetectorOptions& learned = {},
                                                   const CnnOptions& cnn = {});
std::vector<std::string> personDetectorNames();
/// Throws the ConfigError of makePersonDetector for an unknown name (loads nothing).
void checkPersonDetectorName(const std::string& name);
/// The model shipped for a learned detector (dataPath("models/..."): maps/models/
/// from the build tree, share/laflector/models/ installed), "" for detectors
/// without a model.
std::string defaultModelPath(const std::string& name);

}  // namespace laflector::detection
