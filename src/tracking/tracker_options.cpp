#include "tracking/tracker_options.h"

#include <sstream>

#include "common/error.h"
#include "common/strict_yaml.h"

namespace laflector::tracking {

std::string motionModelName(MotionModel m) { return m == MotionModel::kParticle ? "particle" : "kalman"; }

MotionModel parseMotionModel(const std::string& name, const std::string& where) {
  if (name == "kalman" || name == "kf") return MotionModel::kKalman;
  if (name == "particle" || name == "pf") return MotionModel::kParticle;
  throw ConfigError(where + ": model must be 'kalman' or 'particle', got '" + name + "'");
}

namespace {

void positive(double v, const std::string& key, const std::string& where) {
  if (!(v > 0.0)) throw ConfigError(where + ": " + key + " must be > 0");
}
void nonNegative(double v, const std::string& key, const std::string& where) {
  if (!(v >= 0.0)) throw ConfigError(where + ": " + key + " must be >= 0");
}

}  // namespace

TrackerOptions parseTrackerOptions(const YAML::Node& node, const std::string& where) {
  TrackerOptions o;
  StrictMap root(node, where);
  if (auto m = root.map("motion")) {
    o.motion.model = parseMotionModel(m->get<std::string>("model", motionModelName(o.motion.model)), m->where());
    o.motion.accel_psd_m2ps3 = m->get("accel_psd_m2ps3", o.motion.accel_psd_m2ps3);
    o.motion.init_speed_sigma_mps = m->get("init_speed_sigma_mps", o.motion.init_speed_sigma_mps);
    o.motion.max_speed_mps = m->get("max_speed_mps", o.motion.max_speed_mps);
    o.motion.min_measurement_sigma_m = m->get("min_measurement_sigma_m", o.motion.min_measurement_sigma_m);
    o.motion.coast_velocity_tau_s = m->get("coast_velocity_tau_s", o.motion.coast_velocity_tau_s);
    m->finish();
    positive(o.motion.accel_psd_m2ps3, "accel_psd_m2ps3", m->where());
    positive(o.motion.init_speed_sigma_mps, "init_speed_sigma_mps", m->where());
    positive(o.motion.max_speed_mps, "max_speed_mps", m->where());
    positive(o.motion.min_measurement_sigma_m, "min_measurement_sigma_m", m->where());
    nonNegative(o.motion.coast_velocity_tau_s, "coast_velocity_tau_s", m->where());
  }
  if (auto m = root.map("particle")) {
    o.particle.particles = m->get("particles", o.particle.particles);
    o.particle.resample_ess = m->get("resample_ess", o.particle.resample_ess);
    o.particle.seed = m->get("seed", o.particle.seed);
    m->finish();
    if (o.particle.particles < 10) throw ConfigError(m->where() + ": particles must be >= 10");
    if (!(o.particle.resample_ess > 0 && o.particle.resample_ess <= 1))
      throw ConfigError(m->where() + ": resample_ess must be in (0, 1]");
  }
  if (auto m = root.map("association")) {
    o.association.gate_chi2 = m->get("gate_chi2", o.association.gate_chi2);
    o.association.gate_max_distance_m = m->get("gate_max_distance_m", o.association.gate_max_distance_m);
    o.association.gate_growth_mps = m->get("gate_growth_mps", o.association.gate_growth_mps);
    o.association.min_likelihood = m->get("min_likelihood", o.association.min_likelihood);
    o.association.pass_distance_m = m->get("pass_distance_m", o.association.pass_distance_m);
    o.association.pass_min_relative_speed_mps =
        m->get("pass_min_relative_speed_mps", o.association.pass_min_relative_speed_mps);
    o.association.merge_distance_m = m->get("merge_distance_m", o.association.merge_distance_m);
    o.association.merge_sigma_m = m->get("merge_sigma_m", o.association.merge_sigma_m);
    m->finish();
    nonNegative(o.association.merge_distance_m, "merge_distance_m", m->where());
    nonNegative(o.association.merge_sigma_m, "merge_sigma_m", m->where());
    nonNegative(o.association.pass_distance_m, "pass_distance_m", m->where());
    nonNegative(o.association.pass_min_relative_speed_mps, "pass_min_relative_speed_mps", m->where());
    positive(o.association.gate_chi2, "gate_chi2", m->where());
    positive(o.association.gate_max_distance_m, "gate_max_distance_m", m->where());
    nonNegative(o.association.gate_growth_mps, "gate_growth_mps", m->where());
  }
  if (auto m = root.map("lifecycle")) {
    auto& l = o.lifecycle;
    l.confirm_hits = m->get("confirm_hits", l.confirm_hits);
    l.confirm_min_age_s = m->get("confirm_min_age_s", l.confirm_min_age_s);
    l.tentative_timeout_s = m->get("tentative_timeout_s", l.tentative_timeout_s);
    l.confirm_min_travel_m = m->get("confirm_min_travel_m", l.confirm_min_travel_m);
    l.tentative_max_unseen_s = m->get("tentative_max_unseen_s", l.tentative_max_unseen_s);
    l.coast_after_s = m->get("coast_after_s", l.coast_after_s);
    l.max_unseen_visible_s = m->get("max_unseen_visible_s", l.max_unseen_visible_s);
    l.max_unseen_occluded_s = m->get("max_unseen_occluded_s", l.max_unseen_occluded_s);
    l.recall_window_s = m->get("recall_window_s", l.recall_window_s);
    l.max_shown_occluded_s = m->get("max_shown_occluded_s", l.max_shown_occluded_s);
    l.max_hold_stationary_s = m->get("max_hold_stationary_s", l.max_hold_stationary_s);
    l.hold_min_travel_m = m->get("hold_min_travel_m", l.hold_min_travel_m);
    l.stationary_speed_mps = m->get("stationary_speed_mps", l.stationary_speed_mps);
    l.hold_sigma_m = m->get("hold_sigma_m", l.hold_sigma_m);
    l.max_position_sigma_m = m->get("max_position_sigma_m", l.max_position_sigma_m);
    l.duplicate_distance_m = m->get("duplicate_distance_m", l.duplicate_distance_m);
    l.duplicate_speed_diff_mps = m->get("duplicate_speed_diff_mps", l.duplicate_speed_diff_mps);
    l.duplicate_time_s = m->get("duplicate_time_s", l.duplicate_time_s);
    l.birth_exclusion_m = m->get("birth_exclusion_m", l.birth_exclusion_m);
    l.beside_distance_m = m->get("beside_distance_m", l.beside_distance_m);
    l.beside_confirm_likelihood = m->get("beside_confirm_likelihood", l.beside_confirm_likelihood);
    l.beside_attached = m->get("beside_attached", l.beside_attached);
    l.weak_clutter_ignored = m->get("weak_clutter_ignored", l.weak_clutter_ignored);
    l.static_support_hits = m->get("static_support_hits", l.static_support_hits);
    l.unseen_free_needs_motion = m->get("unseen_free_needs_motion", l.unseen_free_needs_motion);
    m->finish();
    if (l.static_support_hits < 0) throw ConfigError(m->where() + ": static_support_hits must be >= 0");
    if (l.confirm_hits < 1) throw ConfigError(m->where() + ": confirm_hits must be >= 1");
    nonNegative(l.confirm_min_age_s, "confirm_min_age_s", m->where());
    positive(l.tentative_timeout_s, "tentative_timeout_s", m->where());
    nonNegative(l.confirm_min_travel_m, "confirm_min_travel_m", m->where());
    positive(l.tentative_max_unseen_s, "tentative_max_unseen_s", m->where());
    positive(l.coast_after_s, "coast_after_s", m->where());
    positive(l.hold_sigma_m, "hold_sigma_m", m->where());
    positive(l.max_unseen_visible_s, "max_unseen_visible_s", m->where());
    positive(l.max_unseen_occluded_s, "max_unseen_occluded_s", m->where());
    if (!(l.recall_window_s >= 0.0 || l.recall_window_s == -1.0))
      throw ConfigError(m->where() + ": recall_window_s must be >= 0 (0 = off) or -1 (off on a static site, "
                        "max_unseen_occluded_s on a moving platform)");
    nonNegative(l.max_shown_occluded_s, "max_shown_occluded_s", m->where());
    nonNegative(l.max_hold_stationary_s, "max_hold_stationary_s", m->where());
    nonNegative(l.hold_min_travel_m, "hold_min_travel_m", m->where());
    positive(l.max_position_sigma_m, "max_position_sigma_m", m->where());
    nonNegative(l.duplicate_distance_m, "duplicate_distance_m", m->where());
    nonNegative(l.birth_exclusion_m, "birth_exclusion_m", m->where());
    nonNegative(l.beside_distance_m, "beside_distance_m", m->where());
    nonNegative(l.beside_confirm_likelihood, "beside_confirm_likelihood", m->where());
  }
  if (auto m = root.map("smoothing")) {
    o.smoothing.lag_s = m->get("lag_s", o.smoothing.lag_s);
    o.smoothing.drop_unresolved_hidden = m->get("drop_unresolved_hidden", o.smoothing.drop_unresolved_hidden);
    o.smoothing.drop_unseen_tail = m->get("drop_unseen_tail", o.smoothing.drop_unseen_tail);
    o.smoothing.fill_births = m->get("fill_births", o.smoothing.fill_births);
    auto& sm = o.smoothing;
    sm.swap_repair = m->get("swap_repair", sm.swap_repair);
    sm.swap_distance_m = m->get("swap_distance_m", sm.swap_distance_m);
    sm.swap_max_encounter_s = m->get("swap_max_encounter_s", sm.swap_max_encounter_s);
    sm.swap_window_s = m->get("swap_window_s", sm.swap_window_s);
    sm.swap_accel_psd_m2ps3 = m->get("swap_accel_psd_m2ps3", sm.swap_accel_psd_m2ps3);
    sm.swap_min_evidence = m->get("swap_min_evidence", sm.swap_min_evidence);
    sm.swap_birth_window_s = m->get("swap_birth_window_s", sm.swap_birth_window_s);
    m->finish();
    nonNegative(sm.swap_birth_window_s, "swap_birth_window_s", m->where());
    positive(o.smoothing.lag_s, "lag_s", m->where());
    positive(sm.swap_distance_m, "swap_distance_m", m->where());
    positive(sm.swap_max_encounter_s, "swap_max_encounter_s", m->where());
    positive(sm.swap_window_s, "swap_window_s", m->where());
    positive(sm.swap_accel_psd_m2ps3, "swap_accel_psd_m2ps3", m->where());
    nonNegative(sm.swap_min_evidence, "swap_min_evidence", m->where());
  }
  root.finish();
  return o;
}

TrackerOptions loadTrackerOptions(const std::string& path) { return parseTrackerOptions(loadYamlFile(path), path); }

std::string trackerOptionsToYaml(const TrackerOptions& o) {
  std::ostringstream s;
  s.precision(17);
  const auto& l = o.lifecycle;
  s << "motion:\n"
    << "  model: " << motionModelName(o.motion.model) << "\n"
    << "  accel_psd_m2ps3: " << o.motion.accel_psd_m2ps3 << "\n"
    << "  init_speed_sigma_mps: " << o.motion.init_speed_sigma_mps << "\n"
    << "  max_speed_mps: " << o.motion.max_speed_mps << "\n"
    << "  min_measurement_sigma_m: " << o.motion.min_measurement_sigma_m << "\n"
    << "  coast_velocity_tau_s: " << o.motion.coast_velocity_tau_s << "\n"
    << "particle:\n"
    << "  particles: " << o.particle.particles << "\n"
    << "  resample_ess: " << o.particle.resample_ess << "\n"
    << "  seed: " << o.particle.seed << "\n"
    << "association:\n"
    << "  gate_chi2: " << o.association.gate_chi2 << "\n"
    << "  gate_max_distance_m: " << o.association.gate_max_distance_m << "\n"
    << "  gate_growth_mps: " << o.association.gate_growth_mps << "\n"
    << "  min_likelihood: " << o.association.min_likelihood << "\n"
    << "  pass_distance_m: " << o.association.pass_distance_m << "\n"
    << "  pass_min_relative_speed_mps: " << o.association.pass_min_relative_speed_mps << "\n"
    << "  merge_distance_m: " << o.association.merge_distance_m << "\n"
    << "  merge_sigma_m: " << o.association.merge_sigma_m << "\n"
    << "lifecycle:\n"
    << "  confirm_hits: " << l.confirm_hits << "\n"
    << "  confirm_min_age_s: " << l.confirm_min_age_s << "\n"
    << "  tentative_timeout_s: " << l.tentative_timeout_s << "\n"
    << "  confirm_min_travel_m: " << l.confirm_min_travel_m << "\n"
    << "  tentative_max_unseen_s: " << l.tentative_max_unseen_s << "\n"
    << "  coast_after_s: " << l.coast_after_s << "\n"
    << "  max_unseen_visible_s: " << l.max_unseen_visible_s << "\n"
    << "  max_unseen_occluded_s: " << l.max_unseen_occluded_s << "\n"
    << "  max_shown_occluded_s: " << l.max_shown_occluded_s << "\n"
    << "  max_hold_stationary_s: " << l.max_hold_stationary_s << "\n"
    << "  hold_min_travel_m: " << l.hold_min_travel_m << "\n"
    << "  stationary_speed_mps: " << l.stationary_speed_mps << "\n"
    << "  hold_sigma_m: " << l.hold_sigma_m << "\n"
    << "  max_position_sigma_m: " << l.max_position_sigma_m << "\n"
    << "  duplicate_distance_m: " << l.duplicate_distance_m << "\n"
    << "  duplicate_speed_diff_mps: " << l.duplicate_speed_diff_mps << "\n"
    << "  duplicate_time_s: " << l.duplicate_time_s << "\n"
    << "  birth_exclusion_m: " << l.birth_exclusion_m << "\n"
    << "  beside_distance_m: " << l.beside_distance_m << "\n"
    << "  beside_confirm_likelihood: " << l.beside_confirm_likelihood << "\n"
    << "  beside_attached: " << (l.beside_attached ? "true" : "false") << "\n"
    << "  weak_clutter_ignored: " << (l.weak_clutter_ignored ? "true" : "false") << "\n"
    << "  static_support_hits: " << l.static_support_hits << "\n"
    << "  unseen_free_needs_motion: " << (l.unseen_free_needs_motion ? "true" : "false") << "\n"
    << "  recall_window_s: " << l.recall_window_s << "\n"
    << "smoothing:\n"
    << "  lag_s: " << o.smoothing.lag_s << "\n"
    << "  drop_unresolved_hidden: " << (o.smoothing.drop_unresolved_hidden ? "true" : "false") << "\n"
    << "  drop_unseen_tail: " << (o.smoothing.drop_unseen_tail ? "true" : "false") << "\n"
    << "  fill_births: " << (o.smoothing.fill_births ? "true" : "false") << "\n"
    << "  swap_repair: " << (o.smoothing.swap_repair ? "true" : "false") << "\n"
    << "  swap_distance_m: " << o.smoothing.swap_distance_m << "\n"
    << "  swap_max_encounter_s: " << o.smoothing.swap_max_encounter_s << "\n"
    << "  swap_window_s: " << o.smoothing.swap_window_s << "\n"
    << "  swap_accel_psd_m2ps3: " << o.smoothing.swap_accel_psd_m2ps3 << "\n"
    << "  swap_min_evidence: " << o.smoothing.swap_min_evidence << "\n"
    << "  swap_birth_window_s: " << o.smoothing.swap_birth_window_s << "\n";
  return s.str();
}

}  // namespace laflector::tracking
