#pragma once
/// @file CLEAR MOT (Bernardin & Stiefelhagen 2008), computed exactly as
/// py-motmetrics does: per frame, a person keeps its last track when that
/// track is present and within the threshold; the rest are paired by a
/// min-cost assignment (most pairs first) on Euclidean distance <= threshold.
/// A pairing whose track differs from the person's last track (however long
/// ago) is an ID switch.

#include <cstdint>
#include <vector>

#include "eval/sequence.h"

namespace laflector::eval {

struct MatchOptions {
  double threshold_m = 0.5;  ///< a person and a track pair when distance <= this [m]
};

/// One pairing in one frame (indices into that Frame's gt / trk vectors).
struct FrameMatch {
  int gt_slot = 0;
  int trk_slot = 0;
  double distance_m = 0.0;
  bool id_switch = false;
};

struct PersonTrackStats {
  int64_t frames_present = 0;
  int64_t frames_matched = 0;
  int64_t id_switches = 0;
  int64_t fragmentations = 0;  ///< tracked -> missed transitions between first and last match
  int dominant_track = -1;     ///< dense track index matched most often (-1 if never)
  int64_t dominant_frames = 0;
  int64_t distinct_tracks = 0; ///< tracks this person was matched to
};

/// One identity switch, for diagnosis: what the person's new track was doing
/// before (another person's track, or never matched) and whether the old one
/// is still there.
struct IdSwitch {
  std::size_t frame = 0;
  int person = 0;             ///< dense person index
  int from_track = -1;        ///< the person's previous track (dense)
  int to_track = -1;          ///< the track it is matched to now
  int to_was_person = -1;     ///< person to_track was last matched to (-1: never matched before)
  bool from_present = false;  ///< from_track has a row in this frame
  double from_distance_m = -1.0;  ///< distance of from_track to the person then (-1: absent)
};

struct ClearMotResult {
  int64_t num_gt_samples = 0;
  int64_t matches = 0;          ///< matched (person, frame) samples, switches included
  int64_t misses = 0;
  int64_t false_positives = 0;
  int64_t id_switches = 0;
  int64_t fragmentations = 0;
  double sum_distance_m = 0.0;
  double mota = 0.0;            ///< 1 - (misses + FP + IDSW) / num_gt_samples (NaN if no GT)
  double motp_m = 0.0;          ///< mean distance of matches [m] (NaN if no match)
  int mostly_tracked = 0;       ///< persons matched in >= 80% of their frames
  int partially_tracked = 0;
  int mostly_lost = 0;          ///< persons matched in < 20% of their frames
  /// Tracks with a row in some scored frame that are never paired with a
  /// person in any frame: false tracks (a ghost, or someone not in the GT).
  int64_t unmatched_tracks = 0;
  std::vector<PersonTrackStats> persons;            ///< by dense person index
  std::vector<IdSwitch> switches;                   ///< every ID switch, in time order
  std::vector<std::vector<FrameMatch>> frame_matches;  ///< by frame
};

ClearMotResult computeClearMot(const Sequence& seq, const MatchOptions& options);

/// Euclidean distance [m].
double distanceM(const Point& a, const Point& b);

}  // namespace laflector::eval
