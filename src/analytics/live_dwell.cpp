#include "analytics/live_dwell.h"

namespace laflector::analytics {

LiveDwell::LiveDwell(const site::Site& site, const AnalyticsOptions& options)
    : site_(site), options_(options), open_(site.zones.size()), ended_total_s_(site.zones.size(), 0.0),
      out_(site.zones.size()) {}

const std::vector<LiveZoneDwell>& LiveDwell::update(double t_s, const std::vector<LivePerson>& people) {
  for (std::size_t z = 0; z < site_.zones.size(); ++z) {
    auto& open = open_[z];
    LiveZoneDwell& d = out_[z];
    d.inside_now = 0;
    double now_total_s = 0;
    for (const auto& p : people) {
      if (!insidePolygon(site_.zones[z].polygon, Eigen::Vector2d(p.x_m, p.y_m))) continue;
      auto [it, fresh] = open.try_emplace(p.id, Visit{t_s, t_s});
      it->second.last_inside_s = t_s;
      ++d.inside_now;
      now_total_s += t_s - it->second.enter_s;
      (void)fresh;
    }
    d.dwell_now_mean_s = d.inside_now > 0 ? now_total_s / d.inside_now : 0.0;
    // A visit ends once its person has been out (or unseen) longer than the grace.
    for (auto it = open.begin(); it != open.end();) {
      if (t_s - it->second.last_inside_s > options_.zone_exit_grace_s) {
        const double duration_s = it->second.last_inside_s - it->second.enter_s;
        if (duration_s >= options_.zone_min_visit_s) {
          ++d.visits_ended;
          ended_total_s_[z] += duration_s;
        }
        it = open.erase(it);
      } else {
        ++it;
      }
    }
    d.dwell_mean_s = d.visits_ended > 0 ? ended_total_s_[z] / d.visits_ended : 0.0;
  }
  return out_;
}

}  // namespace laflector::analytics
