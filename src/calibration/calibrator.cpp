#include "calibration/calibrator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <ceres/ceres.h>
#include <Eigen/Eigenvalues>

#include "calibration/cost_functions.h"
#include "calibration/landscape.h"
#include "common/error.h"

namespace laflector::calibration {
namespace {

using geometry::Pose2;

// Evenly spaced indices, at most max_n of them.
std::vector<std::size_t> strided(std::size_t n, int max_n) {
  std::vector<std::size_t> out;
  if (max_n <= 0 || static_cast<int>(n) <= max_n) {
    for (std::size_t k = 0; k < n; ++k) out.push_back(k);
    return out;
  }
  const double step = static_cast<double>(n) / max_n;
  for (int k = 0; k < max_n; ++k) out.push_back(static_cast<std::size_t>(k * step));
  return out;
}

bool near(const Pose2& a, const Pose2& b, double m, double rad) {
  return std::hypot(a.x - b.x, a.y - b.y) < m && std::abs(geometry::wrapAngle(a.yaw - b.yaw)) < rad;
}

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// Whether sensor m sees a static surface at q (its own frame) within `gate`:
// near its field, and its beam at q's bearing ends there. A floor plan (a
// model without beams) sees every surface it has.
bool seesSurface(const SensorModel& m, const Eigen::Vector2d& q, double gate) {
  if (m.field.empty() || m.field.distance(q) > gate) return false;
  if (m.env.beams() == 0) return true;
  const double r = m.env.staticRangeAt(std::atan2(q.y(), q.x()));
  return std::isfinite(r) && std::abs(r - q.norm()) <= gate;
}

// Ambiguity from the landscape, and what to record to fix a sensor that is
// not well constrained.
void describeQuality(CalibrationResult& res, const std::vector<std::unique_ptr<SensorModel>>& models,
                     const std::vector<bool>& fixed, const CalibrationOptions& o) {
  const int n = static_cast<int>(models.size());
  for (int i = 0; i < n; ++i) {
    SensorQuality& q = res.quality[i];
    if (fixed[i] || q.verdict == "unplaced") continue;
    const Pose2& T = res.T_site_sensor[i];
    if (q.people_contradict) {
      q.well_constrained = false;
      q.verdict = "contradicted";
      q.warning = "people contradict this pose: most people it saw fall where " + q.people_contradicted_by +
                  " sees open floor and nobody (or the other way round); the pose is probably wrong" +
                  (q.warning.empty() ? "" : "; " + q.warning);
    }
    if (q.ambiguous) {
      q.well_constrained = false;
      q.verdict = "ambiguous";
      q.sigma_xy_m = std::max(q.sigma_xy_m, q.landscape_spread_m);
      q.sigma_yaw_rad = std::max(q.sigma_yaw_rad, q.landscape_spread_rad);
      std::string alts;
      int shown = 0, alive = 0;
      for (const auto& h : q.alternatives) {
        if (h.ruled_out_by_people) continue;
        ++alive;
        if (shown++ >= 3) continue;
        alts += std::string(alts.empty() ? "" : "; ") +
                fmt("(%.2f, %.2f, %.1f deg) ", h.T_site_sensor.x, h.T_site_sensor.y,
                    geometry::radToDeg(h.T_site_sensor.yaw)) +
                h.relation;
      }
      std::string w = fmt("ambiguous: the walls fit %.0f other pose(s) as well as this one: ", alive) + alts;
      if (alive > shown) w += fmt("; and %.0f more", alive - shown);
      w += fmt("; people seen together with another sensor: %.0f (%.0f of %.0f samples agree), too few to decide",
               q.people.shared_people, q.people.agree, q.people.expected);
      q.warning = q.warning.empty() ? w : w + "; " + q.warning;
    }
    if (q.well_constrained) continue;
    // The partner: the nearest sensor that is placed well (else any other).
    int partner = -1;
    double best = 1e18;
    for (int pass = 0; pass < 2 && partner < 0; ++pass) {
      for (int m = 0; m < n; ++m) {
        if (m == i || models[m]->env.beams() == 0 || res.quality[m].verdict == "unplaced") continue;
        if (pass == 0 && !res.quality[m].well_constrained) continue;
        const double d = std::hypot(res.T_site_sensor[m].x - T.x, res.T_site_sensor[m].y - T.y);
        if (d < best) {
          best = d;
          partner = m;
        }
      }
    }
    if (partner < 0) continue;
    Eigen::Vector2d u;
    double ratio = 1.0;
    wallsWeakDirection(models[i]->env, &u, &ratio);
    u = T.rotation() * u;
    std::string along;
    if (ratio < o.landscape.slide_ratio) {
      along = fmt(" along the corridor (direction (%.2f, %.2f))", u.x(), u.y());
    } else if (q.covariance_ok && q.walls_sigma_xy_m > o.quality.max_sigma_xy_m) {
      along = fmt(" along (%.2f, %.2f), the direction the walls leave weak", q.walls_weak_direction.x(),
                  q.walls_weak_direction.y());
    }
    q.advice = "record people walking from " + res.sensors[partner] + " to " + res.sensors[i] + along +
               ", through both views, so that both sensors see the same person at the same time";
  }
}

struct PeopleLink {
  int i, j;
  std::vector<CentroidPair> pairs;
};

}  // namespace

SensorModel buildSensorModel(const SensorRecording& rec, const CalibrationOptions& o) {
  SensorModel m;
  m.sensor = rec.sensor;
  m.env = buildStaticEnvironment(rec.scans, o.environment);
  m.env.sensor = rec.sensor;
  m.field = LikelihoodField(m.env.points, m.env.segments, o.field);
  if (o.use_people) {
    std::vector<std::vector<MovingCluster>> per_scan;
    per_scan.reserve(rec.scans.size());
    for (const auto& s : rec.scans) {
      per_scan.push_back(movingClusters(s, m.env, o.people.moving));
      m.moving_clusters += static_cast<int>(per_scan.back().size());
    }
    m.tracks = buildTracklets(per_scan, o.people);
    m.samples = peopleSamples(m.tracks, o.people.evidence_window_s);
  }
  return m;
}

SensorModel floorPlanModel(const std::string& name, const std::vector<Eigen::Vector2d>& occupied,
                           const CalibrationOptions& o) {
  SensorModel m;
  m.sensor = name;
  m.env.sensor = name;
  m.env.points = subsamplePoints(occupied, o.environment.point_spacing_m);
  // Normals by PCA over the neighbours in a hash grid (sign is irrelevant).
  const double rad = std::max(o.environment.normal_radius_m, 2.0 * o.environment.point_spacing_m);
  std::map<std::pair<long, long>, std::vector<std::size_t>> cells;
  auto key = [&](const Eigen::Vector2d& p) {
    return std::make_pair(static_cast<long>(std::floor(p.x() / rad)), static_cast<long>(std::floor(p.y() / rad)));
  };
  for (std::size_t k = 0; k < m.env.points.size(); ++k) cells[key(m.env.points[k])].push_back(k);
  for (const auto& p : m.env.points) {
    const auto c = key(p);
    Eigen::Vector2d mean(0, 0);
    std::vector<Eigen::Vector2d> nb;
    for (long dx = -1; dx <= 1; ++dx) {
      for (long dy = -1; dy <= 1; ++dy) {
        const auto it = cells.find({c.first + dx, c.second + dy});
        if (it == cells.end()) continue;
        for (std::size_t k : it->second) {
          if ((m.env.points[k] - p).norm() <= rad) nb.push_back(m.env.points[k]);
        }
      }
    }
    Eigen::Vector2d n(0, 0);
    if (nb.size() >= 3) {
      for (const auto& q : nb) mean += q;
      mean /= static_cast<double>(nb.size());
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      for (const auto& q : nb) cov += (q - mean) * (q - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
      n = es.eigenvectors().col(0);
    }
    m.env.normals.push_back(n);
  }
  m.field = LikelihoodField(m.env.points, {}, o.field);
  return m;
}

CalibrationResult refinePoses(const std::vector<std::unique_ptr<SensorModel>>& models,
                              const std::vector<Pose2>& initial, const std::vector<bool>& fixed,
                              const CalibrationOptions& o) {
  const int n = static_cast<int>(models.size());
  const RefineOptions& ro = o.refine;
  CalibrationResult res;
  for (const auto& m : models) res.sensors.push_back(m->sensor);
  res.initial = initial;
  res.T_site_sensor = initial;
  res.quality.resize(n);

  std::vector<std::vector<Eigen::Vector2d>> pts(n), nrm(n);
  for (int i = 0; i < n; ++i) {
    for (std::size_t k : strided(models[i]->env.points.size(), ro.max_points_per_sensor)) {
      pts[i].push_back(models[i]->env.points[k]);
      nrm[i].push_back(models[i]->env.normals[k]);
    }
  }
  std::vector<PeopleLink> people;
  if (o.use_people) {
    std::vector<int> min_legs(n, 1);
    for (int i = 0; i < n; ++i) {
      if (twoLegShare(models[i]->tracks) >= ro.two_leg_sensor_share) min_legs[i] = ro.people_min_legs;
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        PeopleLink l{i, j, timeAlignedPairs(models[i]->tracks, models[j]->tracks, o.people, min_legs[i], min_legs[j])};
        if ((min_legs[i] > 1 || min_legs[j] > 1) && static_cast<int>(l.pairs.size()) < ro.min_two_leg_pairs) {
          l.pairs = timeAlignedPairs(models[i]->tracks, models[j]->tracks, o.people);
        }
        if (static_cast<int>(l.pairs.size()) > ro.max_people_pairs) {
          std::vector<CentroidPair> sub;
          const double step = static_cast<double>(l.pairs.size()) / ro.max_people_pairs;
          for (int k = 0; k < ro.max_people_pairs; ++k) sub.push_back(l.pairs[static_cast<std::size_t>(k * step)]);
          l.pairs.swap(sub);
        }
        if (!l.pairs.empty()) people.push_back(std::move(l));
      }
    }
  }

  std::vector<std::array<double, 2>> xy(n);
  std::vector<double> yaw(n);
  for (int i = 0; i < n; ++i) {
    xy[i] = {initial[i].x, initial[i].y};
    yaw[i] = initial[i].yaw;
  }
  double gate = ro.visibility_gate_m;
  double pgate = ro.people_gate_m;
  // The people's residual scale is measured, not assumed: a centroid is the
  // visible legs' (one may hide the other), ~10 cm off the body centre, far
  // more than the walls' points. After each round the pairs within the gate
  // give their RMS, the scale of the next round and of the covariance (never
  // below people_sigma_m). The Cauchy knee stays where it is in metres.
  // Each sensor pair gets its own measured scale (a pair seeing people far
  // out, in single legs, is not as precise as one seeing them near, in two);
  // a pair with too few gated pairs takes the scale of all of them.
  double psigma = ro.people_sigma_m;
  std::vector<double> link_sigma(people.size(), ro.people_sigma_m);
  auto peopleRms = [&](const std::vector<Pose2>& T, double gate_m, int* count, int only = -1) {
    double ss = 0.0;
    int c = 0;
    for (std::size_t li = 0; li < people.size(); ++li) {
      const auto& l = people[li];
      if (only >= 0 && static_cast<int>(li) != only) continue;
      if (fixed[l.i] && fixed[l.j]) continue;
      for (const auto& p : l.pairs) {
        const double d = (T[l.i] * p.a_i - T[l.j] * p.b_j).norm();
        if (d > gate_m) continue;
        ss += d * d;
        ++c;
      }
    }
    if (count) *count = c;
    return c ? std::sqrt(ss / c) : 0.0;
  };
  std::unique_ptr<ceres::Problem> problem;
  std::vector<int> point_terms(n, 0), people_terms(n, 0);
  for (int round = 0; round < std::max(1, ro.outer_iterations); ++round) {
    const bool last = round + 1 >= std::max(1, ro.outer_iterations);
    problem = std::make_unique<ceres::Problem>();
    std::fill(point_terms.begin(), point_terms.end(), 0);
    std::fill(people_terms.begin(), people_terms.end(), 0);
    for (int i = 0; i < n; ++i) {
      problem->AddParameterBlock(xy[i].data(), 2);
      problem->AddParameterBlock(&yaw[i], 1);
      problem->SetManifold(&yaw[i], angleManifold());
    }
    std::vector<Pose2> T(n);
    for (int i = 0; i < n; ++i) T[i] = Pose2(xy[i][0], xy[i][1], yaw[i]);
    // Static points of i against j's field, where j sees the same surface.
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j || models[j]->field.empty()) continue;
        if (fixed[i] && fixed[j]) continue;
        const Pose2 T_j_i = T[j].inverse() * T[i];
        for (const auto& p : pts[i]) {
          if (!seesSurface(*models[j], T_j_i * p, gate)) continue;
          problem->AddResidualBlock(pointToFieldCost(models[j]->field, p, ro.point_sigma_m),
                                    new ceres::CauchyLoss(ro.point_loss_scale), xy[i].data(), &yaw[i],
                                    xy[j].data(), &yaw[j]);
          ++point_terms[i];
          ++point_terms[j];
        }
      }
    }
    // People seen by both sensors at the same time.
    for (std::size_t li = 0; li < people.size(); ++li) {
      const auto& l = people[li];
      if (fixed[l.i] && fixed[l.j]) continue;
      const double ls = link_sigma[li];
      for (const auto& c : l.pairs) {
        if ((T[l.i] * c.a_i - T[l.j] * c.b_j).norm() > pgate) continue;
        problem->AddResidualBlock(centroidPairCost(c.a_i, c.b_j, ls),
                                  new ceres::CauchyLoss(ro.people_loss_scale * ro.people_sigma_m / ls),
                                  xy[l.i].data(), &yaw[l.i],
                                  xy[l.j].data(), &yaw[l.j]);
        ++people_terms[l.i];
        ++people_terms[l.j];
      }
    }
    // Gauge: the pinned sensor(s) (or the reference map) fix the site frame;
    // without this the problem is invariant to a global rigid motion.
    for (int i = 0; i < n; ++i) {
      if (fixed[i]) {
        problem->SetParameterBlockConstant(xy[i].data());
        problem->SetParameterBlockConstant(&yaw[i]);
      }
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = ro.max_iterations;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, problem.get(), &summary);
    res.iterations += static_cast<int>(summary.iterations.size());
    if (last) {
      res.converged = summary.termination_type == ceres::CONVERGENCE;
      res.usable = summary.IsSolutionUsable();
      res.solver_summary = summary.BriefReport();
    }
    gate = std::max(ro.min_visibility_gate_m, gate * 0.5);
    pgate = std::max(ro.min_people_gate_m, pgate * 0.5);
    std::vector<Pose2> solved(n);
    for (int i = 0; i < n; ++i) solved[i] = Pose2(xy[i][0], xy[i][1], yaw[i]);
    int cnt = 0;
    const double rms = peopleRms(solved, pgate, &cnt);
    if (cnt >= ro.min_people_pairs_for_sigma) psigma = std::max(ro.people_sigma_m, rms);
    for (std::size_t li = 0; li < people.size(); ++li) {
      int lc = 0;
      const double lr = peopleRms(solved, pgate, &lc, static_cast<int>(li));
      link_sigma[li] = lc >= ro.min_people_pairs_for_sigma ? std::max(ro.people_sigma_m, lr) : psigma;
    }
  }
  res.people_sigma_m = psigma;
  for (int i = 0; i < n; ++i) res.T_site_sensor[i] = Pose2(xy[i][0], xy[i][1], yaw[i]);

  // Quality: residuals, overlap, covariance.
  const auto& T = res.T_site_sensor;
  for (int i = 0; i < n; ++i) {
    SensorQuality& q = res.quality[i];
    q.sensor = models[i]->sensor;
    q.pinned = fixed[i];
    double ss = 0.0;
    int cnt = 0, overl = 0;
    for (const auto& p : pts[i]) {
      double best = 1e9;
      bool seen = false;
      for (int j = 0; j < n; ++j) {
        if (j == i || models[j]->field.empty()) continue;
        const Eigen::Vector2d qj = T[j].inverse() * (T[i] * p);
        const double d = models[j]->field.distance(qj);
        best = std::min(best, d);
        seen = seen || seesSurface(*models[j], qj, ro.min_visibility_gate_m);
      }
      if (best < o.quality.overlap_distance_m) ++overl;
      if (seen) {
        ss += best * best;
        ++cnt;
      }
    }
    q.residual_points = cnt;
    q.residual_rms_m = cnt ? std::sqrt(ss / cnt) : -1.0;
    q.overlap_fraction = pts[i].empty() ? 0.0 : static_cast<double>(overl) / pts[i].size();
    double pss = 0.0;
    int pc = 0;
    for (const auto& l : people) {
      if (l.i != i && l.j != i) continue;
      for (const auto& c : l.pairs) {
        const double d = (T[l.i] * c.a_i - T[l.j] * c.b_j).norm();
        if (d > pgate) continue;
        pss += d * d;
        ++pc;
      }
    }
    q.people_pairs = pc;
    q.people_rms_m = pc ? std::sqrt(pss / pc) : -1.0;
  }

  // Covariance of every free pose (tangent space for yaw), from the
  // linearised problem at the solution: point-to-plane terms for the matched
  // static points (the unsigned distance field's own gradient vanishes on the
  // surface) and the gated centroid pairs, all at their sigma.
  // The problem is tiny (3 parameters per free sensor), so the information
  // matrix is assembled here from each term's Jacobian and inverted with an
  // eigendecomposition: a direction it leaves (near) free (a sensor with no
  // wall shared in the walls-only case, a corridor's axis) makes only the
  // sensors involved undetermined, quietly; ceres::Covariance fails for all
  // of them and logs "near rank deficient" on stderr. The yaw manifold's
  // tangent is the angle itself, so the ambient Jacobian is the tangent one.
  struct Cov {
    std::vector<bool> ok;  ///< per sensor: its pose is determined
    std::vector<int> terms;
    std::vector<Eigen::Matrix3d> c;
  };
  // with_people = false: what the walls alone pin.
  auto covariance = [&](bool with_people) {
    Cov out;
    out.ok.assign(n, false);
    out.terms.assign(n, 0);
    out.c.assign(n, Eigen::Matrix3d::Zero());
    std::vector<int> col(n, -1);
    int m = 0;
    for (int i = 0; i < n; ++i) {
      if (!fixed[i]) col[i] = 3 * m++;
    }
    if (m == 0) return out;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 * m, 3 * m);
    // Adds J^T J of one term between sensors i and j (blocks xy_i, yaw_i, xy_j, yaw_j).
    auto add = [&](ceres::CostFunction* raw, int i, int j) {
      const std::unique_ptr<ceres::CostFunction> f(raw);
      const int nr = f->num_residuals();
      double* params[4] = {xy[i].data(), &yaw[i], xy[j].data(), &yaw[j]};
      std::vector<double> r(static_cast<std::size_t>(nr)), j0(2 * nr), j1(nr), j2(2 * nr), j3(nr);
      double* jac[4] = {j0.data(), j1.data(), j2.data(), j3.data()};
      if (!f->Evaluate(params, r.data(), jac)) return;
      Eigen::MatrixXd Ji(nr, 3), Jj(nr, 3);
      for (int k = 0; k < nr; ++k) {
        Ji.row(k) << j0[2 * k], j0[2 * k + 1], j1[k];
        Jj.row(k) << j2[2 * k], j2[2 * k + 1], j3[k];
      }
      const int ci = col[i], cj = col[j];
      if (ci >= 0) H.block<3, 3>(ci, ci) += Ji.transpose() * Ji;
      if (cj >= 0) H.block<3, 3>(cj, cj) += Jj.transpose() * Jj;
      if (ci >= 0 && cj >= 0) {
        H.block<3, 3>(ci, cj) += Ji.transpose() * Jj;
        H.block<3, 3>(cj, ci) += Jj.transpose() * Ji;
      }
      ++out.terms[i];
      ++out.terms[j];
    };
    const double g = ro.min_visibility_gate_m;
    for (int i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < pts[i].size(); ++k) {
        const Eigen::Vector2d& p = pts[i][k];
        for (int j = 0; j < n; ++j) {
          if (j == i || models[j]->field.empty() || (fixed[i] && fixed[j])) continue;
          const Pose2 T_j_i = T[j].inverse() * T[i];
          const Eigen::Vector2d qj = T_j_i * p;
          if (!seesSurface(*models[j], qj, g)) continue;
          const Eigen::Vector2d nj = T_j_i.rotation() * nrm[i][k];
          add(pointToPlaneCost(nj, qj, p, ro.point_sigma_m), i, j);
        }
      }
    }
    if (with_people) {
      for (std::size_t li = 0; li < people.size(); ++li) {
        const auto& l = people[li];
        if (fixed[l.i] && fixed[l.j]) continue;
        for (const auto& c : l.pairs) {
          if ((T[l.i] * c.a_i - T[l.j] * c.b_j).norm() > ro.min_people_gate_m) continue;
          add(centroidPairCost(c.a_i, c.b_j, link_sigma[li]), l.i, l.j);
        }
      }
    }
    // Pseudo-inverse over the directions with information (eigenvalues
    // above 1e-12 of the largest, Ceres' default reciprocal condition
    // number); a sensor with a share of a direction below it is undetermined.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
    const Eigen::VectorXd& lambda = es.eigenvalues();
    const double lmax = lambda.maxCoeff();
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(3 * m, 3 * m);
    std::vector<bool> free_dir(n, false);
    for (int k = 0; k < 3 * m; ++k) {
      const Eigen::VectorXd v = es.eigenvectors().col(k);
      if (lmax > 0 && lambda(k) > 1e-12 * lmax) {
        C += v * v.transpose() / lambda(k);
        continue;
      }
      for (int i = 0; i < n; ++i) {
        if (col[i] >= 0 && v.segment<3>(col[i]).norm() > 1e-6) free_dir[i] = true;
      }
    }
    for (int i = 0; i < n; ++i) {
      if (col[i] < 0 || out.terms[i] == 0 || free_dir[i]) continue;
      out.ok[i] = true;
      out.c[i] = C.block<3, 3>(col[i], col[i]);
    }
    return out;
  };
  const Cov full = covariance(true);
  const Cov walls = o.use_people ? covariance(false) : full;
  const std::vector<int>& lin_terms = full.terms;
  const double max_yaw = geometry::degToRad(o.quality.max_sigma_yaw_deg);
  for (int i = 0; i < n; ++i) {
    SensorQuality& q = res.quality[i];
    if (fixed[i]) {
      q.covariance_ok = true;
      q.sigma_xy_m = 0.0;
      q.sigma_yaw_rad = 0.0;
      q.well_constrained = true;
      q.verdict = "pinned";
      continue;
    }
    q.verdict = "weak";
    if (point_terms[i] + people_terms[i] == 0 || lin_terms[i] == 0) {
      q.warning = "no shared view: no static surface and no person seen together with another sensor";
      q.verdict = "unplaced";
      continue;
    }
    if (!full.ok[i]) {
      q.warning = "pose not determined: the information matrix is singular (single wall, corridor or no shared view)";
      continue;
    }
    q.covariance = full.c[i];
    q.covariance_ok = true;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(q.covariance.topLeftCorner<2, 2>());
    q.sigma_xy_m = std::sqrt(std::max(0.0, es.eigenvalues()(1)));
    q.weak_direction = es.eigenvectors().col(1);
    q.sigma_yaw_rad = std::sqrt(std::max(0.0, q.covariance(2, 2)));
    if (walls.ok[i]) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> ew(walls.c[i].topLeftCorner<2, 2>());
      q.walls_sigma_xy_m = std::sqrt(std::max(0.0, ew.eigenvalues()(1)));
      q.walls_weak_direction = ew.eigenvectors().col(1);
      q.walls_sigma_yaw_rad = std::sqrt(std::max(0.0, walls.c[i](2, 2)));
    }
    const double sigma_min = std::sqrt(std::max(0.0, es.eigenvalues()(0)));
    std::string w;
    if (q.sigma_xy_m > o.quality.max_sigma_xy_m) {
      w += fmt("position poorly constrained along (%.2f, %.2f): sigma %.3f m", q.weak_direction.x(),
               q.weak_direction.y(), q.sigma_xy_m);
      if (q.sigma_xy_m > 5.0 * sigma_min) w += " (corridor or single wall?)";
    }
    if (q.sigma_yaw_rad > max_yaw) {
      if (!w.empty()) w += "; ";
      w += fmt("yaw poorly constrained: sigma %.2f deg", geometry::radToDeg(q.sigma_yaw_rad));
    }
    q.warning = w;
    q.well_constrained = w.empty();
    q.verdict = q.well_constrained ? "ok" : "weak";
  }
  return res;
}

