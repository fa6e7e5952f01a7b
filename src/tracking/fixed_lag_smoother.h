#pragma once
/// @file Offline output of the tracker: a streaming fixed-lag
/// Rauch-Tung-Striebel smoother over the tracker's per-update snapshots.
///
/// Every snapshot (one per tracker update: the established tracks with their
/// filtered mean and covariance) is held until `lag_s` of later snapshots
/// exist, then released with each track's state smoothed backwards through
/// everything seen since (x_s(k) = x_f(k) + C_k (x_s(k+1) - F x_f(k)),
/// C_k = P_f(k) F' (F P_f(k) F' + Q)^-1, the constant-velocity F and Q of
/// MotionOptions). A hidden stretch (predictions only) is pulled onto the
/// path between where the person went out of sight and where they came back.
///
/// Memory is bounded by the lag: at most 2 * lag_s of snapshots are held,
/// whatever the recording's length. The smoother runs over the held block
/// once per lag_s (not once per snapshot), releasing its older half.
///
/// The smoother knows what the online tracker could not: whether a hidden
/// person came back. Occluded rows of a track that ended without being seen
/// again (the person left, or was lost, while hidden) are left out
/// (SmoothingOptions::drop_unresolved_hidden); a hidden stretch that ends in
/// re-acquisition is kept and smoothed.
///
/// A smoothed hidden row is checked against the scans of its time when a
/// check is set (setHiddenCheck): where no sensor's scan then had anything
/// in front of the smoothed position nor a return on it (a place the
/// sensors saw through), the path the smoother drew cannot be where the
/// hidden person was, and the row keeps the online estimate, which the
/// tracker judged hidden against those very scans (stationary_populated_2:
/// a person who walked out past the edge of the field of view, drawn 1 s
/// through open space in clear view).
///
/// With SmoothingOptions::swap_repair the smoothed snapshots go through
/// tracking::IdentityRepair before the sink: two tracks that exchanged
/// people in a close encounter get their identities back (it holds another
/// swap_max_encounter_s + 2 swap_window_s + 0.5 s).

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "tracking/identity_repair.h"
#include "tracking/tracker.h"
#include "tracking/tracker_options.h"

namespace laflector::tracking {

class FixedLagSmoother {
 public:
  /// One released snapshot: the same tracks as pushed, x and P smoothed.
  using Sink = std::function<void(int64_t stamp_ns, int64_t update_seq, const std::vector<TrackView>& tracks)>;

  FixedLagSmoother(const SmoothingOptions& options, const MotionOptions& motion, Sink sink);
  /// Snapshots in time order (a stale stamp is released as is, unsmoothed).
  void push(int64_t stamp_ns, int64_t update_seq, const std::vector<TrackView>& tracks);
  /// Releases everything held (end of the input).
  void flush();
  /// Snapshots held by the smoother (the swap repair holds its own: repair()->held()).
  std::size_t held() const { return frames_.size(); }
  std::size_t maxHeld() const { return max_held_; }
  /// The swap repair stage (null without SmoothingOptions::swap_repair).
  const IdentityRepair* repair() const { return repair_.get(); }
  /// Occluded rows left out (SmoothingOptions::drop_unresolved_hidden).
  int64_t droppedHidden() const { return dropped_ - tail_dropped_; }
  /// True when the sensors' scans at stamp_ns saw the site point p_site
  /// [m] through: nothing in front of it, no return on it.
  using SeenThrough = std::function<bool(int64_t stamp_ns, const Eigen::Vector2d& p_site)>;
  /// Checks every smoothed occluded row (see above); nullptr: none.
  void setHiddenCheck(SeenThrough check) { seen_through_ = std::move(check); }
  /// Occluded rows that kept the online estimate (setHiddenCheck).
  int64_t hiddenKeptOnline() const { return kept_online_; }
  /// Rows after a track's last detection left out (SmoothingOptions::drop_unseen_tail).
  int64_t droppedTail() const { return tail_dropped_; }
  /// Rows added before confirmations (SmoothingOptions::fill_births).
  int64_t birthsFilled() const { return births_filled_; }

 private:
  /// The RTS step of a held track occurrence towards its next occurrence,
  /// dt_ns after it (-1: none yet): the predicted covariance Pp and the
  /// gain C. Every occurrence is smoothed in two passes (the block is
  /// smoothed once per lag_s, its older half released); both depend only on
  /// the filtered covariance and dt, so the second pass takes the first's
  /// (the same values: the same operations on the same inputs) instead of
  /// another prediction and 4 x 4 LDLT solve.
  struct Gain {
    int64_t dt_ns = -1;
    Matrix4d Pp, C;
  };
  struct Frame {
    int64_t stamp_ns;
    int64_t update_seq;
    std::vector<TrackView> tracks;
    std::vector<Gain> gains;  ///< per track (sized at the first pass over the frame)
  };
  /// RTS backwards over frames_, then releases frames older than `until_ns`.
  void smoothAndRelease(int64_t until_ns);
  /// SmoothingOptions::fill_births over the held frames.
  void fillBirths();

  SmoothingOptions options_;
  MotionOptions motion_;
  Sink sink_;
  std::unique_ptr<IdentityRepair> repair_;
  std::deque<Frame> frames_;
  std::size_t max_held_ = 0;
  int64_t dropped_ = 0;
  SeenThrough seen_through_;
  int64_t kept_online_ = 0;
  int64_t births_filled_ = 0;
  int64_t tail_dropped_ = 0;
};

}  // namespace laflector::tracking
