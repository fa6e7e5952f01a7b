#pragma once
/// @file Samples the evaluation reads: ground-truth positions, track
/// estimates, per-scan detections and labelled positions. All positions are
/// in one common frame (the site frame for tracks, the sensor frame for
/// detections and their labels) in metres; times in seconds.

#include <cstdint>
#include <string>

namespace laflector::eval {

struct Point {
  double x_m = 0.0;
  double y_m = 0.0;
};

/// One row of a ground-truth CSV (`t,person_id,x,y`).
struct GtSample {
  double t_s = 0.0;
  std::string person_id;  ///< kept as text: any label is an identity
  Point p;
  bool in_scan_plane = true;  ///< false when seated (CSV `sitting` = 1 or `visible_plane` = 0)
  bool seen = true;           ///< false when no beam hit the person (CSV `visible` = 0)
};

/// One row of a tracks CSV (`t,track_id,x,y,vx,vy`) or one track of a
/// `TRACKS` message.
struct TrackSample {
  double t_s = 0.0;
  std::string track_id;
  Point p;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
};

/// One row of a per-scan detections CSV (`t,sensor,x,y,score`).
struct DetectionSample {
  double t_s = 0.0;
  std::string sensor;
  Point p;
  double score = 1.0;
};

/// One row of a label CSV without header: `scan_stamp_ns, tag, x, y[, ...]`
/// where tag is a frame id (leg labels) or a person id.
/// One platform pose (`t,x,y,yaw_rad`): T_site_platform at t.
struct PoseSample {
  double t_s = 0.0;
  Point p;
  double yaw_rad = 0.0;
};

struct LabelSample {
  int64_t stamp_ns = 0;
  std::string tag;
  Point p;
};

}  // namespace laflector::eval
