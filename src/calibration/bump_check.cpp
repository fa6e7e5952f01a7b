#include "calibration/bump_check.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include "calibration/correlative_search.h"
#include "common/error.h"
#include "common/strict_yaml.h"
#include "common/time.h"
#include "mapping/background_model.h"

namespace laflector::calibration {

using geometry::Pose2;

void countBumpEvidence(const std::vector<float>& static_range_m, const sensors::Scan& s, double tol,
                       int64_t& matched, int64_t& mismatched) {
  if (s.size() != static_range_m.size()) return;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const float st = static_range_m[i];
    if (!std::isfinite(st)) continue;
    const sensors::BeamClass c = s.beamClass(i);
    if (c == sensors::BeamClass::kInvalid) continue;
    if (c == sensors::BeamClass::kNoReturn) {
      ++mismatched;  // it used to hit a wall there
      continue;
    }
    const double r = s.ranges_m[i];
    if (r < st - tol) continue;  // something in front: no evidence
    if (r > st + tol) {
      ++mismatched;
    } else {
      ++matched;
    }
  }
}

BumpMonitor::BumpMonitor(StaticEnvironment background, BumpCheckOptions options)
    : bg_(std::move(background)), o_(options) {}

void BumpMonitor::add(const sensors::Scan& s) {
  countBumpEvidence(bg_.static_range_m, s, o_.match_tolerance_m, matched_, mismatched_);
}

BumpCheckResult BumpMonitor::result() const {
  BumpCheckResult r;
  r.beams_compared = matched_ + mismatched_;
  if (r.beams_compared < o_.min_beams) return r;
  r.mismatch_fraction = static_cast<double>(mismatched_) / r.beams_compared;
  r.bumped = r.mismatch_fraction > o_.threshold;
  return r;
}

void BumpMonitor::reset() { matched_ = mismatched_ = 0; }

BumpCheckResult checkBackground(const StaticEnvironment& bg, const std::vector<sensors::Scan>& scans,
                                const BumpCheckOptions& o) {
  BumpMonitor m(bg, o);
  for (const auto& s : scans) m.add(s);
  return m.result();
}

CalibrationResult recalibrateSensor(std::vector<std::unique_ptr<SensorModel>>& models, const std::vector<Pose2>& poses,
                                    std::size_t k, const SensorRecording& current, const CalibrationOptions& o) {
  if (k >= models.size() || poses.size() != models.size()) {
    throw ConfigError("recalibrateSensor: sensor index out of range");
  }
  models[k] = std::make_unique<SensorModel>(buildSensorModel(current, o));
  const SensorModel& mk = *models[k];
  // Local search: coordinate ascent of the summed match score against every
  // other sensor, from the old pose, with steps halving from 0.2 m / 4 deg.
  std::vector<std::vector<Eigen::Vector2d>> sub(models.size());
  for (std::size_t m = 0; m < models.size(); ++m) {
    sub[m] = subsamplePoints(models[m]->env.points, o.search.coarse_point_spacing_m);
  }
  auto score = [&](const Pose2& T_site_k) {
    double s = 0.0;
    for (std::size_t m = 0; m < models.size(); ++m) {
      if (m == k || sub[m].empty() || sub[k].empty()) continue;
      s += matchScore(models[m]->env, models[m]->field, sub[m], mk.env, mk.field, sub[k],
                      poses[m].inverse() * T_site_k, o.search);
    }
    return s;
  };
  Pose2 T = poses[k];
  double best = score(T);
  double step = 0.2, astep = geometry::degToRad(4.0);
  while (step > 0.004) {
    bool moved = false;
    const Pose2 moves[6] = {{step, 0, 0}, {-step, 0, 0}, {0, step, 0}, {0, -step, 0}, {0, 0, astep}, {0, 0, -astep}};
    for (const auto& d : moves) {
      const Pose2 c(T.x + d.x, T.y + d.y, T.yaw + d.yaw);
      const double s = score(c);
      if (s > best + 1e-9) {
        best = s;
        T = c;
        moved = true;
      }
    }
    if (!moved) {
      step *= 0.5;
      astep *= 0.5;
    }
  }
  std::vector<Pose2> init = poses;
  init[k] = T;
  std::vector<bool> fixed(models.size(), true);
  fixed[k] = false;
  CalibrationResult r = refinePoses(models, init, fixed, o);
  for (std::size_t m = 0; m < models.size(); ++m) r.quality[m].initial_from = m == k ? "recalibrated" : "fixed";
  return r;
}

