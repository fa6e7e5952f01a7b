#pragma once
/// @file Scoring from a moving platform's own point of view: labels made in
/// a sensor's frame (person_following_outdoor) are compared with tracks the
/// tracker keeps in the site (or odometry) frame by moving every track row
/// into the platform frame with the platform's pose at the row's time.

#include <string>
#include <vector>

#include "common/skip_counter.h"
#include "eval/types.h"

namespace laflector::eval {

/// Labels as ground truth: t = scan_stamp_ns * 1e-9, person_id = the tag.
std::vector<GtSample> labelsAsGroundTruth(const std::vector<LabelSample>& labels);

/// Moves every track row (position and velocity) into the platform frame:
/// p_platform = T_site_platform(t)^-1 p_site, T_site_platform(t) linear
/// between the two poses around t (yaw along the shorter way). Rows more than
/// max_gap_s from every pose, or between two poses further apart than
/// 2 max_gap_s, are dropped and counted ("no platform pose at the row's
/// time"). `poses` need not be sorted.
std::vector<TrackSample> tracksInPlatformFrame(const std::vector<TrackSample>& tracks, std::vector<PoseSample> poses,
                                               SkipCounter& skips, double max_gap_s = 0.05);

}  // namespace laflector::eval
