#pragma once
/// @file Per-sensor, per-beam model of the static background, learnt from
/// robust statistics over time (not one snapshot of an empty room).
///
/// Each beam keeps a few range *modes* (surfaces it has seen), each with a
/// running mean and spread, a presence score and the total time it was hit.
/// A mode becomes background in one of two ways:
///  - reveal: it is the farthest surface of the beam (nothing background lies
///    behind it) and it is present in most scans in which it could be seen
///    (presence >= reveal_presence). That is how the wall behind people
///    walking past is learnt within seconds, even when the room is busy at
///    start, and how an opened door's corridor is learnt.
///  - absorb: it has been hit for absorb_after_s in total (occluded scans do
///    not count against it). That is how a chair moved into the room becomes
///    background, and why a person standing still for less than
///    absorb_after_s stays foreground: a static person and a static chair
///    look the same to one beam, so time is the only honest discriminator.
///  - flicker: it lies in front of nothing but the no-return mode, continues
///    a background surface of a neighbouring beam (same range), and keeps
///    alternating with no-return, scan after scan (flicker_flips times
///    without a pause of candidate_reset_s). That is a dark patch of a wall
///    near range_max that returns in only some scans. A person far away
///    flickers too, but stands in front of the wall, not in it.
/// Occlusion is not evidence against a surface (a return in front of it says
/// nothing about it); only a return *behind* it, or no return at all, is.
/// A background mode contradicted and not hit for forget_after_s is dropped
/// (furniture removed, a person who stood there at start left).
/// No-return is a mode of its own (range +inf), so open space and beams that
/// look past range_max are background too.
///
/// A return is foreground when it lies in front of the nearest background
/// surface of its own beam and of its neighbours (by more than the mode's
/// tolerance): mixed pixels at edges land between the near and the far
/// surface and are therefore never reported, and flicker at an edge between
/// two surfaces is background on both sides.

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "sensors/scan.h"

namespace laflector {
class StrictMap;
}

namespace laflector::mapping {

struct BackgroundOptions {
  /// Range modes per beam (background + candidates).
  int modes_per_beam = 4;
  /// A return matches a mode when |r - mean| <= max(match_min_m,
  /// match_rel * r, match_sigmas * sigma).
  double match_min_m = 0.08;
  double match_rel = 0.015;
  double match_sigmas = 3.0;
  /// Spread assumed for a new mode and the floor of every mode's spread [m].
  double sigma_init_m = 0.02;
  double sigma_min_m = 0.01;
  /// Weight of one hit in a mode's running mean and variance.
  double mean_alpha = 0.05;
  /// Time constant of the presence score (fraction of scans in which the
  /// surface is seen when it could be seen) [s].
  double presence_tau_s = 5.0;
  /// Presence above which the farthest surface of a beam becomes background.
  double reveal_presence = 0.5;
  /// Total hit time after which any surface becomes background [s]
  /// (furniture moved and left; a person standing longer than this too).
  double absorb_after_s = 600.0;
  /// A background mode contradicted (returns behind it or no return) and not
  /// hit for this long is dropped [s].
  double forget_after_s = 10.0;
  /// A candidate (not yet background) contradicted for this long restarts:
  /// its absorb clock goes back to zero (the object left) [s].
  double candidate_reset_s = 3.0;
  /// Returns after a no-return (in this beam) for a surface in front of open
  /// space to become background; 0: never.
  int flicker_flips = 150;
  /// Beams on each side whose nearest background also bounds foreground
  /// (mixed pixels at edges).
  int neighbour_beams = 1;
  /// Scan interval cap: a gap in the data does not count as observation [s].
  double max_dt_s = 0.5;

  /// Reads the keys present (others keep their defaults); unknown keys are a
  /// ConfigError naming the key and file.
  static BackgroundOptions fromYaml(const std::string& path);
  /// Same from a mapping inside a larger file (calls m.finish()).
  static BackgroundOptions fromMap(StrictMap& m);
  /// Throws ConfigError when a value is out of range; `where` names the source.
  void validate(const std::string& where) const;
};

/// What one beam's return is, compared with the background.
enum class BeamState : uint8_t {
  kNoReturn,    ///< no return / invalid: never a point
  kUnknown,     ///< no background known yet for this beam (still learning)
  kBackground,  ///< on or behind the nearest background surface
  kForeground,  ///< in front of the background: a moving point
};

struct RangeMode {
  float range_m = 0.0f;      ///< mean range [m]; +inf for the no-return mode
  float sigma_m = 0.02f;     ///< spread [m]
  float presence = 0.0f;     ///< in [0, 1]
  float seen_s = 0.0f;       ///< total time hit [s]
  float miss_s = 0.0f;       ///< time contradicted since the last hit [s]
  int flips = 0;             ///< hits right after a no-return, since the last reset
  bool background = false;
  bool noReturn() const { return std::isinf(range_m); }
};

/// The modes of one beam (a view into the model's flat per-beam storage;
/// valid until the model next learns).
class ModeSpan {
 public:
  ModeSpan(const RangeMode* first, std::size_t n) : first_(first), n_(n) {}
  const RangeMode* begin() const { return first_; }
  const RangeMode* end() const { return first_ + n_; }
  std::size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  const RangeMode& operator[](std::size_t k) const { return first_[k]; }

