#pragma once
/// @file What is a person when the sensor moves (a LiDAR on a platform,
/// issue 14 part 4). The per-beam background model means nothing once the
/// sensor moves: a beam looks at another place in every scan. What stays
/// put is decided in the frame the platform is placed in (the site's, or
/// the odometry's when the site has no map):
///  - returns the site's `map:` explains (an occupied cell within
///    map_static_radius_m; with the pose uncertainty of odometry or scan
///    matching a wall is seen a few centimetres off) are static;
///  - the evidence grid (mapping/evidence_grid.h), here a local grid in the
///    platform's frame fed by every scan, learns what stays put where the
///    map says nothing (or there is no map): leg_tracker's approach;
///  - every other return is clustered and handed to the person detector
///    (heuristic, trees, cnn) as on a static sensor.

#include <string>

namespace laflector {
class StrictMap;
}

namespace laflector::detection {

struct DetectorOptions;

struct MovingSensorOptions {
  /// Returns within this distance of an occupied cell of the site's map are
  /// static structure [m].
  double map_static_radius_m = 0.15;
  /// false: the site's map is not used for detection (the evidence grid only).
  bool use_map = true;
  /// The evidence grid takes a moving sensor's scans at most this often [s]
  /// and every beam_step-th beam: structure must be learnt as it comes into
  /// view, not over seconds.
  double evidence_update_period_s = 0.1;
  int evidence_beam_step = 2;
  /// A cell is static structure once hit in this many inserted scans (and
  /// seen free in at most static_max_free_fraction of its observations, as
  /// for a static sensor).
  int evidence_static_min_hits = 4;
  /// With the site's map the map alone says what stays put (false, the
  /// default): a local grid would also learn people standing through the
  /// recording (offline, the warm-up pass sees all of it) and drop them. The
  /// simulated robot: MOTA 0.82-0.98 with the grid, 0.92-0.98 without.
  bool evidence_with_map = false;
  /// cluster.min_width_m for a moving sensor: a cluster holds at least the
  /// beams a surface this wide covers at its range [m]. Without a per-beam
  /// background every return is a candidate, and sunlit outdoor scans are
  /// full of isolated returns that a 1-beam gap joins into 2-4 point
  /// clusters (person_following_outdoor: 88 -> 3 identity changes, 15.7 -> 0.8
  /// false tracks per minute; chosen on its first half: 0.05 / 0.07 / 0.09
  /// gave 3 / 4 / 2 changes there). 0 = off.
  double cluster_min_width_m = 0.08;

  /// Keys as the fields; unknown keys are a ConfigError naming the key and file.
  static MovingSensorOptions fromMap(StrictMap& m);
  void validate(const std::string& where) const;
};

/// The detector options for a sensor on a moving platform: no per-beam
/// background (so no empty-site reference either); the evidence grid fed as
/// `moving` says, off when the site's map is used (`has_map`) unless
/// moving.evidence_with_map; cluster.min_width_m = moving.cluster_min_width_m.
DetectorOptions forMovingSensor(const DetectorOptions& options, bool has_map);

}  // namespace laflector::detection
