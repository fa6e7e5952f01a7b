#pragma once
/// @file Offline swap repair: a streaming stage after the fixed-lag smoother
/// that gives two tracks back their own identities after a close encounter
/// in which they exchanged people.
///
/// When two people pass through each other's outline (or one merged blob
/// stands for both), the online tracker can leave the pass with each track
/// on the other person. A recording knows what came after: for every
/// encounter of two published tracks (closer than swap_distance_m for at most
/// swap_max_encounter_s) the motion of each track before it (a line fitted
/// over swap_window_s of positions) is compared with the motion of each track
/// after it, under the constant-velocity model with white acceleration of
/// PSD q = swap_accel_psd_m2ps3 over the encounter's duration g:
///
///   cost(i -> j) = (|p_i + v_i g - p_j|^2 + |p_j - v_j g - p_i|^2) / (2 s_p^2) + |v_i - v_j|^2 / s_v^2
///   s_p^2 = 0.05^2 + q g^3 / 3,  s_v^2 = 0.1^2 + q g    (position and velocity variance after g)
///
/// (twice a negative log-likelihood). When keeping the tracks' pairing costs
/// more than exchanging it by at least swap_min_evidence, the two identities
/// are exchanged from the moment the tracks were closest onwards.
///
/// An encounter in which one track ended (deleted as the other's duplicate,
/// or lost in the blob) and a track was born after it, within
/// swap_birth_window_s of the encounter's end, is judged the same way with
/// the newborn track's first swap_window_s as the ended one's after piece
/// (gaps measured to each piece's own start): when exchanging wins, the
/// surviving track goes on with the ended one's identity and the newborn
/// one with the survivor's (the old track is still alive, on the other
/// person, and the person it left has a new one).
///
/// Streaming: snapshots are held for swap_max_encounter_s + 2 swap_window_s
/// + swap_birth_window_s (+0.5 s), enough to see every encounter's before and after windows; memory
/// is bounded by that window whatever the recording's length.
/// Identities are exchanged as labels (a permutation of the output ids), so
/// several encounters of one track compose in any decision order.

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <utility>
#include <vector>

#include "tracking/tracker.h"
#include "tracking/tracker_options.h"

namespace laflector::tracking {

class IdentityRepair {
 public:
  using Sink = std::function<void(int64_t stamp_ns, int64_t update_seq, const std::vector<TrackView>& tracks)>;

  IdentityRepair(const SmoothingOptions& options, Sink sink);
  /// Snapshots in time order (as the smoother releases them).
  void push(int64_t stamp_ns, int64_t update_seq, const std::vector<TrackView>& tracks);
  /// Decides what can be decided and releases everything held.
  void flush();
  std::size_t held() const { return frames_.size(); }
  std::size_t maxHeld() const { return max_held_; }
  /// Encounters judged (both tracks seen before and after) and identities exchanged.
  int64_t encountersJudged() const { return judged_; }
  int64_t swapsRepaired() const { return swaps_; }
  /// Of those, exchanges with a track born after the encounter (SmoothingOptions::swap_birth_window_s).
  int64_t birthSwapsRepaired() const { return birth_swaps_; }

 private:
  struct Frame {
    int64_t stamp_ns;
    int64_t update_seq;
    std::vector<TrackView> tracks;  ///< ids are output labels
    std::vector<int64_t> raw;       ///< the tracker's ids, per track
  };
  struct Encounter {
    int64_t a = 0, b = 0;           ///< raw ids, a < b
    int64_t start_ns = 0, end_ns = 0, closest_ns = 0;
    double closest_m = 0.0;
    bool too_long = false;
    int64_t refreshed = 0;          ///< frame counter of the last close frame
  };
  struct Motion {
    Eigen::Vector2d p, v;
  };
  bool fit(int64_t raw, int64_t t0_ns, int64_t t1_ns, int64_t ref_ns, Motion& m) const;
  void decide(const Encounter& e);
  /// Twice the negative log-likelihood that `after` continues `before` g seconds later.
  double cost(const Motion& before, const Motion& after, double g) const;
  void exchange(int64_t raw_a, int64_t raw_b, int64_t from_ns);
  /// The labels raw ids carry at from_ns (held frames, else label_).
  int64_t labelAt(int64_t raw, int64_t from_ns) const;
  /// Applies a permutation of output labels to every held frame from
  /// from_ns on and to every raw id's label for the frames to come.
  void permute(const std::map<int64_t, int64_t>& sigma, int64_t from_ns);
  /// An encounter of which one track ended: a track born just after it is
  /// judged as the ended one's after piece (SmoothingOptions::swap_birth_window_s).
  void decideWithBirth(const Encounter& e, const Motion& pa, const Motion& pb, bool a_goes_on);
  /// raw has a published row in a held frame after t_ns.
  bool publishedAfter(int64_t raw, int64_t t_ns) const;
  void release(int64_t until_ns);

  SmoothingOptions options_;
  Sink sink_;
  std::deque<Frame> frames_;
  std::map<int64_t, int64_t> label_;      ///< raw id -> output id (absent: the raw id)
  std::map<int64_t, int64_t> last_seen_;  ///< raw id -> stamp of its last frame
  std::map<int64_t, int64_t> first_seen_; ///< raw id -> stamp of its first frame
  std::map<std::pair<int64_t, int64_t>, Encounter> open_;
  std::vector<Encounter> pending_;        ///< closed, waiting for the window after
  int64_t frame_counter_ = 0;
  std::size_t max_held_ = 0;
  int64_t judged_ = 0, swaps_ = 0, birth_swaps_ = 0;
};

}  // namespace laflector::tracking
