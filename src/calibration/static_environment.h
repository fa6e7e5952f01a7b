#pragma once
/// @file The static environment one sensor sees over a recording: a robust
/// per-beam static range (the background), its points, and the moving points
/// (people) that stand in front of it.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sensors/scan.h"

namespace laflector::calibration {

struct StaticEnvironmentOptions {
  /// Percentile of each beam's returns taken as its static range: people only
  /// ever shorten a beam, so a high percentile is the wall behind them.
  double static_percentile = 0.8;
  /// A beam needs returns in at least this fraction of scans to be static.
  double min_return_fraction = 0.5;
  /// A beam is static only if this fraction of its returns lie within
  /// static_band_m of its static range (rejects beams with no stable surface).
  double min_stable_fraction = 0.5;
  double static_band_m = 0.05;
  /// Beams beyond this range are ignored (noise and sparse sampling) [m].
  double max_range_m = 20.0;
  /// Voxel size of the static point subsampling [m].
  double point_spacing_m = 0.03;
  /// Radius of the neighbourhood a point's normal is estimated from [m].
  double normal_radius_m = 0.15;
  /// Consecutive static points closer than this form a surface segment [m].
  double max_segment_gap_m = 0.25;
};

/// One sensor's background, in the sensor frame.
struct StaticEnvironment {
  std::string sensor;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  /// Static range per beam [m]; NaN where the beam has no stable surface.
  std::vector<float> static_range_m;
  /// Static points (subsampled), sensor frame [m].
  std::vector<Eigen::Vector2d> points;
  /// Unit surface normal at each point (PCA of its neighbours), sensor frame;
  /// zero where a point has too few neighbours to define a surface.
  std::vector<Eigen::Vector2d> normals;
  /// Surface segments between neighbouring static beams, sensor frame [m].
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments;
  int scans_used = 0;
  /// Beams that return nothing in most scans (or only beyond max_range_m):
  /// open space out to open_range_m (the sensor's range, at most
  /// max_range_m). Empty when unknown (a background loaded from a file).
  std::vector<uint8_t> open_beam;
  double open_range_m = 0.0;

  /// Static range of the beam nearest `bearing_rad` (sensor frame); NaN when
  /// outside the field of view or the beam has no static range.
  double staticRangeAt(double bearing_rad) const;
  /// How far the beam nearest the bearing is known to be free: its static
  /// range, open_range_m on an open beam, else NaN.
  double freeRangeAt(double bearing_rad) const;
  /// Beam index nearest the bearing, -1 when outside the field of view.
  int beamAt(double bearing_rad) const;
  std::size_t beams() const { return static_range_m.size(); }
};

/// Builds the background from scans of one sensor (all with the same beam
/// layout; scans with another layout are ignored). Throws InputError when no
/// scan is usable.
StaticEnvironment buildStaticEnvironment(const std::vector<sensors::Scan>& scans,
                                         const StaticEnvironmentOptions& options = {});

/// Fills points, normals and segments of `env` from its sensor, beam
/// geometry and static_range_m (e.g. a background loaded from a file).
void completeStaticEnvironment(StaticEnvironment& env, const StaticEnvironmentOptions& options = {});

struct MovingPointOptions {
  /// A return this much shorter than the static range is foreground [m].
  double foreground_margin_m = 0.2;
  /// Consecutive foreground points farther apart than this split a cluster [m].
  double cluster_gap_m = 0.15;
  /// Returns a leg cluster needs. Two: a 0.5 deg scanner gives a leg two
  /// beams beyond ~7 m (with three, people vanish there and two sensors far
  /// apart never see the same person), and a leg that flickers between one
  /// and two returns at mid range moves the person's centroid.
  int min_cluster_points = 2;
  /// Where beams lie at least a leg's width apart (13.8 m out at 0.5 deg,
  /// 27.5 m at 0.25 deg) a leg never gets two returns, and a single return
  /// is a leg too (0: never). Such legs do not count as MovingCluster::legs.
  /// (At 0.08 m, from 9.2 m at 0.5 deg, sim_lab's demo errors went 0.4 / 0.3
  /// / 0.4 -> 0.6 / 0.5 / 0.3 cm: legs that sometimes get two returns.)
  double single_return_spacing_m = 0.12;
  double min_cluster_width_m = 0.03;
  double max_cluster_width_m = 0.9;
  /// Clusters (legs) with centroids closer than this are one person [m].
  double merge_distance_m = 0.5;
  /// A sensor sees the near side of a round body: the visible points' centroid
  /// lies pi/4 * radius in front of the centre (radius = half the cluster's
  /// width), so each cluster's centroid is pushed that far away from the
  /// sensor along its bearing; false keeps the raw centroid.
  bool arc_centre_correction = true;
  /// Foreground farther than this from the sensor is ignored [m].
  double max_range_m = 20.0;
};

/// A person-like moving cluster in one scan, sensor frame.
struct MovingCluster {
  int64_t stamp_ns = 0;
  Eigen::Vector2d position_m{0, 0};
  int npoints = 0;
  int legs = 1;  ///< leg clusters of min_cluster_points or more returns merged into it
};

/// Person-like foreground clusters of one scan against the background.
std::vector<MovingCluster> movingClusters(const sensors::Scan& scan, const StaticEnvironment& env,
                                          const MovingPointOptions& options = {});

}  // namespace laflector::calibration
