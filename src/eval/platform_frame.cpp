#include "eval/platform_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace laflector::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace

std::vector<GtSample> labelsAsGroundTruth(const std::vector<LabelSample>& labels) {
  std::vector<GtSample> out;
  out.reserve(labels.size());
  for (const auto& l : labels) {
    GtSample g;
    g.t_s = static_cast<double>(l.stamp_ns) * 1e-9;
    g.person_id = l.tag;
    g.p = l.p;
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<TrackSample> tracksInPlatformFrame(const std::vector<TrackSample>& tracks, std::vector<PoseSample> poses,
                                               SkipCounter& skips, double max_gap_s) {
  std::sort(poses.begin(), poses.end(), [](const PoseSample& a, const PoseSample& b) { return a.t_s < b.t_s; });
  std::vector<TrackSample> out;
  out.reserve(tracks.size());
  for (const auto& r : tracks) {
    const auto it = std::lower_bound(poses.begin(), poses.end(), r.t_s,
                                     [](const PoseSample& p, double t) { return p.t_s < t; });
    const PoseSample* a = it != poses.begin() ? &*(it - 1) : nullptr;
    const PoseSample* b = it != poses.end() ? &*it : nullptr;
    PoseSample T;
    if (b && std::abs(b->t_s - r.t_s) <= 1e-7) {
      T = *b;
    } else if (a && b && b->t_s - a->t_s <= 2.0 * max_gap_s) {
      const double f = (r.t_s - a->t_s) / (b->t_s - a->t_s);
      T.p = {a->p.x_m + f * (b->p.x_m - a->p.x_m), a->p.y_m + f * (b->p.y_m - a->p.y_m)};
      T.yaw_rad = a->yaw_rad + f * wrap(b->yaw_rad - a->yaw_rad);
    } else if (a && r.t_s - a->t_s <= max_gap_s) {
      T = *a;
    } else if (b && b->t_s - r.t_s <= max_gap_s) {
      T = *b;
    } else {
      char t[32];
      std::snprintf(t, sizeof(t), "%.6f", r.t_s);
      skips.skip("no platform pose at the row's time", std::string("track ") + r.track_id + " at t " + t);
      continue;
    }
    const double c = std::cos(T.yaw_rad), s = std::sin(T.yaw_rad);
    const double dx = r.p.x_m - T.p.x_m, dy = r.p.y_m - T.p.y_m;
    TrackSample q = r;
    q.p = {c * dx + s * dy, -s * dx + c * dy};
    q.vx_mps = c * r.vx_mps + s * r.vy_mps;
    q.vy_mps = -s * r.vx_mps + c * r.vy_mps;
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace laflector::eval