 private:
  const RangeMode* first_;
  std::size_t n_;
};

class BackgroundModel {
 public:
  explicit BackgroundModel(BackgroundOptions options = {});

  const BackgroundOptions& options() const { return options_; }
  /// Beams of the scans it models (0 before the first scan).
  std::size_t beams() const { return beams_; }
  const std::string& sensor() const { return sensor_; }
  /// Scans learnt so far.
  int64_t scansLearnt() const { return scans_; }

  /// Learns one scan. The first scan fixes the geometry; a scan with another
  /// beam count throws InputError naming the sensor.
  void update(const sensors::Scan& scan);
  /// Classifies every beam of `scan` against the current background (does
  /// not learn). `out` is resized to scan.size().
  void classify(const sensors::Scan& scan, std::vector<BeamState>& out) const;
  /// classify() then update(): the order a live pipeline needs, so that a
  /// return is judged before it can teach the model.
  void classifyAndUpdate(const sensors::Scan& scan, std::vector<BeamState>& out);

  /// Nearest background range of beam i [m]; +inf for open space (no-return
  /// background); NaN when the beam has no background yet.
  float nearestBackground(std::size_t i) const;
  /// Every background range of beam i, nearest first (+inf last if any).
  std::vector<float> backgroundRanges(std::size_t i) const;
  ModeSpan modes(std::size_t i) const { return {store_.data() + i * cap_, count_[i]}; }
  /// Fraction of beams that have a background [0, 1].
  double learntFraction() const;

  /// Empty-site reference learning (laflector-map --reference): the scans
  /// learnt show the site with nobody in it, so every surface hit in at
  /// least `min_fraction` of the time learnt becomes background now, without
  /// waiting for reveal's presence score (a reference of a few seconds is
  /// complete). Returns the modes promoted.
  int promoteSteady(double min_fraction = 0.3);
  /// Time learnt so far (sum of the capped scan intervals) [s].
  double learntSeconds() const { return learnt_s_; }

  /// Why scans like `scan` cannot be compared with this model (another beam
  /// count, first angle or increment: another sensor or a reconfigured
  /// one); empty when they can (or the model has no geometry yet).
  std::string geometryMismatch(const sensors::Scan& scan) const;

  /// Saves the background modes (not the candidates) with the scan
  /// geometry as YAML; load() reads it back (candidates empty).
  void save(const std::string& path) const;
  static BackgroundModel load(const std::string& path, BackgroundOptions options = {});

  float angleMinRad() const { return angle_min_rad_; }
  float angleIncrementRad() const { return angle_increment_rad_; }
  float rangeMaxM() const { return range_max_m_; }
  /// Angle of beam i in the sensor frame [rad].
  double beamAngle(std::size_t i) const {
    return static_cast<double>(angle_min_rad_) + static_cast<double>(i) * angle_increment_rad_;
  }

 private:
  struct Step;
  void init(const sensors::Scan& scan);
  double tolerance(const RangeMode& m, double r) const;
  void updateBeam(std::size_t i, float r, bool has_return, const Step& step);
  /// tolerance(m, m.range_m), as cached in tol_.
  double modeTolerance(const RangeMode& m) const;
  /// Writes mode k of beam i and its cached tolerance.
  void setMode(std::size_t i, std::size_t k, const RangeMode& m);
  /// Sets the spread of beam's background surface hit in this scan now
  /// (update() sets all of them at the end).
  void resolvePending(std::size_t beam);
  void refreshLimits();
  /// Nearest background range minus its tolerance of beam i (see limit_m_).
  float beamLimit(std::size_t i) const;
  /// A neighbouring beam has a background surface at m's range.
  bool continuesBackground(std::size_t i, const RangeMode& m) const;
  RangeMode* beamModes(std::size_t i) { return store_.data() + i * cap_; }
  const RangeMode* beamModes(std::size_t i) const { return store_.data() + i * cap_; }

  BackgroundOptions options_;
  std::string sensor_;
  std::size_t beams_ = 0;
  float angle_min_rad_ = 0.0f;
  float angle_increment_rad_ = 0.0f;
  float range_max_m_ = 0.0f;
  int64_t last_stamp_ns_ = 0;
  int64_t scans_ = 0;
  double learnt_s_ = 0.0;
  /// Per beam cap_ mode slots (one flat block, no allocation per beam or per
  /// scan); the first count_[i] of beam i are in use, in insertion order.
  std::size_t cap_ = 0;
  std::vector<RangeMode> store_;
  std::vector<uint8_t> count_;
  /// Per slot: tolerance(m, m.range_m) of its mode (kept with every write).
  std::vector<double> tol_;
  /// During update(): the background surfaces hit (beam, slot) and their
  /// new variances, whose square roots are taken together at the end; the
  /// beams whose background surfaces changed otherwise. Reused buffers.
  std::vector<std::pair<uint32_t, uint32_t>> pending_;
  std::vector<double> pending_var_;
  std::vector<uint32_t> dirty_;
  std::size_t pending_n_ = 0, dirty_n_ = 0;  ///< entries in use (the buffers have one per beam)
  /// Per beam: the previous scan had a return.
  std::vector<uint8_t> had_return_;
  /// Per beam: nearest background range minus its tolerance (+inf for open
  /// space, NaN when none), cached after each update.
  std::vector<float> limit_m_;
};

}  // namespace laflector::mapping
