#pragma once
/// @file Readers of the evaluation's CSV inputs. Header-based files
/// (ground truth, tracks, detections) find their columns by name, in any
/// order, with more columns allowed. A malformed row is an InputError naming
/// the file and line; a row with a NaN/inf time or position is a counted skip.

#include <string>
#include <vector>

#include "common/skip_counter.h"
#include "eval/types.h"

namespace laflector::eval {

template <typename T>
struct ReadResult {
  std::vector<T> samples;
  SkipCounter skips;  ///< reasons: "non-finite time", "non-finite position", ...
};

/// Ground truth CSV: header with at least `t,person_id,x,y`. Optional
/// columns fill GtSample's flags (laflector-sim writes them): `sitting`
/// (1: not in the scan plane), `visible_plane` (0: not in the scan plane),
/// `visible` (0: no beam hit the person). Every row is returned.
ReadResult<GtSample> readGroundTruthCsv(const std::string& path);
/// Tracks CSV: header with at least `t,track_id,x,y`; `vx,vy` read when present.
ReadResult<TrackSample> readTracksCsv(const std::string& path);
/// Detections CSV: header with at least `t,x,y`; `sensor`, `score` read when present.
ReadResult<DetectionSample> readDetectionsCsv(const std::string& path);
/// Platform poses CSV (laflector-tracker --platform-poses-csv): header with
/// at least `t,x,y,yaw_rad`.
ReadResult<PoseSample> readPlatformPosesCsv(const std::string& path);
/// Label CSV without header: `scan_stamp_ns, tag, x, y` and any further
/// columns (e.g. `bag_time_ns`). A first line whose first field is not an
/// integer is taken as a header and skipped.
ReadResult<LabelSample> readLabelsCsv(const std::string& path);

}  // namespace laflector::eval
