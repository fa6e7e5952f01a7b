#include "tracking/fixed_lag_smoother.h"

#include <algorithm>
#include <map>
#include <unordered_map>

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
  frames_.push_back({stamp_ns, update_seq, tracks, {}});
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
  std::size_t release = 0;
  while (release < frames_.size() && frames_[release].stamp_ns < until_ns) ++release;
  // Each track's first and newest occurrence in the held frames, and its
  // running smoothed state (the backward pass below visits the frames
  // newest first, each frame's tracks in reverse, so that every track meets
  // its occurrences newest first, as a backward pass along each track's own
  // chain of occurrences does: the same operations in the same order per
  // track, frames read one after the other instead of a track at a time).
  struct Chain {
    std::size_t first_f, last_f, last_k;
    Vector4d xs;
    Matrix4d Ps;
    int64_t next_ns = 0;  ///< stamp of the occurrence xs, Ps belong to
  };
  std::unordered_map<int64_t, Chain> chains;
  chains.reserve(64);
  for (std::size_t f = 0; f < frames_.size(); ++f) {
    Frame& fr = frames_[f];
    for (std::size_t k = 0; k < fr.tracks.size(); ++k) {
      auto [it, fresh] = chains.try_emplace(fr.tracks[k].id);
      if (fresh) it->second.first_f = f;
      it->second.last_f = f;
      it->second.last_k = k;
    }
    fr.gains.resize(fr.tracks.size());  // fillBirths appends tracks: the cached ones keep their index
  }
  // The frames to release are smoothed in place (they leave the block
  // below); the online estimate of their occluded rows is kept aside for
  // the hidden-row check.
  std::vector<std::vector<char>> drop(release);
  struct Online {
    std::size_t f, k;
    Vector4d x;
    Matrix4d P;
  };
  std::vector<Online> online;
  for (std::size_t f = 0; f < release; ++f) {
    const std::vector<TrackView>& ts = frames_[f].tracks;
    drop[f].assign(ts.size(), 0);
    if (seen_through_)
      for (std::size_t k = 0; k < ts.size(); ++k)
        if (ts[k].state == TrackState::kOccluded) online.push_back({f, k, ts[k].x, ts[k].P});
  }
  const std::size_t newest = frames_.size() - 1;
  for (std::size_t f = 0; f < release; ++f) {
    const Frame& fr = frames_[f];
    for (std::size_t k = 0; k < fr.tracks.size(); ++k) {
      const Chain& c = chains.find(fr.tracks[k].id)->second;
      if (c.last_f >= newest) continue;  // still going
      const int64_t last_seen = frames_[c.last_f].tracks[c.last_k].last_seen_ns;
      const TrackView& v = fr.tracks[k];
      // Hidden rows of a track that ended before it was seen again: the person
      // left (or was lost) while hidden; where they were is a guess, not a path.
      if (options_.drop_unresolved_hidden && v.state == TrackState::kOccluded && v.last_seen_ns >= last_seen)
        drop[f][k] = 1;
      // Published after the last detection of a track that ended unseen, not
      // held as a standing person: predictions past someone who left.
      if (options_.drop_unseen_tail && !drop[f][k] && v.state == TrackState::kConfirmed && !v.held &&
          fr.stamp_ns > last_seen && v.last_seen_ns >= last_seen) {
        drop[f][k] = 1;
        ++tail_dropped_;
      }
    }
  }
  // Backwards from each track's newest occurrence (its filtered state).
  for (std::size_t f = frames_.size(); f-- > 0;) {
    Frame& fr = frames_[f];
    for (std::size_t k = fr.tracks.size(); k-- > 0;) {
      TrackView& cur = fr.tracks[k];
      Chain& c = chains.find(cur.id)->second;
      if (c.first_f >= release) continue;  // nothing of it leaves now
      if (f == c.last_f && k == c.last_k) {
        c.xs = cur.x;
        c.Ps = cur.P;
        c.next_ns = fr.stamp_ns;
        continue;
      }
      const int64_t dt_ns = c.next_ns - fr.stamp_ns;
      const double dt = static_cast<double>(dt_ns) * 1e-9;
      const Matrix4d F = CvKalman::transition(dt);
      // Pp = F P_f F' + Q; C = P_f F' Pp^-1 (Pp symmetric positive definite): once per occurrence.
      Gain& g = fr.gains[k];
      if (g.dt_ns != dt_ns) {
        g.Pp = F * cur.P * F.transpose() + CvKalman::processNoise(dt, motion_.accel_psd_m2ps3);
        g.C = g.Pp.ldlt().solve(F * cur.P).transpose();
        g.dt_ns = dt_ns;
      }
      const Matrix4d& Pp = g.Pp;
      const Matrix4d& C = g.C;
      c.xs = cur.x + C * (c.xs - F * cur.x);
      c.Ps = cur.P + C * (c.Ps - Pp) * C.transpose();
      c.Ps = 0.5 * (c.Ps + c.Ps.transpose());
      c.next_ns = fr.stamp_ns;
      if (f < release) {  // (cur is not read again: the chain carries xs, Ps)
        cur.x = c.xs;
        cur.P = c.Ps;
      }
    }
  }
  for (const Online& o : online) {
    TrackView& v = frames_[o.f].tracks[o.k];
    if (drop[o.f][o.k]) continue;
    if (!seen_through_(frames_[o.f].stamp_ns, v.x.head<2>())) continue;
    v.x = o.x;  // the online estimate, judged hidden
    v.P = o.P;
    ++kept_online_;
  }
  for (std::size_t f = 0; f < release; ++f) {
    std::vector<TrackView>& ts = frames_[f].tracks;
    std::size_t n = 0;
    for (std::size_t k = 0; k < ts.size(); ++k)
      if (!drop[f][k]) {
        if (n != k) ts[n] = ts[k];
        ++n;
      }
    ts.resize(n);
    dropped_ += static_cast<int64_t>(drop[f].size() - n);  // both rules; tail_dropped_ counts the second
    sink_(frames_[f].stamp_ns, frames_[f].update_seq, ts);
  }
  frames_.erase(frames_.begin(), frames_.begin() + static_cast<std::ptrdiff_t>(release));
}

}  // namespace laflector::tracking
