#include "calibration/landscape.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include <Eigen/Eigenvalues>

namespace laflector::calibration {
namespace {

using geometry::Pose2;

bool same(const Pose2& a, const Pose2& b, const LandscapeOptions& o) {
  return std::hypot(a.x - b.x, a.y - b.y) < o.distinct_m &&
         std::abs(geometry::wrapAngle(a.yaw - b.yaw)) < geometry::degToRad(o.distinct_deg);
}

std::string relation(const Pose2& chosen, const Pose2& h) {
  const double d = std::hypot(h.x - chosen.x, h.y - chosen.y);
  const double turn = geometry::radToDeg(geometry::wrapAngle(h.yaw - chosen.yaw));
  char buf[160];
  if (std::abs(turn) < 2.0) {
    std::snprintf(buf, sizeof buf, "shifted %.2f m along (%.2f, %.2f)", d, d > 0 ? (h.x - chosen.x) / d : 0.0,
                  d > 0 ? (h.y - chosen.y) / d : 0.0);
  } else {
    std::snprintf(buf, sizeof buf, "turned %.0f deg, %.2f m away", turn, d);
  }
  return buf;
}

}  // namespace

JointScorer::JointScorer(const std::vector<std::unique_ptr<SensorModel>>& models, const CalibrationOptions& o)
    : models_(models), o_(o) {
  // The coarse points of each sensor with their normals (one per voxel).
  const double sp = o.search.coarse_point_spacing_m;
  for (const auto& m : models) {
    std::set<std::pair<long, long>> seen;
    sub_.emplace_back();
    sub_normals_.emplace_back();
    for (std::size_t k = 0; k < m->env.points.size(); ++k) {
      const Eigen::Vector2d& p = m->env.points[k];
      if (!seen.insert({static_cast<long>(std::floor(p.x() / sp)), static_cast<long>(std::floor(p.y() / sp))}).second)
        continue;
      sub_.back().push_back(p);
      sub_normals_.back().push_back(k < m->env.normals.size() ? m->env.normals[k] : Eigen::Vector2d(0, 0));
    }
  }
}

double JointScorer::pairStaticPoints(int m, const Pose2& T_site_m, int j, const Pose2& T_site_j) const {
  if (sub_[m].empty() || sub_[j].empty()) return 0.0;
  const double n = static_cast<double>(sub_[m].size() + sub_[j].size());
  return n * matchScore(models_[m]->env, models_[m]->field, sub_[m], models_[j]->env, models_[j]->field, sub_[j],
                        T_site_m.inverse() * T_site_j, o_.search);
}

PeopleEvidence JointScorer::pairPeople(int m, const Pose2& T_site_m, int j, const Pose2& T_site_j) const {
  return peopleEvidence(models_[m]->env, models_[m]->samples, T_site_m, models_[j]->env, models_[j]->samples,
                        T_site_j, o_.people);
}

JointScorer::Eval JointScorer::evaluate(const std::vector<bool>& moving, const Pose2& G,
                                        const std::vector<Pose2>& T_site, const std::vector<bool>& placed,
                                        bool with_people) const {
  Eval e;
  for (std::size_t i = 0; i < models_.size(); ++i) {
    if (!moving[i] || !placed[i]) continue;
    const Pose2 Ti = G * T_site[i];
    for (std::size_t m = 0; m < models_.size(); ++m) {
      if (moving[m] || !placed[m]) continue;
      if (!sub_[m].empty() && !sub_[i].empty()) {
        const MatchCounts c = matchCounts(models_[m]->env, models_[m]->field, sub_[m], models_[i]->env,
                                          models_[i]->field, sub_[i], T_site[m].inverse() * Ti, o_.search,
                                          &sub_normals_[m], &sub_normals_[i]);
        e.walls.matched += c.matched;
        e.walls.conflicts += c.conflicts;
      }
      if (with_people && o_.use_people) e.people += pairPeople(static_cast<int>(m), T_site[m], static_cast<int>(i), Ti);
    }
  }
  return e;
}

void wallsWeakDirection(const StaticEnvironment& env, Eigen::Vector2d* direction, double* ratio) {
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
  for (const auto& n : env.normals) info += n * n.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(info);
  *direction = es.eigenvectors().col(0);
  *ratio = es.eigenvalues()(1) > 0 ? es.eigenvalues()(0) / es.eigenvalues()(1) : 0.0;
}

SensorLandscape assessLandscape(const JointScorer& scorer, const std::vector<bool>& moving, int j,
                                const std::vector<Pose2>& T_site, const std::vector<bool>& placed,
                                const std::vector<Pose2>& candidates, const CalibrationOptions& o) {
  const LandscapeOptions& lo = o.landscape;
  SensorLandscape out;
  const Pose2 here = T_site[j];
  const Pose2 here_inv = here.inverse();
  auto score = [&](const Pose2& T) {
    PoseHypothesis h;
    h.T_site_sensor = T;
    const JointScorer::Eval e = scorer.evaluate(moving, T * here_inv, T_site, placed);
    h.matched_points = e.walls.matched;
    h.conflicts = e.walls.conflicts;
    h.people = e.people;
    return h;
  };
  auto known = [&](const Pose2& T, double within_m) {
    for (const auto& h : out.hypotheses) {
      if (std::hypot(h.T_site_sensor.x - T.x, h.T_site_sensor.y - T.y) < within_m &&
          std::abs(geometry::wrapAngle(h.T_site_sensor.yaw - T.yaw)) < geometry::degToRad(lo.distinct_deg))
        return true;
    }
    return false;
  };
  // The direction the walls leave weak (a corridor's axis), sensor frame.
  Eigen::Vector2d u_sensor;
  double ratio = 1.0;
  wallsWeakDirection(scorer.model(j).env, &u_sensor, &ratio);
  const bool slides = ratio < lo.slide_ratio;
  // A hypothesis is a pose some pairwise estimate or symmetry implies, not
  // one fitted to all the placed sensors: a degree off at 10 m puts many
  // points in another sensor's free space, and the true pose would look like
  // a misfit. The ones the people favour most and those the walls favour
  // most are first hill-climbed on the walls' score (matched surface minus
  // conflicts) against every placed sensor; where the sensor is ([0]) is
  // already refined jointly.
  auto wallsScore = [&](const Pose2& T) {
    const JointScorer::Eval e = scorer.evaluate(moving, T * here_inv, T_site, placed, false);
    return e.walls.matched - static_cast<double>(e.walls.conflicts);
  };
  auto climb = [&](Pose2 T) {
    // Along a corridor's axis more overlap scores more, which says nothing
    // of where the sensor is: there the climb moves across the axis only
    // (the people and the profile decide along it).
    const Eigen::Vector2d u = T.rotation() * u_sensor;
    const Eigen::Vector2d a = slides ? Eigen::Vector2d(-u.y(), u.x()) : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d b = slides ? Eigen::Vector2d(0, 0) : Eigen::Vector2d(0, 1);
    double step_xy = lo.refine_step_m, step_yaw = geometry::degToRad(lo.refine_step_deg);
    double best_s = wallsScore(T);
    for (int level = 0; level < lo.refine_levels; ++level) {
      for (int it = 0; it < 20; ++it) {
        Pose2 best_T = T;
        const Pose2 moves[6] = {{step_xy * a.x(), step_xy * a.y(), 0},  {-step_xy * a.x(), -step_xy * a.y(), 0},
                                {step_xy * b.x(), step_xy * b.y(), 0},  {-step_xy * b.x(), -step_xy * b.y(), 0},
                                {0, 0, step_yaw},                      {0, 0, -step_yaw}};
        for (const auto& m : moves) {
          if (m.x == 0 && m.y == 0 && m.yaw == 0) continue;
          const Pose2 c(T.x + m.x, T.y + m.y, T.yaw + m.yaw);
          const double sc = wallsScore(c);
          if (sc > best_s + 1e-9) {
            best_s = sc;
            best_T = c;
          }
        }
        if (best_T.x == T.x && best_T.y == T.y && best_T.yaw == T.yaw) break;
        T = best_T;
      }
      step_xy *= 0.5;
      step_yaw *= 0.5;
    }
    return T;
  };
  auto net = [&](const PoseHypothesis& h) {
    return h.people.agree - lo.people_miss_weight * (h.people.expected - h.people.agree);
  };
  // Refines the most promising of hypotheses [first, end).
  auto refine = [&](std::size_t first) {
    if (lo.refine_hypotheses <= 0 || first >= out.hypotheses.size()) return;
    std::vector<std::size_t> idx;
    for (std::size_t k = first; k < out.hypotheses.size(); ++k) idx.push_back(k);
    std::set<std::size_t> chosen;
    auto take = [&](auto better) {
      std::vector<std::size_t> order = idx;
      std::stable_sort(order.begin(), order.end(), better);
      for (std::size_t k = 0; k < order.size() && static_cast<int>(k) < lo.refine_hypotheses; ++k) chosen.insert(order[k]);
    };
    take([&](std::size_t a, std::size_t b) { return net(out.hypotheses[a]) > net(out.hypotheses[b]); });
    take([&](std::size_t a, std::size_t b) {
      const auto &ha = out.hypotheses[a], &hb = out.hypotheses[b];
      return ha.matched_points - ha.conflicts > hb.matched_points - hb.conflicts;
    });
    for (std::size_t k : chosen) out.hypotheses[k] = score(climb(out.hypotheses[k].T_site_sensor));
    // Two that climbed to the same pose are one.
    std::vector<PoseHypothesis> kept(out.hypotheses.begin(), out.hypotheses.begin() + static_cast<long>(first));
    for (std::size_t k = first; k < out.hypotheses.size(); ++k) {
      bool dup = false;
      for (const auto& h : kept) dup = dup || same(h.T_site_sensor, out.hypotheses[k].T_site_sensor, lo);
      if (!dup) kept.push_back(out.hypotheses[k]);
    }
    out.hypotheses.swap(kept);
  };
  out.hypotheses.push_back(score(here));
  for (const auto& c : candidates) {
    if (!known(c, lo.distinct_m)) out.hypotheses.push_back(score(c));
  }
  refine(1);
  // Which hypotheses fit the walls: enough matched surface, and about as
  // few contradictions as the most consistent one.
  // A hypothesis is supported by enough matched surface or by enough people
  // seen together (a sensor that shares no wall with the others may share
  // the people walking between them); it fits the walls when it is
  // supported and they contradict it about as little as the least
  // contradicted supported one.
  auto classify = [&] {
    double max_matched = 0.0;
    for (const auto& h : out.hypotheses) max_matched = std::max(max_matched, h.matched_points);
    const double min_matched = std::max(lo.min_matched_points, lo.min_matched_share * max_matched);
    auto supported = [&](const PoseHypothesis& h) {
      return h.matched_points >= min_matched || (o.use_people && h.people.agree >= lo.min_people_agree);
    };
    int fewest = std::numeric_limits<int>::max();
    for (const auto& h : out.hypotheses) {
      if (supported(h)) fewest = std::min(fewest, h.conflicts);
    }
    for (auto& h : out.hypotheses) {
      h.fits_walls = supported(h) && h.conflicts <= fewest + lo.margin_conflicts;
    }
  };
  classify();
  // Profile along the direction the walls leave weak (a corridor's axis)
  // through where the sensor is and through each other pose the walls fit:
  // over a flat valley, copies slid along it fit as well.
  if (slides && lo.profile_step_m > 0) {
    std::vector<Pose2> through;
    for (const auto& h : out.hypotheses) {
      if (h.fits_walls) through.push_back(h.T_site_sensor);
    }
    double lo_u = 0.0, hi_u = 0.0;
    for (const auto& p : scorer.model(j).env.points) {
      lo_u = std::min(lo_u, p.dot(u_sensor));
      hi_u = std::max(hi_u, p.dot(u_sensor));
    }
    const double reach = std::min(lo.profile_max_m, hi_u - lo_u);
    const std::size_t profiled = out.hypotheses.size();
    for (const auto& T0 : through) {
      const Eigen::Vector2d u = T0.rotation() * u_sensor;
      for (double s = lo.profile_step_m; s <= reach; s += lo.profile_step_m) {
        for (double sign : {-1.0, 1.0}) {
          const Pose2 T(T0.x + sign * s * u.x(), T0.y + sign * s * u.y(), T0.yaw);
          if (!known(T, 0.5 * lo.profile_step_m)) out.hypotheses.push_back(score(T));
        }
      }
    }
    refine(profiled);
    classify();
  }
  // People: each agreeing sample counts for a hypothesis, each person put
  // where another sensor sees nobody against it (at miss_weight: people are
  // missed now and then, behind each other or far away). A hypothesis is
  // ruled out when the best one's net count beats it by min_people_agree and
  // that one agrees in at least as many samples.
  int best = -1;
  for (std::size_t k = 0; k < out.hypotheses.size(); ++k) {
    if (!out.hypotheses[k].fits_walls) continue;
    if (best < 0 || net(out.hypotheses[k]) > net(out.hypotheses[static_cast<std::size_t>(best)])) best = static_cast<int>(k);
  }
  const bool people_speak =
      best >= 0 && out.hypotheses[static_cast<std::size_t>(best)].people.agree >= lo.min_people_agree;
  for (auto& h : out.hypotheses) {
    h.ruled_out_by_people =
        people_speak && net(h) < net(out.hypotheses[static_cast<std::size_t>(best)]) - lo.min_people_agree;
  }
  auto alive = [](const PoseHypothesis& h) { return h.fits_walls && !h.ruled_out_by_people; };
  // Keep where the sensor is while that is alive; else the best alive pose
  // (by the people when they speak, else by the fewest contradictions).
  out.winner = 0;
  if (!alive(out.hypotheses[0])) {
    int w = -1;
    for (std::size_t k = 0; k < out.hypotheses.size(); ++k) {
      const auto& h = out.hypotheses[k];
      if (!alive(h)) continue;
      if (w < 0) {
        w = static_cast<int>(k);
        continue;
      }
      const auto& b = out.hypotheses[static_cast<std::size_t>(w)];
      const bool by_walls = h.conflicts < b.conflicts || (h.conflicts == b.conflicts && h.matched_points > b.matched_points);
      const bool better = people_speak ? (net(h) > net(b) || (net(h) == net(b) && by_walls)) : by_walls;
      if (better) w = static_cast<int>(k);
    }
    if (w >= 0) out.winner = w;
  }
  const Pose2& W = out.hypotheses[static_cast<std::size_t>(out.winner)].T_site_sensor;
  out.G_winner = W * here_inv;
  for (auto& h : out.hypotheses) {
    h.relation = relation(W, h.T_site_sensor);
    if (!alive(h)) continue;
    if (!same(h.T_site_sensor, W, lo)) out.ambiguous = true;
    out.spread_m = std::max(out.spread_m, std::hypot(h.T_site_sensor.x - W.x, h.T_site_sensor.y - W.y));
    out.spread_rad = std::max(out.spread_rad, std::abs(geometry::wrapAngle(h.T_site_sensor.yaw - W.yaw)));
  }
  return out;
}

}  // namespace laflector::calibration
