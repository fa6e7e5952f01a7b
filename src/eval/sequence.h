#pragma once
/// @file Ground truth and tracks gathered into scored frames.
///
/// Every distinct `t` of the ground truth is one frame. Each track row goes
/// to the ground-truth frame nearest in time when |dt| <= time_tolerance_s
/// (inclusive, to 1 us; equidistant rows go to the earlier frame); rows farther from
/// every frame are not scored (counted). When one track has several rows in
/// the same frame, the row nearest in time is kept and the others are counted.

#include <cstdint>
#include <string>
#include <vector>

#include "eval/types.h"

namespace laflector::eval {

struct Frame {
  double t_s = 0.0;
  std::vector<int> gt;          ///< dense person index (Sequence::person_ids)
  std::vector<Point> gt_pos;
  std::vector<int> trk;         ///< dense track index (Sequence::track_ids)
  std::vector<Point> trk_pos;
  std::vector<Point> excluded_pos;  ///< people of this frame the GtFilter left out
};

struct Sequence {
  std::vector<Frame> frames;              ///< sorted by time
  std::vector<std::string> person_ids;    ///< dense index -> id; integers in numeric order, then text
  std::vector<std::string> track_ids;     ///< same order; only tracks with a row in some frame
  int64_t num_gt_samples = 0;
  int64_t num_track_samples = 0;          ///< track rows scored (after the two filters below)
  int64_t track_rows_outside_tolerance = 0;
  int64_t duplicate_track_rows = 0;       ///< same track, same frame, farther in time
  int64_t duplicate_gt_rows = 0;          ///< same person twice at one t (first kept)
  int64_t excluded_gt_rows = 0;           ///< rows dropped by the GtFilter
  int64_t track_rows_on_excluded = 0;     ///< track rows on an excluded person (not scored)
  int64_t filled_frames = 0;              ///< empty frames added by fill_empty_frames
};

/// Which ground-truth rows are scored. An excluded row still makes its `t`
/// a frame. An excluded person is not scored either way: missing them is no
/// miss, and a track row on them (within excluded_radius_m, nearer to them
/// than to any scored person of the frame: a tracker that follows a hidden
/// person at its predicted position) is no false positive; it is left out
/// and counted. Other tracks in the frame still count as false positives.
struct GtFilter {
  bool exclude_sitting = false;  ///< drop people out of the scan plane
  bool exclude_unseen = false;   ///< drop people no beam hit (occluded or out of range)
  /// Add empty frames where the GT has gaps (a simulator writes no row while
  /// the site is empty): at the median GT frame interval inside every gap
  /// longer than 1.5 intervals, so tracks there count as false positives.
  bool fill_empty_frames = false;
  double excluded_radius_m = 0.5;  ///< evaluate() sets it to the match threshold [m]
};

Sequence buildSequence(const std::vector<GtSample>& gt, const std::vector<TrackSample>& tracks,
                       double time_tolerance_s, const GtFilter& filter = {});

}  // namespace laflector::eval
