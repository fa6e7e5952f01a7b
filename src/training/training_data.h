#pragma once
/// @file Labelled cluster samples for the learned detectors, from the real
/// recordings and from simulated scenes. Every sample is a cluster of the
/// no-background front end (every valid return clustered, the mode that
/// serves a moving platform and, with the same features, a static sensor).
///
/// Labelling rules (documented in docs/detection.md, "Learned detection"):
/// - leg labels (two_lasers_walkers): a cluster whose centroid lies within
///   leg_positive_m of a labelled leg is positive. The labels cover only a
///   polygon region, so other clusters are not negatives by default; the
///   negatives are clusters that lie on the recording's learnt static
///   background (at least static_fraction of their beams background).
/// - the followed person (person_following_outdoor, labels at the body
///   centre): positive within person_positive_m of the label, negative
///   beyond person_negative_m (one person is followed; others are rare).
/// - static recordings: clusters on the learnt background are negatives
///   (walls, table and chair legs: where learned detectors are said to fire).
/// - simulated scenes: exact; positive within leg_positive_m of a leg of a
///   person in the scan plane, negative beyond sim_negative_m of every person.
/// Only scans in the requested part of the held-apart split are used
/// (eval/held_apart_split.h); recordings without labels have no split.

#include <cstdint>
#include <string>
#include <vector>

#include "detection/clustering.h"
#include "detection/cluster_features.h"
#include "eval/held_apart_split.h"

namespace laflector::training {

struct Sample {
  detection::ClusterFeatures features{};
  int label = 0;       ///< 1 person part, 0 not
  std::string source;  ///< e.g. "two_lasers_walkers_front_legs.csv"
};

struct DataOptions {
  double leg_positive_m = 0.20;
  double person_positive_m = 0.45;
  double person_negative_m = 2.0;
  double static_fraction = 0.8;
  double sim_negative_m = 0.8;
  int static_every_n_scans = 5;  ///< static recordings: every n-th scan
  int sim_every_n_scans = 4;     ///< simulated scenes: every n-th scan of each sensor
  detection::ClusterOptions cluster;
};

/// Leg labels of one sensor of a recording (`scan_stamp_ns, sensor, x, y`).
std::vector<Sample> legLabelSamples(const std::string& recording, const std::string& labels_csv,
                                    eval::SplitSelection part, const DataOptions& o);
/// The followed person of person_following_outdoor (`scan_stamp_ns, id, x, y, bag_ns`).
std::vector<Sample> followedPersonSamples(const std::string& recording, const std::string& labels_csv,
                                          eval::SplitSelection part, const DataOptions& o);
/// Negatives on the learnt background of a static recording.
std::vector<Sample> staticNegativeSamples(const std::string& recording, const DataOptions& o);
/// A simulated scenario's leg-height sensors.
std::vector<Sample> simulatedSamples(const std::string& scenario, int run, const DataOptions& o);

}  // namespace laflector::training
