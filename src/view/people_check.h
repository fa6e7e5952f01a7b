#pragma once
/// @file What the view shows, checked against the scans: every person drawn
/// (view::tracksAt at every frame) must have a return of some sensor's newest
/// scan within radius_m of them, or, when drawn as hidden (occluded), a beam
/// of some sensor ending in front of them (something stands between). A
/// person drawn with neither is shown where nobody can be.

#include <cstdint>

#include <Eigen/Core>

#include "view/view.h"

namespace laflector::view {

struct PeopleCheckOptions {
  double radius_m = 0.35;      ///< a return this close to the person explains them [m]
  /// A beam within person_radius_m of them (in bearing) ending at least
  /// occluder_gap_m in front hides them (fusion::VisibilityOptions' values).
  double person_radius_m = 0.2;  ///< [m]
  double occluder_gap_m = 0.3;   ///< [m]
};

struct PeopleCheck {
  int64_t frames = 0;        ///< frames looked at (fps of the ViewOptions, speed 1)
  int64_t drawn = 0;         ///< people drawn, summed over frames
  int64_t occluded = 0;      ///< of them, drawn as hidden
  int64_t unexplained = 0;   ///< of them, with no return within radius_m and no occluder
  int64_t unexplained_occluded = 0;  ///< of those, drawn as hidden (the tracker's occlusion verdict)
  /// Longest run of consecutive frames one track was drawn unexplained [s]
  /// (frames x frame period), its track id, when it started and where.
  double longest_unexplained_s = 0.0;
  int64_t longest_track = -1;
  double longest_from_s = 0.0;
  Eigen::Vector2d longest_at_m{0, 0};
};

/// Checks every frame of the recording from its first to its last scan.
PeopleCheck checkPeople(const site::Site& site, const Recording& rec, const ViewOptions& view,
                        const PeopleCheckOptions& options = {});

}  // namespace laflector::view
