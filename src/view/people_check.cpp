#include "view/people_check.h"

#include <cmath>
#include <map>
#include <set>

#include "common/time.h"

namespace laflector::view {

PeopleCheck checkPeople(const site::Site& site, const Recording& rec, const ViewOptions& view,
                        const PeopleCheckOptions& o) {
  PeopleCheck out;
  if (rec.scans.empty() || !(view.fps > 0)) return out;
  const auto poses = site::sensorPoses(site);
  const double dt = 1.0 / view.fps;
  const ViewOptions drawn = drawingOptions(rec, view);
  std::vector<int64_t> newest(site.sensors.size(), -1);  // per sensor: index into rec.scans
  std::size_t next = 0;
  struct Run {
    int frames = 0;
    double from_s = 0;
  };
  std::map<int64_t, Run> runs;  // per track: current unexplained run
  const double r2 = o.radius_m * o.radius_m;
  for (double t = rec.t_begin_s; t <= rec.t_end_s + 1e-9; t += dt) {
    ++out.frames;
    while (next < rec.scans.size() && nsToSeconds(rec.scans[next].stamp_ns) <= t + 1e-9) {
      if (rec.sensor[next] >= 0) newest[static_cast<std::size_t>(rec.sensor[next])] = static_cast<int64_t>(next);
      ++next;
    }
    std::set<int64_t> drawn_now;
    for (const TrackAt& a : tracksAt(rec.tracks, t, drawn)) {
      ++out.drawn;
      drawn_now.insert(a.id);
      if (a.occluded) ++out.occluded;
      bool explained = false;
      for (std::size_t s = 0; s < newest.size() && !explained; ++s) {
        if (newest[s] < 0) continue;
        const sensors::Scan& scan = rec.scans[static_cast<std::size_t>(newest[s])];
        const Eigen::Vector2d p = poses[s].inverse() * a.p;  // sensor frame
        const double d = p.norm();
        const double inc = std::abs(static_cast<double>(scan.angle_increment_rad));
        for (std::size_t i = 0; i < scan.size() && !explained; ++i) {
          if (!scan.isReturn(i)) continue;
          const Eigen::Vector2d q = scan.point(i);
          if ((q - p).squaredNorm() <= r2) {
            explained = true;
          } else if (a.occluded && inc > 0 && d > 1e-3) {
            // A beam across their width ending well in front: they are
            // hidden (the tracker's occlusion test, fusion::ScanVisibility).
            const double da = std::remainder(scan.angle(i) - std::atan2(p.y(), p.x()), 2.0 * M_PI);
            if (std::abs(da) <= std::max(inc, std::atan2(o.person_radius_m, d)) &&
                scan.ranges_m[i] < d - o.occluder_gap_m)
              explained = true;
          }
        }
      }
      Run& run = runs[a.id];
      if (explained) {
        run.frames = 0;
        continue;
      }
      ++out.unexplained;
      if (a.occluded) ++out.unexplained_occluded;
      if (run.frames == 0) run.from_s = t;
      ++run.frames;
      const double len = run.frames * dt;
      if (len > out.longest_unexplained_s) {
        out.longest_unexplained_s = len;
        out.longest_track = a.id;
        out.longest_from_s = run.from_s;
        out.longest_at_m = a.p;
      }
    }
    // A track not drawn in this frame ends its run.
    for (auto& [id, run] : runs)
      if (!drawn_now.count(id)) run.frames = 0;
  }
  return out;
}

}  // namespace laflector::view
