#pragma once
/// @file Tracks and ground truth from an LCM log (read with lcm::LogFile, in
/// logged order; times from each message's own utime, never the receive time).

#include <cstdint>
#include <set>
#include <string>

#include "eval/csv_io.h"

namespace laflector::eval {

struct LcmTracksOptions {
  std::string channel = "TRACKS";
  /// track_t states scored; by default the people laflector-tracker publishes:
  /// confirmed and occluded tracks
  /// (0 tentative, 1 confirmed, 2 coasting, 3 deleted, 4 occluded).
  std::set<int> states = {1, 4};
};

/// laflector_lcm::tracks_t messages of `channel`; t = utime * 1e-6.
/// Undecodable messages are counted skips; a missing file or a log without
/// that channel is an InputError.
ReadResult<TrackSample> readTracksLcmLog(const std::string& path, const LcmTracksOptions& options);

/// laflector_lcm::ground_truth_t messages of `channel` (default GROUND_TRUTH);
/// visible_plane == 0 sets GtSample::in_scan_plane = false.
ReadResult<GtSample> readGroundTruthLcmLog(const std::string& path, const std::string& channel = "GROUND_TRUTH");

/// True when the file starts with the LCM log event magic.
bool isLcmLog(const std::string& path);

/// Parses "confirmed,coasting" (names or numbers) into track_t states.
std::set<int> parseTrackStates(const std::string& list);

}  // namespace laflector::eval