StaticEnvironment staticEnvironmentFromBackground(const mapping::BackgroundModel& bg,
                                                  const StaticEnvironmentOptions& o) {
  StaticEnvironment env;
  env.sensor = bg.sensor();
  env.angle_min_rad = bg.angleMinRad();
  env.angle_increment_rad = bg.angleIncrementRad();
  env.static_range_m.assign(bg.beams(), std::numeric_limits<float>::quiet_NaN());
  env.scans_used = static_cast<int>(bg.scansLearnt());
  for (std::size_t i = 0; i < bg.beams(); ++i) {
    const std::vector<float> r = bg.backgroundRanges(i);  // nearest first, open space last
    if (!r.empty() && std::isfinite(r.back())) env.static_range_m[i] = r.back();
  }
  completeStaticEnvironment(env, o);
  return env;
}

std::string findBackgroundFile(const std::string& dir, const std::string& sensor) {
  namespace fs = std::filesystem;
  if (dir.empty()) return {};
  for (const std::string& name : {"background_" + sensor + ".yaml", sensor + ".yaml"}) {
    const fs::path p = fs::path(dir) / name;
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

BumpWatchOptions BumpWatchOptions::fromYaml(const std::string& path) {
  StrictMap m(loadYamlFile(path), path);
  return fromMap(m);
}

BumpWatchOptions BumpWatchOptions::fromMap(StrictMap& m) {
  BumpWatchOptions o;
  o.check.match_tolerance_m = m.get<double>("match_tolerance_m", o.check.match_tolerance_m);
  o.check.threshold = m.get<double>("threshold", o.check.threshold);
  o.check.min_beams = m.get<int64_t>("min_beams", o.check.min_beams);
  o.window_s = m.get<double>("window_s", o.window_s);
  o.hold_s = m.get<double>("hold_s", o.hold_s);
  o.exclude_bumped = m.get<bool>("exclude_bumped", o.exclude_bumped);
  o.auto_recalibrate = m.get<bool>("auto_recalibrate", o.auto_recalibrate);
  o.recalibrate_collect_s = m.get<double>("recalibrate_collect_s", o.recalibrate_collect_s);
  o.recalibrate_max_residual_m = m.get<double>("recalibrate_max_residual_m", o.recalibrate_max_residual_m);
  o.recalibrate_min_overlap = m.get<double>("recalibrate_min_overlap", o.recalibrate_min_overlap);
  m.finish();
  o.validate(m.where());
  return o;
}

void BumpWatchOptions::validate(const std::string& where) const {
  auto need = [&](bool ok, const char* what) {
    if (!ok) throw ConfigError(where + ": " + what);
  };
  need(check.match_tolerance_m > 0, "match_tolerance_m must be > 0");
  need(check.threshold > 0 && check.threshold < 1, "threshold must be in (0, 1)");
  need(check.min_beams >= 1, "min_beams must be >= 1");
  need(window_s > 0, "window_s must be > 0");
  need(hold_s >= 0, "hold_s must be >= 0");
  need(recalibrate_collect_s > 0, "recalibrate_collect_s must be > 0");
  need(recalibrate_max_residual_m > 0, "recalibrate_max_residual_m must be > 0");
  need(recalibrate_min_overlap >= 0 && recalibrate_min_overlap <= 1, "recalibrate_min_overlap must be in [0, 1]");
}

const char* bumpStateName(BumpState s) {
  switch (s) {
    case BumpState::kNoReference: return "no_reference";
    case BumpState::kOk: return "ok";
    case BumpState::kSuspect: return "suspect";
    case BumpState::kBumped: return "bumped";
  }
  return "?";
}

const char* bumpEventName(BumpEvent::Kind k) {
  switch (k) {
    case BumpEvent::Kind::kBumped: return "bumped";
    case BumpEvent::Kind::kCleared: return "cleared";
    case BumpEvent::Kind::kRecalibrated: return "recalibrated";
    case BumpEvent::Kind::kRecalibrationFailed: return "recalibration_failed";
  }
  return "?";
}

BumpWatch::BumpWatch(StaticEnvironment reference, BumpWatchOptions options)
    : ref_(std::move(reference)), o_(options), state_(BumpState::kOk) {}

void BumpWatch::setReference(StaticEnvironment reference) {
  ref_ = std::move(reference);
  state_ = BumpState::kOk;
  window_.clear();
  matched_ = mismatched_ = 0;
  mismatch_ = -1.0;
  above_since_ns_ = below_since_ns_ = -1;
}

bool BumpWatch::useDetections() const {
  return !o_.exclude_bumped || (state_ != BumpState::kSuspect && state_ != BumpState::kBumped);
}

bool BumpWatch::add(const sensors::Scan& scan) {
  if (!hasReference()) return false;
  Entry e{scan.stamp_ns, 0, 0};
  countBumpEvidence(ref_.static_range_m, scan, o_.check.match_tolerance_m, e.matched, e.mismatched);
  window_.push_back(e);
  matched_ += e.matched;
  mismatched_ += e.mismatched;
  const int64_t window_ns = secondsToNs(o_.window_s);
  while (!window_.empty() && window_.front().stamp_ns <= scan.stamp_ns - window_ns) {
    matched_ -= window_.front().matched;
    mismatched_ -= window_.front().mismatched;
    window_.pop_front();
  }
  const int64_t total = matched_ + mismatched_;
  mismatch_ = total >= o_.check.min_beams ? static_cast<double>(mismatched_) / static_cast<double>(total) : -1.0;
  if (mismatch_ >= 0) {
    ++verdicts_;
    sum_mismatch_ += mismatch_;
    max_mismatch_ = std::max(max_mismatch_, mismatch_);
  }
  const BumpState prev = state_;
  const int64_t hold_ns = secondsToNs(o_.hold_s);
  if (mismatch_ > o_.check.threshold) {
    below_since_ns_ = -1;
    if (above_since_ns_ < 0) above_since_ns_ = scan.stamp_ns;
    if (state_ != BumpState::kBumped)
      state_ = scan.stamp_ns - above_since_ns_ >= hold_ns ? BumpState::kBumped : BumpState::kSuspect;
  } else {
    above_since_ns_ = -1;
    if (state_ == BumpState::kBumped) {
      // Unknown (too few beams compared, e.g. a crowd) keeps the verdict.
      if (mismatch_ >= 0) {
        if (below_since_ns_ < 0) below_since_ns_ = scan.stamp_ns;
        if (scan.stamp_ns - below_since_ns_ >= hold_ns) state_ = BumpState::kOk;
      }
    } else {
      state_ = BumpState::kOk;
    }
  }
  return state_ != prev;
}

SensorModel sensorModelFromEnvironment(StaticEnvironment env, const CalibrationOptions& o) {
  SensorModel m;
  m.sensor = env.sensor;
  m.env = std::move(env);
  m.field = LikelihoodField(m.env.points, m.env.segments, o.field);
  return m;
}

InPlaceRecalibration recalibrateInPlace(const std::vector<const StaticEnvironment*>& refs,
                                        const std::vector<Pose2>& poses, std::size_t k,
                                        const SensorRecording& current, const BumpWatchOptions& w,
                                        const CalibrationOptions& options) {
  if (k >= refs.size() || poses.size() != refs.size()) throw ConfigError("recalibrateInPlace: sensor index out of range");
  InPlaceRecalibration out;
  out.pose = poses[k];
  CalibrationOptions co = options;
  co.use_people = false;  // a few seconds of scans: the static surfaces carry it
  std::vector<std::unique_ptr<SensorModel>> models;
  std::vector<Pose2> sub_poses;
  std::size_t kk = 0;
  for (std::size_t i = 0; i < refs.size(); ++i) {
    if (i == k) {
      kk = models.size();
      models.push_back(nullptr);  // recalibrateSensor builds it from `current`
      sub_poses.push_back(poses[i]);
      continue;
    }
    if (!refs[i] || refs[i]->points.size() < 10) continue;
    models.push_back(std::make_unique<SensorModel>(sensorModelFromEnvironment(*refs[i], co)));
    sub_poses.push_back(poses[i]);
  }
  if (models.size() < 2) {
    out.message = "no other sensor with a reference background to recalibrate against";
    return out;
  }
  CalibrationResult r;
  try {
    r = recalibrateSensor(models, sub_poses, kk, current, co);
  } catch (const InputError& e) {
    out.message = e.what();
    return out;
  }
  out.pose = r.T_site_sensor[kk];
  out.quality = r.quality[kk];
  out.reference = models[kk]->env;
  const auto& q = out.quality;
  char buf[256];
  std::snprintf(buf, sizeof buf, "residual %.1f cm over %d points, overlap %.2f%s", q.residual_rms_m * 100.0,
                q.residual_points, q.overlap_fraction, r.usable ? "" : ", solver not usable");
  out.message = buf;
  out.accepted = r.usable && q.residual_rms_m >= 0 && q.residual_rms_m <= w.recalibrate_max_residual_m &&
                 q.overlap_fraction >= w.recalibrate_min_overlap;
  return out;
}

}  // namespace laflector::calibration