CalibrationResult calibrateModels(const std::vector<std::unique_ptr<SensorModel>>& models,
                                  const CalibrationOptions& o) {
  const int n = static_cast<int>(models.size());
  int root = 0;
  if (!o.pinned_sensor.empty()) {
    root = -1;
    for (int i = 0; i < n; ++i) {
      if (models[i]->sensor == o.pinned_sensor) root = i;
    }
    if (root < 0) throw ConfigError("calibration: pinned sensor '" + o.pinned_sensor + "' is not in the recording");
  }

  // Pairwise estimates: the ranked static candidates and the people estimate.
  std::vector<PairEdge> edges;
  struct Hyp {
    Pose2 T_i_j;
    std::string source;
  };
  std::map<std::pair<int, int>, std::vector<Hyp>> hyps;
  std::map<std::pair<int, int>, std::vector<CentroidPair>> ppairs;
  std::map<std::pair<int, int>, std::vector<Pose2>> all_hyps;  // for the landscape
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      PairEdge e;
      e.i = i;
      e.j = j;
      const PairMatch sm = correlativeSearch(models[i]->env, models[i]->field, models[j]->env, models[j]->field, o.search);
      e.static_overlap = sm.match_fraction;
      e.static_ambiguous = sm.ambiguous;
      PeopleMatch pm;
      if (o.use_people) {
        ppairs[{i, j}] = timeAlignedPairs(models[i]->tracks, models[j]->tracks, o.people);
        pm = matchPeople(ppairs[{i, j}], o.people);
        e.people_inliers = pm.inliers;
        e.people_ambiguous = pm.ambiguous;
        e.T_i_j_people = pm.T_i_j;
      }
      auto& all = all_hyps[{i, j}];
      for (std::size_t k = 0; k < sm.ranked.size() && static_cast<int>(k) < o.landscape.pair_hypotheses; ++k) {
        all.push_back(sm.ranked[k].first);
      }
      if (pm.valid) all.push_back(pm.T_i_j);
      auto& h = hyps[{i, j}];
      for (std::size_t k = 0; k < sm.ranked.size() && static_cast<int>(k) < o.hypotheses_per_pair; ++k) {
        h.push_back({sm.ranked[k].first, "static"});
      }
      if (pm.valid) h.push_back({pm.T_i_j, "people"});
      if (!sm.ranked.empty()) {
        e.source = "static";
        e.T_i_j = sm.T_ref_src;
      } else if (pm.valid) {
        e.source = "people";
        e.T_i_j = pm.T_i_j;
      } else {
        e.source = "none";
      }
      edges.push_back(e);
    }
  }

  // Initial guess: grow the set of placed sensors from the pinned one. Each
  // round, every pairwise hypothesis linking an unplaced sensor to a placed one
  // implies a pose for it; that pose is scored against ALL placed sensors
  // (static match score plus agreement of the people seen together), and the
  // best-scoring sensor and pose are placed. A flip that fits one neighbour
  // (a symmetric room) rarely fits the others, nor the people.
  std::vector<std::vector<Eigen::Vector2d>> sub(n);
  for (int i = 0; i < n; ++i) sub[i] = subsamplePoints(models[i]->env.points, o.search.coarse_point_spacing_m);
  const JointScorer scorer(models, o);
  auto pairScore = [&](int m, int j, const Pose2& T_site_m, const Pose2& T_site_j, bool* people_agree) {
    const Pose2 T_m_j = T_site_m.inverse() * T_site_j;
    double s = 0.0;
    if (!sub[m].empty() && !sub[j].empty()) {
      s += matchScore(models[m]->env, models[m]->field, sub[m], models[j]->env, models[j]->field, sub[j], T_m_j,
                      o.search);
    }
    const int a = std::min(m, j), b = std::max(m, j);
    const auto it = ppairs.find({a, b});
    if (it != ppairs.end() && !it->second.empty()) {
      const Pose2 T_a_b = a == m ? T_m_j : T_m_j.inverse();
      int agree = 0;
      for (const auto& c : it->second) agree += (c.a_i - T_a_b * c.b_j).norm() < o.people.inlier_distance_m;
      s += o.people_score_weight * std::min(1.0, agree / static_cast<double>(o.people_score_saturation));
      if (people_agree && agree >= o.people.min_inliers) *people_agree = true;
    }
    return s;
  };
  std::vector<Pose2> init(n, o.pinned_pose);
  std::vector<std::string> from(n, "none");
  std::vector<bool> in(n, false);
  in[root] = true;
  from[root] = "pinned";
  for (int added = 1; added < n; ++added) {
    int best_j = -1;
    double best_s = -1e9;
    Pose2 best_T;
    std::string best_src;
    bool best_agree = false;
    for (int j = 0; j < n; ++j) {
      if (in[j]) continue;
      for (int i = 0; i < n; ++i) {
        if (!in[i]) continue;
        for (const auto& h : hyps[{std::min(i, j), std::max(i, j)}]) {
          const Pose2 T_i_j = i < j ? h.T_i_j : h.T_i_j.inverse();
          const Pose2 T_site_j = init[i] * T_i_j;
          double s = 0.0;
          bool agree = false;
          for (int m = 0; m < n; ++m) {
            if (in[m]) s += pairScore(m, j, init[m], T_site_j, &agree);
          }
          if (s > best_s) {
            best_s = s;
            best_j = j;
            best_T = T_site_j;
            best_src = h.source;
            best_agree = agree;
          }
        }
      }
    }
    if (best_j < 0 || best_s <= 0.0) break;
    init[best_j] = best_T;
    in[best_j] = true;
    from[best_j] = best_src == "static" && best_agree ? "static+people" : best_src;
    for (auto& e : edges) {
      if (e.i == best_j || e.j == best_j) {
        if (!in[e.i] || !in[e.j]) continue;
        const Pose2 T = init[e.i].inverse() * init[e.j];
        if (near(T, e.T_i_j, 0.3, geometry::degToRad(5.0))) e.in_tree = true;
      }
    }
  }

  std::vector<bool> fixed(n, false);
  // Gauge: the root (a sensor, or a floor plan model) fixes the site frame.
  fixed[root] = true;
  CalibrationResult res = refinePoses(models, init, fixed, o);

  // The landscape of every placed free sensor with the others where they
  // are: the poses the walls fit as well, and what the people say. A sensor
  // whose pose the people rule out moves to the hypothesis they agree with
  // (one at a time, each followed by a joint refinement).
  // Hypotheses move one sensor, or every free placed sensor together (two
  // sensors placed consistently with each other may both be on the wrong
  // side of a corridor relative to the pinned one).
  std::vector<bool> group(n, false);
  int n_free = 0;
  for (int i = 0; i < n; ++i) {
    group[i] = in[i] && !fixed[i];
    n_free += group[i];
  }
  // The symmetries of what each sensor sees (its static view matched
  // against itself: a hall's half turn, a corridor's mirror, a copy slid
  // along a wall). A pose the pairwise search found may be the image of the
  // true one under such a symmetry of a placed sensor's view, while the true
  // one was never among the search's candidates (it shares little with the
  // others, so its votes are few).
  std::vector<std::vector<Pose2>> symmetries(n);
  if (o.landscape.self_symmetries > 0) {
    for (int i = 0; i < n; ++i) {
      if (!in[i] || models[i]->env.points.empty()) continue;
      const PairMatch self = correlativeSearch(models[i]->env, models[i]->field, models[i]->env, models[i]->field, o.search);
      for (const auto& [S, score] : self.ranked) {
        if (static_cast<int>(symmetries[i].size()) >= o.landscape.self_symmetries) break;
        if (near(S, Pose2(), o.landscape.distinct_m, geometry::degToRad(o.landscape.distinct_deg))) continue;
        if (score < o.landscape.min_symmetry_score * self.ranked.front().second) continue;
        symmetries[i].push_back(S);
      }
    }
  }
  auto candidatesOf = [&](int j, const std::vector<Pose2>& T) {
    std::vector<Pose2> cands;
    for (int i = 0; i < n; ++i) {
      if (i == j || !in[i]) continue;
      for (const auto& h : all_hyps[{std::min(i, j), std::max(i, j)}]) cands.push_back(T[i] * (i < j ? h : h.inverse()));
      // The placed sensor's view maps onto itself by G = T_i S T_i^-1: j's pose moved by G fits it as well.
      for (const auto& S : symmetries[i]) {
        const Pose2 G = T[i] * S * T[i].inverse();
        cands.push_back(G * T[j]);
        cands.push_back(G.inverse() * T[j]);
      }
    }
    return cands;
  };
  struct Land {
    std::vector<SensorLandscape> single;
    SensorLandscape group;
    int group_ref = -1;
  };
  auto landscapes = [&](const std::vector<Pose2>& T) {
    Land L;
    L.single.resize(n);
    for (int j = 0; j < n; ++j) {
      if (!group[j]) continue;
      std::vector<bool> mv(n, false);
      mv[j] = true;
      L.single[j] = assessLandscape(scorer, mv, j, T, in, candidatesOf(j, T), o);
      if (L.group_ref < 0) L.group_ref = j;
    }
    if (n_free > 1) {
      // The group's candidates: every candidate of each member, as a move of all.
      std::vector<Pose2> cands;
      const int r = L.group_ref;
      for (int j = 0; j < n; ++j) {
        if (!group[j]) continue;
        for (const auto& c : candidatesOf(j, T)) cands.push_back(c * T[j].inverse() * T[r]);
      }
      L.group = assessLandscape(scorer, group, r, T, in, cands, o);
    }
    return L;
  };
  Land land = landscapes(res.T_site_sensor);
  for (int sw = 0; sw < o.landscape.max_switches; ++sw) {
    // The move the people support most: one sensor, or the group.
    int move = -2, gain = 0;  // -1: the group
    auto consider = [&](const SensorLandscape& L, int who) {
      if (L.hypotheses.empty() || L.winner == 0) return;
      auto net = [&](const PoseHypothesis& h) {
        return h.people.agree - o.landscape.people_miss_weight * (h.people.expected - h.people.agree);
      };
      const int g = static_cast<int>(net(L.hypotheses[L.winner]) - net(L.hypotheses[0]));
      if (move == -2 || g > gain) {
        move = who;
        gain = g;
      }
    };
    for (int j = 0; j < n; ++j) consider(land.single[j], j);
    if (n_free > 1) consider(land.group, -1);
    if (move == -2) break;
    std::vector<Pose2> start = res.T_site_sensor;
    const Pose2 G = move >= 0 ? land.single[move].G_winner : land.group.G_winner;
    for (int i = 0; i < n; ++i) {
      if (move >= 0 ? i == move : group[i]) {
        start[i] = G * start[i];
        from[i] = "people";
      }
    }
    res = refinePoses(models, start, fixed, o);
    land = landscapes(res.T_site_sensor);
  }

  res.edges = edges;
  for (int i = 0; i < n; ++i) {
    SensorQuality& q = res.quality[i];
    q.initial_from = from[i];
    if (!in[i]) {
      if (q.warning.empty()) q.warning = "no shared view with the other sensors: pose not found";
      q.well_constrained = false;
      q.verdict = "unplaced";
      continue;
    }
    if (fixed[i]) continue;
    const SensorLandscape& L = land.single[i];
    q.people = L.hypotheses.empty() ? PeopleEvidence{} : L.hypotheses[L.winner].people;
    for (std::size_t k = 0; k < L.hypotheses.size(); ++k) {
      const auto& h = L.hypotheses[k];
      if (static_cast<int>(k) == L.winner || !h.fits_walls) continue;
      const Pose2& W = L.hypotheses[L.winner].T_site_sensor;
      if (std::hypot(h.T_site_sensor.x - W.x, h.T_site_sensor.y - W.y) < o.landscape.distinct_m &&
          std::abs(geometry::wrapAngle(h.T_site_sensor.yaw - W.yaw)) < geometry::degToRad(o.landscape.distinct_deg))
        continue;
      q.alternatives.push_back(h);
    }
    std::sort(q.alternatives.begin(), q.alternatives.end(), [](const PoseHypothesis& a, const PoseHypothesis& b) {
      if (a.ruled_out_by_people != b.ruled_out_by_people) return !a.ruled_out_by_people;
      return a.conflicts < b.conflicts;
    });
    q.ambiguous = L.ambiguous;
    // People contradict the pose itself: many put where another sensor sees
    // open floor, almost none seen there. Another pose must exist that the
    // search did not offer.

    q.landscape_spread_m = L.spread_m;
    q.landscape_spread_rad = L.spread_rad;
    if (n_free > 1 && land.group.ambiguous) {
      // The whole group could sit elsewhere relative to the pinned sensor.
      const SensorLandscape& Gl = land.group;
      q.ambiguous = true;
      q.landscape_spread_m = std::max(q.landscape_spread_m, Gl.spread_m);
      q.landscape_spread_rad = std::max(q.landscape_spread_rad, Gl.spread_rad);
      for (std::size_t k = 0; k < Gl.hypotheses.size(); ++k) {
        const auto& h = Gl.hypotheses[k];
        if (static_cast<int>(k) == Gl.winner || !h.fits_walls || h.ruled_out_by_people) continue;
        PoseHypothesis hi = h;
        // As this sensor's pose (the group moves rigidly).
        hi.T_site_sensor = h.T_site_sensor * res.T_site_sensor[land.group_ref].inverse() * res.T_site_sensor[i];
        hi.relation = h.relation + " (with the other free sensors)";
        q.alternatives.push_back(hi);
      }
    }
  }
  // People contradict a pose when most of the people one sensor tracks fall
  // where another sees open floor and nobody. Which of the two is wrong?
  // Trust the pinned sensor first, then the sensors it does not contradict.
  auto contradicts = [&](int m, int i) {
    const PeopleEvidence ev = scorer.pairPeople(m, res.T_site_sensor[m], i, res.T_site_sensor[i]);
    return ev.expected >= o.landscape.contradict_expected && ev.rate() < o.landscape.contradict_rate;
  };
  if (o.use_people) {
    for (int pass = 0; pass < 2; ++pass) {
      for (int i = 0; i < n; ++i) {
        SensorQuality& q = res.quality[i];
        if (fixed[i] || !in[i] || q.people_contradict) continue;
        for (int m = 0; m < n; ++m) {
          if (m == i || !in[m]) continue;
          const bool trusted = pass == 0 ? fixed[m] : !res.quality[m].people_contradict;
          if (trusted && contradicts(m, i)) {
            q.people_contradict = true;
            q.people_contradicted_by = res.sensors[m];
            break;
          }
        }
      }
    }
  }
  describeQuality(res, models, fixed, o);
  return res;
}

CalibrationResult calibrate(const std::vector<SensorRecording>& recordings, const CalibrationOptions& o,
                            std::vector<std::unique_ptr<SensorModel>>* models_out) {
  std::vector<std::unique_ptr<SensorModel>> models;
  for (const auto& r : recordings) models.push_back(std::make_unique<SensorModel>(buildSensorModel(r, o)));
  CalibrationResult res = calibrateModels(models, o);
  if (models_out) *models_out = std::move(models);
  return res;
}

}  // namespace laflector::calibration
