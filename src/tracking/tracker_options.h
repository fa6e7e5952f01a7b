#pragma once
/// @file Every tunable of the multi-target tracker, with documented defaults,
/// and the strict YAML loader for it (maps/tracker_default.yaml ships the
/// tuned values; an unknown or mistyped key is an error naming key and file).

#include <string>

#include <yaml-cpp/yaml.h>

namespace laflector::tracking {

enum class MotionModel {
  kKalman,    ///< constant-velocity Kalman filter (default)
  kParticle,  ///< constant-velocity particle filter on MRPT's PF classes
};

/// Constant-velocity (white-acceleration) motion model, state (x, y, vx, vy)
/// in the site frame. Process noise is the continuous white-noise
/// acceleration model: Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I].
struct MotionOptions {
  MotionModel model = MotionModel::kKalman;
  double accel_psd_m2ps3 = 1.0;      ///< q, power spectral density of acceleration [m^2/s^3]
  double init_speed_sigma_mps = 1.0; ///< velocity sigma of a new track [m/s]
  double max_speed_mps = 3.0;        ///< velocity is clamped to this after updates [m/s]
  double min_measurement_sigma_m = 0.03;  ///< added in quadrature to each detection's sigma [m]
  /// Velocity damping time constant when a track is not seen [s]: a coasting
  /// track slows down instead of flying away (0 = no damping).
  double coast_velocity_tau_s = 4.0;
};

struct ParticleOptions {
  int particles = 300;               ///< particles per track
  double resample_ess = 0.5;         ///< resample when normalised ESS falls below this
  unsigned seed = 1;                 ///< deterministic runs
};

/// Global nearest-neighbour association (Hungarian on Mahalanobis costs).
struct AssociationOptions {
  double gate_chi2 = 13.8;           ///< Mahalanobis^2 gate, 2 dof (13.8 = 99.9 %)
  double gate_max_distance_m = 1.2;  ///< and at most this far in metres
  /// The distance cap grows by this much per second a track has coasted
  /// (beyond coast_after_s), so that a person who walked on behind an
  /// obstacle faster than the coasting prediction is re-acquired [m/s].
  double gate_growth_mps = 1.0;
  // Leaving a pair unassigned costs gate_chi2, so every in-gate pair is
  // preferred to a birth and the optimum maximises in-gate matches.
  double min_likelihood = 0.0;       ///< detections below this person likelihood are ignored
  /// Close pass: two established tracks whose predicted positions are closer
  /// than this, moving apart in velocity by at least pass_min_relative_speed_mps,
  /// are two people passing (not walking together). A detection within this
  /// distance of the other one could be either person or both merged into one
  /// blob: it does not update the track (which keeps its own prediction and
  /// counts as seen), so neither identity takes the other's velocity and both
  /// come out of the pass on their own courses (0 = off) [m].
  double pass_distance_m = 0.6;
  double pass_min_relative_speed_mps = 0.5;  ///< [m/s]
  /// Merged detection (one blob for two people): a detection fused into an
  /// established track i while another established track k, predicted closer
  /// than this to i, got none from the same sensor although that sensor is not
  /// told it is hidden (VisibilityOracle: not kOccluded). If the detection is
  /// more likely the centroid of both people, z ~ N((p_i + p_k) / 2, S_m), than
  /// person i alone, z ~ N(p_i, S_i), it updates both tracks jointly through
  /// H = [I/2 0 I/2 0] (each track: z'_i = p_i + 2 nu, R'_i = P_k + 4 R_m):
  /// their midpoint is measured, their separation stays predicted, so neither
  /// velocity bends onto the other person's course (0 = off) [m].
  double merge_distance_m = 0.0;
  /// Added in quadrature to the detection's sigma for a merged one (the blob's
  /// centroid is not exactly the midpoint: one person hides part of the other) [m].
  double merge_sigma_m = 0.1;
};

/// tentative -> confirmed -> coasting -> deleted.
struct LifecycleOptions {
  int confirm_hits = 4;              ///< hits needed to confirm a tentative track
  double confirm_min_age_s = 0.25;   ///< and at least this old [s]
  double tentative_timeout_s = 1.0;  ///< fewer than confirm_hits after this long: deleted [s]
  /// A track born on static clutter (Tracker::setClutterMap: a flickering
  /// edge or a chair the background has not learnt) is confirmed only once
  /// it has moved this far from where it was born (0 = off) [m].
  double confirm_min_travel_m = 0.3;
  double tentative_max_unseen_s = 0.35;  ///< tentative unseen this long: deleted [s]
  double coast_after_s = 0.3;        ///< confirmed and unseen this long: coasting [s]
  /// Confirmed track not seen although its predicted position is in clear
  /// view of a sensor (a beam passed through it): deleted after this [s].
  double max_unseen_visible_s = 0.8;
  /// Not seen, hidden from every sensor (out of view, behind furniture or
  /// another person): deleted after this [s].
  double max_unseen_occluded_s = 4.0;
  /// A confirmed track unseen because something stands between every sensor
  /// that could see it and the person (the VisibilityOracle says kOccluded,
  /// none says kFree) is published as TrackState::kOccluded at its predicted
  /// position for up to this long unseen, then kept as coasting [s].
  double max_shown_occluded_s = 3.0;
  /// A stationary track whose position still returns a beam (the person
  /// stands but the detector no longer reports them, e.g. absorbed by the
  /// background) is held this long without detections [s].
  double max_hold_stationary_s = 120.0;
  /// A track is held standing only once it has moved at least this far from
  /// where it was born (0 = off) [m]: a person walked in before standing
  /// still, while a spot that flickers on the detector never moved (a thin
  /// object in front of a wall, held by the beams its structure returns).
  double hold_min_travel_m = 0.3;
  double stationary_speed_mps = 0.25;  ///< below this a track counts as standing [m/s]
  double hold_sigma_m = 0.1;           ///< sigma of the stay-in-place pseudo-measurement of a held track [m]
  double max_position_sigma_m = 6.0;   ///< deleted when its position sigma grows past this [m]
  /// Two tracks closer than this, with similar velocity, for longer than
  /// duplicate_time_s are one person: the younger is deleted [m].
  double duplicate_distance_m = 0.3;
  double duplicate_speed_diff_mps = 0.6;
  double duplicate_time_s = 0.3;
  /// No new track is born this close to an existing confirmed track [m].
  double birth_exclusion_m = 0.35;
  /// A weak detection (person likelihood below beside_confirm_likelihood)
  /// this close to a confirmed track seen just now (within coast_after_s)
  /// belongs to that track: it may update an established track but neither
  /// starts nor feeds a tentative one [m] (0 = off). A leg-sized blob beside
  /// a tracked person without a partner leg is most often part of that
  /// person's outline (a trolley, a bag, an arm) or a fragment of it (seen
  /// on counting_example8: a second, rigidly attached track for 2-4 s); a
  /// second person there is born once the detector sees them whole (two legs
  /// or a body-wide cluster).
  double beside_distance_m = 0.5;
  /// The heuristic detector's lone legs score at most single_leg_factor (0.6).
  double beside_confirm_likelihood = 0.65;
  /// A detection cut by another cluster of its scan (Measurement::attached:
  /// right beside it, nearer to the sensor, no free space between), whatever
  /// its likelihood, is claimed like a weak one when that cluster lies
  /// within beside_distance_m of a confirmed track seen just now: it was not
  /// seen whole, and it is part of that person's outline however far its own
  /// centroid is. counting_example8: a flat segment 0.03 m deep just beyond
  /// a walker's outline (0.5-0.6 m from the walker's track, as a lone leg or
  /// paired with a sliver of the walker's outline into "two legs") gave a
  /// fifth track for 4 people. A person half hidden behind a tracked one is
  /// born once seen without the cut.
  bool beside_attached = true;
  /// With the clutter rule on (confirm_min_travel_m > 0, Tracker::setClutterMap):
  /// a weak detection (below beside_confirm_likelihood) on static clutter is
  /// the clutter's flicker: it starts no track, feeds no tentative one and
  /// updates no standing one (speed below stationary_speed_mps); a track
  /// walking over the spot may still take it.
  bool weak_clutter_ignored = true;
  /// With the site's evidence grid (Tracker::setStaticEvidence): a track
  /// whose last static_support_hits detections all lay on static structure
  /// (a surface that is always there) loses its support and is deleted: it
  /// is a wall, not a person; a tentative track whose every detection lay on
  /// static structure is never confirmed (0 = both off). A person standing still is not
  /// static structure: their cells were seen free before they came.
  int static_support_hits = 6;
  /// With the evidence grid: a track born where space was never seen free
  /// is confirmed only once it has moved confirm_min_travel_m (motion
  /// evidence), as a track born on clutter.
  bool unseen_free_needs_motion = true;
  /// A confirmed track deleted unseen (in clear view and absent for
  /// max_unseen_visible_s: the detector missed the person, or they stepped
  /// out of the field of view) keeps its identity for this long after it
  /// was last seen: a tentative track confirmed inside its association gate
  /// (Mahalanobis gate_chi2 with both position covariances, and the coasting
  /// distance cap gate_max_distance_m + gate_growth_mps per second unseen),
  /// its prediction carried on meanwhile, takes that identity back instead
  /// of a new one (the nearest such track, by d^2 + ln det S). 0 = off;
  /// -1 (the default) = off on a static site, max_unseen_occluded_s on a
  /// moving platform (tracker_app: as long as an unseen person may be held
  /// hidden) [s].
  double recall_window_s = -1.0;
};

/// Offline output (tracking/fixed_lag_smoother.h): what a recording's
/// tracks CSV holds by default (laflector-tracker --no-smooth: the online
/// estimate, what live publishes).
struct SmoothingOptions {
  /// Each released update has seen this much of what came after it [s]; the
  /// smoother holds at most twice this, whatever the recording's length.
  double lag_s = 3.0;
  /// Leave out the occluded rows of a track that ended before it was seen
  /// again (live cannot know; a recording can).
  bool drop_unresolved_hidden = true;
  /// Leave out the rows a track was published after its last detection when
  /// it ended without another one (and was not held as a standing person in
  /// them): the coast_after_s of predictions past someone who left (live
  /// cannot know; a recording can).
  bool drop_unseen_tail = false;
  /// Publish a confirmed track from its first detection (born_ns) instead of
  /// from its confirmation: the rows in between, held by the smoother, get the
  /// track's first published state propagated back under constant velocity
  /// (the confirmation's delay is a live necessity, not a recording's).
  bool fill_births = false;
  /// Swap repair after the smoother (tracking/identity_repair.h): two tracks
  /// that exchanged people in a close encounter get their identities back
  /// when the motion before and after says so.
  bool swap_repair = true;
  double swap_distance_m = 0.8;         ///< an encounter: two published tracks closer than this [m]
  double swap_max_encounter_s = 4.0;    ///< longer together is walking together: not judged [s]
  double swap_window_s = 1.0;           ///< motion fitted over this long before and after [s]
  /// How much a course may change over the encounter (constant-velocity
  /// model, white acceleration PSD) [m^2/s^3].
  double swap_accel_psd_m2ps3 = 0.15;
  /// Exchange when keeping costs this much more than exchanging (twice the
  /// log-likelihood ratio of the two pairings; 10: e^5 ~ 150 : 1).
  double swap_min_evidence = 10.0;
  /// An encounter in which one of the two tracks ended (deleted as the
  /// other's duplicate, or lost in the blob) while a track was born within
  /// this long after it: the newborn track is judged as that track's after
  /// piece (kept: the tracker's labels; exchanged: the surviving track goes
  /// on with the ended one's identity and the newborn one with the
  /// survivor's), as a pairwise encounter (0 = off) [s].
  double swap_birth_window_s = 0.0;
};

struct TrackerOptions {
  MotionOptions motion;
  ParticleOptions particle;
  AssociationOptions association;
  LifecycleOptions lifecycle;
  SmoothingOptions smoothing;
};

/// Loads options from a YAML file; every key optional, unknown keys are errors.
TrackerOptions loadTrackerOptions(const std::string& path);
/// Same from a node; `where` names it in messages.
TrackerOptions parseTrackerOptions(const YAML::Node& node, const std::string& where);
/// YAML that parseTrackerOptions() reads back identically.
std::string trackerOptionsToYaml(const TrackerOptions& options);

std::string motionModelName(MotionModel m);  ///< "kalman" / "particle"
MotionModel parseMotionModel(const std::string& name, const std::string& where);

}  // namespace laflector::tracking
