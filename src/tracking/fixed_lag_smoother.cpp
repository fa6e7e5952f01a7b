#include "tracking/fixed_lag_smoother.h"

#include <algorithm>
#include <map>

#include <Eigen/Cholesky>

#include "tracking/track_filter.h"

namespace laflector::tracking {

FixedLagSmoother::FixedLagSmoother(const SmoothingOptions& options, const MotionOptions& motion, Sink sink)
    : options_(options), motion_(motion), sink_(std::move(sink)) {
  if (options_.swap_repair) {
    repair_ = std::make_unique<IdentityRepair>(options_, sink_);
    sink_ = [r = repair_.get()](int64_t stamp_ns, int64_t seq, const std::vector<TrackView>& tracks) {
      r->push(stamp_ns, seq, tracks);
    };
  }
}

void FixedLagSmoother::push(int64_t stamp_ns, int64_t update_seq, const std::vector<TrackView>& tracks) {
  if (!frames_.empty() && stamp_ns < frames_.back().stamp_ns) stamp_ns = frames_.back().stamp_ns;  // never backwards
  frames_.push_back({stamp_ns, update_seq, tracks});
  max_held_ = std::max(max_held_, frames_.size());
  const auto lag_ns = static_cast<int64_t>(options_.lag_s * 1e9);
  if (stamp_ns - frames_.front().stamp_ns >= 2 * lag_ns) smoothAndRelease(stamp_ns - lag_ns);
}

void FixedLagSmoother::flush() {
  if (!frames_.empty()) smoothAndRelease(frames_.back().stamp_ns + 1);
  if (repair_) repair_->flush();
}

void FixedLagSmoother::fillBirths() {
  // A track's first occurrence in the held frames whose born_ns lies before
  // it, within the held frames: the frames in between get its state
  // propagated back (the held block always reaches lag_s before its newest
  // frame, so a track confirmed in it has its tentative stretch held too).
  std::map<int64_t, std::size_t> first;  // id -> first frame index
  for (std::size_t f = 0; f < frames_.size(); ++f)
    for (const TrackView& t : frames_[f].tracks) first.try_emplace(t.id, f);
  for (const auto& [id, f0] : first) {
    if (f0 == 0) continue;
    const TrackView* t0 = nullptr;
    for (const TrackView& t : frames_[f0].tracks)
      if (t.id == id) t0 = &t;
    if (t0->born_ns >= frames_[f0].stamp_ns || frames_[f0 - 1].stamp_ns < t0->born_ns) continue;
    const TrackView seed = *t0;  // frames_[f].tracks grows below
    for (std::size_t f = f0; f-- > 0 && frames_[f].stamp_ns >= seed.born_ns;) {
      const double dt = static_cast<double>(frames_[f].stamp_ns - frames_[f0].stamp_ns) * 1e-9;  // < 0
      TrackView v = seed;
      v.state = TrackState::kConfirmed;
      v.x = CvKalman::transition(dt) * seed.x;
      v.P = seed.P + CvKalman::processNoise(-dt, motion_.accel_psd_m2ps3);
      v.last_seen_ns = frames_[f].stamp_ns;
      v.held = false;
      frames_[f].tracks.push_back(v);
      ++births_filled_;
    }
  }
}

void FixedLagSmoother::smoothAndRelease(int64_t until_ns) {
  if (options_.fill_births) fillBirths();
  // Occurrences of each track in the held frames, oldest first.
  std::map<int64_t, std::vector<std::pair<std::size_t, std::size_t>>> chains;
  std::size_t release = 0;
  while (release < frames_.size() && frames_[release].stamp_ns < until_ns) ++release;
  for (std::size_t f = 0; f < frames_.size(); ++f)
    for (std::size_t k = 0; k < frames_[f].tracks.size(); ++k) chains[frames_[f].tracks[k].id].push_back({f, k});
  // Smoothed copies of the frames to release.
  std::vector<std::vector<TrackView>> out(release);
  std::vector<std::vector<char>> drop(release);
  for (std::size_t f = 0; f < release; ++f) {
    out[f] = frames_[f].tracks;
    drop[f].assign(out[f].size(), 0);
  }
  const std::size_t newest = frames_.size() - 1;
  for (const auto& [id, chain] : chains) {
    if (chain.front().first >= release) continue;  // nothing of it leaves now
    // Hidden rows of a track that ended before it was seen again: the person
    // left (or was lost) while hidden; where they were is a guess, not a path.
    if (options_.drop_unresolved_hidden && chain.back().first < newest) {
      const int64_t last_seen = frames_[chain.back().first].tracks[chain.back().second].last_seen_ns;
      for (const auto& [f, k] : chain)
        if (f < release && frames_[f].tracks[k].state == TrackState::kOccluded &&
            frames_[f].tracks[k].last_seen_ns >= last_seen)
          drop[f][k] = 1;
    }
    // Published after the last detection of a track that ended unseen, not
    // held as a standing person: predictions past someone who left.
    if (options_.drop_unseen_tail && chain.back().first < newest) {
      const int64_t last_seen = frames_[chain.back().first].tracks[chain.back().second].last_seen_ns;
      for (const auto& [f, k] : chain) {
        const TrackView& v = frames_[f].tracks[k];
        if (f < release && !drop[f][k] && v.state == TrackState::kConfirmed && !v.held &&
            frames_[f].stamp_ns > last_seen && v.last_seen_ns >= last_seen) {
          drop[f][k] = 1;
          ++tail_dropped_;
        }
      }
    }
    // Backwards from the newest occurrence (its filtered state).
    Vector4d xs = frames_[chain.back().first].tracks[chain.back().second].x;
    Matrix4d Ps = frames_[chain.back().first].tracks[chain.back().second].P;
    for (std::size_t n = chain.size() - 1; n-- > 0;) {
      const auto [f, k] = chain[n];
      const TrackView& cur = frames_[f].tracks[k];
      const double dt = static_cast<double>(frames_[chain[n + 1].first].stamp_ns - frames_[f].stamp_ns) * 1e-9;
      const Matrix4d F = CvKalman::transition(dt);
      const Matrix4d Pp = F * cur.P * F.transpose() + CvKalman::processNoise(dt, motion_.accel_psd_m2ps3);
      // C = P_f F' Pp^-1 (Pp symmetric positive definite).
      const Matrix4d C = Pp.ldlt().solve(F * cur.P).transpose();
      xs = cur.x + C * (xs - F * cur.x);
      Ps = cur.P + C * (Ps - Pp) * C.transpose();
      Ps = 0.5 * (Ps + Ps.transpose());
      if (f < release) {
        out[f][k].x = xs;
        out[f][k].P = Ps;
      }
    }
  }
  if (seen_through_)
    for (std::size_t f = 0; f < release; ++f)
      for (std::size_t k = 0; k < out[f].size(); ++k) {
        if (drop[f][k] || out[f][k].state != TrackState::kOccluded) continue;
        if (!seen_through_(frames_[f].stamp_ns, out[f][k].x.head<2>())) continue;
        out[f][k].x = frames_[f].tracks[k].x;  // the online estimate, judged hidden
        out[f][k].P = frames_[f].tracks[k].P;
        ++kept_online_;
      }
  for (std::size_t f = 0; f < release; ++f) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < out[f].size(); ++k)
      if (!drop[f][k]) out[f][n++] = out[f][k];
    out[f].resize(n);
    dropped_ += static_cast<int64_t>(drop[f].size() - n);  // both rules; tail_dropped_ counts the second
    sink_(frames_[f].stamp_ns, frames_[f].update_seq, out[f]);
  }
  frames_.erase(frames_.begin(), frames_.begin() + static_cast<std::ptrdiff_t>(release));
}

}  // namespace laflector::tracking
