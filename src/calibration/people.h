#pragma once
/// @file People as the calibration target where static overlap is poor
/// (Glas et al., IROS 2010): short tracks of moving clusters per sensor,
/// time-aligned centroid pairs between two sensors, and a RANSAC relative
/// pose from them that needs no prior.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "calibration/static_environment.h"
#include "geometry/pose2.h"

namespace laflector::calibration {

struct PeopleOptions {
  MovingPointOptions moving;
  double link_distance_m = 0.4;    ///< max step between consecutive samples of a track [m]
  double max_link_gap_s = 0.3;     ///< a track ends after this long unseen [s]
  int min_track_samples = 6;       ///< shorter tracks are dropped
  double max_pair_dt_s = 0.12;     ///< the other track must have samples this close on both sides [s]
  double min_track_extent_m = 0.5; ///< a hypothesis needs a track pair that moved this far [m]
  double inlier_distance_m = 0.2;  ///< pair agreement in RANSAC and gating [m]
  int min_inliers = 15;            ///< fewer agreeing pairs: no people estimate
  double ambiguity_ratio = 0.8;    ///< second-best distinct hypothesis above this share: ambiguous
  // Evidence of a pose hypothesis from people (peopleEvidence()):
  double evidence_distance_m = 0.35;  ///< the other sensor saw a person within this [m]
  double evidence_speed_mps = 0.8;    ///< ... moving the same way (velocity difference below this) [m/s]
  double evidence_dt_s = 0.1;         ///< ... at most this much earlier or later [s]
  double evidence_free_margin_m = 0.3;///< expected only this far in front of the other's wall [m]
  int evidence_max_samples = 400;     ///< samples per sensor tested (evenly subsampled)
  int shared_person_samples = 5;      ///< agreeing samples that make a tracklet pair one shared person
  double evidence_window_s = 0.6;     ///< samples' position and velocity fitted over this window [s]
};

/// One short track of a moving cluster, sensor frame, increasing stamps.
struct Tracklet {
  std::vector<int64_t> stamp_ns;
  std::vector<Eigen::Vector2d> position_m;
  std::vector<int> legs;  ///< leg clusters behind each sample (MovingCluster::legs)
};

/// Links per-scan clusters (scans in time order) into tracklets by nearest
/// neighbour; keeps those with at least min_track_samples samples.
std::vector<Tracklet> buildTracklets(const std::vector<std::vector<MovingCluster>>& clusters_per_scan,
                                     const PeopleOptions& options = {});

/// The same moment seen by two sensors: a_i in sensor i's frame, b_j
/// (linearly interpolated to a_i's stamp) in sensor j's frame.
struct CentroidPair {
  Eigen::Vector2d a_i{0, 0};
  Eigen::Vector2d b_j{0, 0};
  int64_t stamp_ns = 0;
  int track_i = -1, track_j = -1;
};

/// Every time-aligned pair between all tracklets of i and all tracklets of j
/// (correspondence unknown: a pair per overlapping tracklet pair and sample).
/// With min_legs_i / min_legs_j = 2 only samples of two legs seen by that
/// sensor (for j: both samples b_j is interpolated between): a person one sensor sees as a single leg (the
/// other hidden behind it, or too few returns on it) is that leg, up to a
/// stride and a hip away from the body centre (simulated: 12 cm scatter and a
/// few cm bias towards the sensor, against 0.5-1 cm for two legs).
std::vector<CentroidPair> timeAlignedPairs(const std::vector<Tracklet>& tracks_i,
                                           const std::vector<Tracklet>& tracks_j,
                                           const PeopleOptions& options = {}, int min_legs_i = 1,
                                           int min_legs_j = 1);

/// Share of a sensor's tracklet samples made of two or more leg clusters
/// (about 0.8 for a LiDAR at leg height, near 0 at torso height).
double twoLegShare(const std::vector<Tracklet>& tracks);

struct PeopleMatch {
  bool valid = false;
  bool ambiguous = false;
  geometry::Pose2 T_i_j;          ///< maps sensor j's frame into sensor i's
  int inliers = 0;                ///< agreeing pairs
  int candidates = 0;             ///< all pairs
  double rms_m = 0.0;             ///< RMS of the inliers' disagreement [m]
  std::vector<int> inlier_index;  ///< into the pairs
};

/// Hypotheses from each tracklet pair (rigid fit of its samples), scored by
/// how many pairs agree within inlier_distance_m; the best is refitted on its
/// inliers.
PeopleMatch matchPeople(const std::vector<CentroidPair>& pairs, const PeopleOptions& options = {});

/// Every tracklet sample of one sensor in time order, sensor frame, with its
/// position and velocity from a least-squares line through the tracklet's
/// samples within window_s around it (the walk, not the legs' swing).
struct PeopleSamples {
  std::vector<int64_t> stamp_ns;
  std::vector<Eigen::Vector2d> position_m;
  std::vector<Eigen::Vector2d> velocity_mps;
  std::vector<int> track;  ///< index of the tracklet
  /// How far this sensor demonstrably tracks people: the 90th percentile of
  /// its samples' ranges (legs get too few beams farther out) [m].
  double detect_range_m = 0.0;
  std::size_t size() const { return stamp_ns.size(); }
};
PeopleSamples peopleSamples(const std::vector<Tracklet>& tracks, double window_s);

/// What people say about the relative placement of two sensors (Glas et
/// al.): a person one sensor tracks where the other sees open floor (in its
/// field of view, in front of its static surface, within the range it tracks
/// people at) is
/// `expected` there; it `agree`s when the other saw a person at that place
/// and moment moving the same way. A wrong pose (a corridor's mirror, a copy
/// slid along it) puts people where the other sees nobody.
struct PeopleEvidence {
  int expected = 0;
  int agree = 0;
  int shared_people = 0;  ///< tracklet pairs agreeing in >= shared_person_samples samples
  double rate() const { return expected > 0 ? static_cast<double>(agree) / expected : 0.0; }
  PeopleEvidence& operator+=(const PeopleEvidence& o) {
    expected += o.expected;
    agree += o.agree;
    shared_people += o.shared_people;
    return *this;
  }
};

/// Both ways: a's people into b's view and b's into a's.
PeopleEvidence peopleEvidence(const StaticEnvironment& env_a, const PeopleSamples& a, const geometry::Pose2& T_site_a,
                              const StaticEnvironment& env_b, const PeopleSamples& b, const geometry::Pose2& T_site_b,
                              const PeopleOptions& options = {});

/// Least-squares rigid transform T with a[k] ~ T * b[k] (2-D Kabsch).
geometry::Pose2 rigidFit(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

}  // namespace laflector::calibration
