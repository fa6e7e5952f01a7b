#include "detection/moving_sensor.h"

#include "common/error.h"
#include "common/strict_yaml.h"
#include "detection/detection_pipeline.h"

namespace laflector::detection {

MovingSensorOptions MovingSensorOptions::fromMap(StrictMap& m) {
  MovingSensorOptions o;
  o.map_static_radius_m = m.get<double>("map_static_radius_m", o.map_static_radius_m);
  o.use_map = m.get<bool>("use_map", o.use_map);
  o.evidence_update_period_s = m.get<double>("evidence_update_period_s", o.evidence_update_period_s);
  o.evidence_beam_step = m.get<int>("evidence_beam_step", o.evidence_beam_step);
  o.evidence_static_min_hits = m.get<int>("evidence_static_min_hits", o.evidence_static_min_hits);
  o.evidence_with_map = m.get<bool>("evidence_with_map", o.evidence_with_map);
  o.cluster_min_width_m = m.get<double>("cluster_min_width_m", o.cluster_min_width_m);
  m.finish();
  o.validate(m.where());
  return o;
}

void MovingSensorOptions::validate(const std::string& where) const {
  if (!(map_static_radius_m >= 0.0 && map_static_radius_m <= 1.0))
    throw ConfigError(where + ": moving.map_static_radius_m must be in [0, 1]");
  if (!(evidence_update_period_s >= 0.0)) throw ConfigError(where + ": moving.evidence_update_period_s must be >= 0");
  if (evidence_beam_step < 1) throw ConfigError(where + ": moving.evidence_beam_step must be >= 1");
  if (!(cluster_min_width_m >= 0.0 && cluster_min_width_m <= 1.0))
    throw ConfigError(where + ": moving.cluster_min_width_m must be in [0, 1]");
  if (evidence_static_min_hits < 1) throw ConfigError(where + ": moving.evidence_static_min_hits must be >= 1");
}

DetectorOptions forMovingSensor(const DetectorOptions& options, bool has_map) {
  DetectorOptions o = options;
  o.use_background = false;
  o.absorbed_shape = false;
  o.evidence.enabled = options.evidence.enabled && (!has_map || options.moving.evidence_with_map);
  o.evidence.update_period_s = options.moving.evidence_update_period_s;
  o.evidence.beam_step = options.moving.evidence_beam_step;
  o.evidence.static_min_hits = options.moving.evidence_static_min_hits;
  o.cluster.min_width_m = options.moving.cluster_min_width_m;
  return o;
}

}  // namespace laflector::detection
