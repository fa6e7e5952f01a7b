#include "eval/standing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>

namespace laflector::eval {

StandingResult computeStanding(const std::vector<GtSample>& gt, const Sequence& seq, const ClearMotResult& mot,
                               const StandingOptions& options) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  StandingResult r;
  const std::size_t n = seq.person_ids.size();
  r.recall.assign(n, nan);
  r.standing.assign(n, false);
  r.min_recall = nan;
  r.mean_recall = nan;
  for (std::size_t p = 0; p < n && p < mot.persons.size(); ++p) {
    const auto& ps = mot.persons[p];
    if (ps.frames_present > 0)
      r.recall[p] = static_cast<double>(ps.frames_matched) / static_cast<double>(ps.frames_present);
  }
  // Every row of every person (filtered or not), and every GT time.
  std::set<double> times;
  std::map<std::string, std::vector<const GtSample*>> rows;
  for (const auto& s : gt) {
    if (!std::isfinite(s.t_s) || !std::isfinite(s.p.x_m) || !std::isfinite(s.p.y_m)) continue;
    times.insert(s.t_s);
    rows[s.person_id].push_back(&s);
  }
  double sum = 0.0;
  for (std::size_t p = 0; p < n; ++p) {
    const auto it = rows.find(seq.person_ids[p]);
    if (it == rows.end()) continue;
    std::set<double> own;
    double mx = 0.0, my = 0.0;
    for (const GtSample* s : it->second) {
      own.insert(s->t_s);
      mx += s->p.x_m;
      my += s->p.y_m;
    }
    if (own.size() != times.size()) continue;
    mx /= static_cast<double>(it->second.size());
    my /= static_cast<double>(it->second.size());
    bool still = true;
    for (const GtSample* s : it->second)
      still = still && std::hypot(s->p.x_m - mx, s->p.y_m - my) <= options.max_radius_m;
    r.standing[p] = still;
    if (!still || !std::isfinite(r.recall[p])) continue;
    ++r.people;
    sum += r.recall[p];
    r.min_recall = r.people == 1 ? r.recall[p] : std::min(r.min_recall, r.recall[p]);
  }
  if (r.people > 0) r.mean_recall = sum / static_cast<double>(r.people);
  return r;
}

}  // namespace laflector::eval
