#pragma once
/// @file TRACKS messages for tests of the consumers of `laflector_lcm.tracks_t`
/// (dashboard, live counts, MQTT, web app). Header-only: the including target
/// links the LCM types already.

#include <cstdint>
#include <utility>
#include <vector>

#include "laflector_lcm/tracks_t.hpp"

namespace laflector::testing {

/// One track at (x, y) [m] with velocity (vx, vy) [m/s], seen by no sensor.
inline laflector_lcm::track_t trackMsg(int64_t id, double x, double y, double vx = 0.0, double vy = 0.0,
                                       int8_t state = laflector_lcm::track_t::STATE_CONFIRMED) {
  laflector_lcm::track_t t{};
  t.id = id;
  t.state = state;
  t.x = x;
  t.y = y;
  t.vx = vx;
  t.vy = vy;
  t.nsensors = 0;
  return t;
}

/// A TRACKS message holding `tracks`, with ntracks matching them.
inline laflector_lcm::tracks_t tracksMsg(int64_t utime, int64_t update_seq, std::vector<laflector_lcm::track_t> tracks) {
  laflector_lcm::tracks_t m{};
  m.utime = utime;
  m.update_seq = update_seq;
  m.ntracks = static_cast<int32_t>(tracks.size());
  m.tracks = std::move(tracks);
  return m;
}

}  // namespace laflector::testing
