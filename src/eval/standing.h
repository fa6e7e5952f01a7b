#pragma once
/// @file Per-person recall and the people who stand for the whole window.
///
/// A person "stands for the whole window" when the ground truth has a row of
/// them at every ground-truth time of the input (every frame, counting rows
/// the GtFilter later excludes) and every one of those rows lies within
/// StandingOptions::max_radius_m (0.5 m) of the person's mean position.
/// A person's recall is the fraction of their scored frames (after the
/// GtFilter) in which a track was matched to them (CLEAR MOT matching).
/// `standing_recall` is the min and mean recall over the standing people who
/// have at least one scored frame.

#include <cstdint>
#include <vector>

#include "eval/clear_mot.h"
#include "eval/sequence.h"
#include "eval/types.h"

namespace laflector::eval {

struct StandingOptions {
  double max_radius_m = 0.5;  ///< farthest a standing person's row may be from their mean position [m]
};

struct StandingResult {
  std::vector<double> recall;  ///< by dense person index (Sequence::person_ids); NaN with no scored frame
  std::vector<bool> standing;  ///< by dense person index
  int64_t people = 0;          ///< standing people with a recall
  double min_recall = 0.0;     ///< NaN when people == 0
  double mean_recall = 0.0;    ///< NaN when people == 0
};

StandingResult computeStanding(const std::vector<GtSample>& gt, const Sequence& seq, const ClearMotResult& mot,
                               const StandingOptions& options);

}  // namespace laflector::eval
