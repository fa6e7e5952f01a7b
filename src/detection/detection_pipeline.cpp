#include "detection/detection_pipeline.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "common/error.h"
#include "common/strict_yaml.h"

namespace laflector::detection {

DetectorOptions DetectorOptions::fromYaml(const std::string& path) {
  StrictMap m(loadYamlFile(path), path);
  DetectorOptions o = fromMap(m);
  const std::filesystem::path model(o.learned.model);
  if (!o.learned.model.empty() && model.is_relative())
    o.learned.model = (std::filesystem::path(path).parent_path() / model).string();
  return o;
}

DetectorOptions DetectorOptions::fromMap(StrictMap& m) {
  DetectorOptions o;
  o.detector = m.get<std::string>("detector", o.detector);
  o.use_background = m.get<bool>("use_background", o.use_background);
  o.learn_online = m.get<bool>("learn_online", o.learn_online);
  o.map_require_free = m.get<bool>("map_require_free", o.map_require_free);
  o.range_limit_margin_m = m.get<double>("range_limit_margin_m", o.range_limit_margin_m);
  o.range_limit_margin_rel = m.get<double>("range_limit_margin_rel", o.range_limit_margin_rel);
  o.absorbed_shape = m.get<bool>("absorbed_shape", o.absorbed_shape);
  o.absorbed_free_m = m.get<double>("absorbed_free_m", o.absorbed_free_m);
  o.absorbed_min_likelihood = m.get<double>("absorbed_min_likelihood", o.absorbed_min_likelihood);
  o.attached_gap_beams = m.get<int>("attached_gap_beams", o.attached_gap_beams);
  o.learned.model = m.get<std::string>("model", o.learned.model);
  o.learned.min_score = m.get<double>("min_score", o.learned.min_score);
  o.learned.leg_centre_offset_m = m.get<double>("leg_centre_offset_m", o.learned.leg_centre_offset_m);
  if (auto b = m.map("background")) o.background = mapping::BackgroundOptions::fromMap(*b);
  if (auto e = m.map("evidence")) o.evidence = mapping::EvidenceGridOptions::fromMap(*e);
  if (auto mv = m.map("moving")) o.moving = MovingSensorOptions::fromMap(*mv);
  if (auto c = m.map("cluster")) {
    ClusterOptions& x = o.cluster;
    x.split_base_m = c->get<double>("split_base_m", x.split_base_m);
    x.split_beam_factor = c->get<double>("split_beam_factor", x.split_beam_factor);
    x.max_gap_beams = c->get<int>("max_gap_beams", x.max_gap_beams);
    x.min_points = c->get<int>("min_points", x.min_points);
    x.min_width_m = c->get<double>("min_width_m", x.min_width_m);
    x.sigma_floor_m = c->get<double>("sigma_floor_m", x.sigma_floor_m);
    c->finish();
  }
  if (auto h = m.map("heuristic")) {
    HeuristicOptions& x = o.heuristic;
    x.torso_width_min_m = h->get<double>("torso_width_min_m", x.torso_width_min_m);
    x.torso_width_max_m = h->get<double>("torso_width_max_m", x.torso_width_max_m);
    x.leg_width_min_m = h->get<double>("leg_width_min_m", x.leg_width_min_m);
    x.leg_width_max_m = h->get<double>("leg_width_max_m", x.leg_width_max_m);
    x.legs_together_max_m = h->get<double>("legs_together_max_m", x.legs_together_max_m);
    x.leg_pair_max_m = h->get<double>("leg_pair_max_m", x.leg_pair_max_m);
    x.single_leg_factor = h->get<double>("single_leg_factor", x.single_leg_factor);
    x.count_ratio_min = h->get<double>("count_ratio_min", x.count_ratio_min);
    x.count_ratio_max = h->get<double>("count_ratio_max", x.count_ratio_max);
    x.width_softness = h->get<double>("width_softness", x.width_softness);
    x.torso_center_offset_m = h->get<double>("torso_center_offset_m", x.torso_center_offset_m);
    x.leg_center_offset_m = h->get<double>("leg_center_offset_m", x.leg_center_offset_m);
    x.min_likelihood = h->get<double>("min_likelihood", x.min_likelihood);
    h->finish();
  }
  if (auto c = m.map("cnn")) {
    CnnOptions& x = o.cnn;
    x.threshold = c->get<double>("threshold", x.threshold);
    x.min_blob_px = c->get<int>("min_blob_px", x.min_blob_px);
    x.leg_pair_max_m = c->get<double>("leg_pair_max_m", x.leg_pair_max_m);
    x.single_leg_factor = c->get<double>("single_leg_factor", x.single_leg_factor);
    x.draw_whole_scan = c->get<bool>("draw_whole_scan", x.draw_whole_scan);
    x.center_offset_m = c->get<double>("center_offset_m", x.center_offset_m);
    x.threads = c->get<int>("threads", x.threads);
    if (auto i = c->map("image")) {
      OccupancyImageOptions& y = x.image;
      y.resolution_m = i->get<double>("resolution_m", y.resolution_m);
      y.width_px = i->get<int>("width_px", y.width_px);
      y.height_px = i->get<int>("height_px", y.height_px);
      y.window = imageWindowFromString(i->get<std::string>("window", imageWindowName(y.window)), i->where());
      y.forward_margin_m = i->get<double>("forward_margin_m", y.forward_margin_m);
      i->finish();
    }
    c->finish();
  }
  m.finish();
  o.validate(m.where());
  return o;
}

void DetectorOptions::validate(const std::string& where) const {
  if (!(range_limit_margin_m >= 0.0) || !(range_limit_margin_rel >= 0.0 && range_limit_margin_rel < 0.5))
    throw ConfigError(where + ": range_limit_margin_m must be >= 0 and range_limit_margin_rel in [0, 0.5)");
  if (!(absorbed_free_m > 0.0) || !(absorbed_min_likelihood >= 0.0 && absorbed_min_likelihood <= 1.0))
    throw ConfigError(where + ": absorbed_free_m must be > 0 and absorbed_min_likelihood in [0, 1]");
  if (attached_gap_beams < -1 || attached_gap_beams > 16)
    throw ConfigError(where + ": attached_gap_beams must be in [-1, 16] (-1 = off)");
  background.validate(where + ": background");
  evidence.validate(where);
  cluster.validate(where + ": cluster");
  heuristic.validate(where + ": heuristic");
  learned.validate(where);
  cnn.validate(where + ": cnn");
  checkPersonDetectorName(detector);  // ConfigError listing the known names
}

DetectionPipeline::DetectionPipeline(std::string sensor, site::MountHeight mount, DetectorOptions options)
    : sensor_(std::move(sensor)), mount_(mount), options_(std::move(options)) {
  options_.validate("DetectorOptions for sensor '" + sensor_ + "'");
  if (options_.use_background) background_ = std::make_unique<mapping::BackgroundModel>(options_.background);
  detector_ = makePersonDetector(options_.detector, options_.heuristic, options_.learned, options_.cnn);
}

DetectionPipeline::~DetectionPipeline() = default;
DetectionPipeline::DetectionPipeline(DetectionPipeline&&) noexcept = default;
DetectionPipeline& DetectionPipeline::operator=(DetectionPipeline&&) noexcept = default;

void DetectionPipeline::setBackground(mapping::BackgroundModel model) {
  background_ = std::make_unique<mapping::BackgroundModel>(std::move(model));
  options_.use_background = true;
}

void DetectionPipeline::setPersonDetector(std::unique_ptr<PersonDetector> detector) {
  if (detector) detector_ = std::move(detector);
}

void DetectionPipeline::setReference(std::shared_ptr<const mapping::BackgroundModel> reference) {
  reference_ = std::move(reference);
}

namespace {
/// Marks each detection whose nearby kept returns (within its half width
/// plus a leg spacing) lie mostly in front of the reference.
void markOffReference(std::vector<Detection>& dets, const sensors::Scan& scan, const std::vector<uint8_t>& kept,
                      const std::vector<uint8_t>& off_ref) {
  const double inc = scan.angle_increment_rad;
  const int n = static_cast<int>(scan.size());
  if (n == 0 || inc == 0.0) return;
  for (Detection& d : dets) {
    const double range = d.position_m.norm();
    if (!(range > 1e-3)) continue;
    const double radius = 0.5 * d.width_m + 0.15;
    const double half = std::atan2(radius, range);
    const double a = std::atan2(d.position_m.y(), d.position_m.x()) - scan.angle_min_rad;
    const double two_pi = 2.0 * geometry::kPi;
    int centre = -1;
    for (double k : {0.0, two_pi, -two_pi}) {
      const double f = (a + k) / inc;
      if (f >= -0.5 && f <= n - 0.5) centre = static_cast<int>(std::lround(f));
    }
    if (centre < 0) continue;
    const int w = static_cast<int>(std::ceil(half / std::abs(inc)));
    int total = 0, off = 0;
    for (int i = std::max(0, centre - w); i <= std::min(n - 1, centre + w); ++i) {
      if (!kept[static_cast<std::size_t>(i)]) continue;
      if ((scan.point(static_cast<std::size_t>(i)) - d.position_m).norm() > radius + 0.1) continue;
      ++total;
      off += off_ref[static_cast<std::size_t>(i)];
    }
    d.off_reference = total > 0 && 2 * off >= total;
  }
}
/// Detection::attached: a detection one of whose clusters ends, past at
/// most `gap` beams without a return, on a return of another cluster that
/// is nearer to the sensor than that end and not part of the detection. A
/// one-cluster detection has its cluster's point count and width and lies
/// near its centroid; a two-leg one has the two clusters' point counts and
/// lies near their midpoint (the detectors' own leg pairing).
void markAttached(std::vector<Detection>& dets, const std::vector<Cluster>& clusters, const sensors::Scan& scan,
                  int gap) {
  if (gap < 0 || clusters.size() < 2 || dets.empty()) return;
  const int n = static_cast<int>(scan.size());
  const int m = static_cast<int>(clusters.size());
  // Clusters come in scan order: the return past cluster k's end (beam
  // `end`, walking `step`) can only be the first beam of its neighbour in
  // that order. That neighbour when it is nearer than the end and not
  // `other`, else -1 (a background return: free space between; none; a
  // cluster too small to keep).
  auto host = [&](int k, int other, int end, int step) {
    const int j = k + step;
    if (j < 0 || j >= m || j == other) return -1;
    const Cluster& c = clusters[static_cast<std::size_t>(j)];
    if (c.beams.empty()) return -1;
    int i = end + step;
    for (int skipped = 0; i >= 0 && i < n && !scan.isReturn(static_cast<std::size_t>(i)) && skipped < gap; ++skipped)
      i += step;
    if (i != (step > 0 ? c.beams.front() : c.beams.back())) return -1;
    return scan.ranges_m[static_cast<std::size_t>(i)] < scan.ranges_m[static_cast<std::size_t>(end)] ? j : -1;
  };
  auto cut = [&](int k, int other) {
    const Cluster& c = clusters[static_cast<std::size_t>(k)];
    if (c.beams.empty()) return -1;
    const int j = host(k, other, c.beams.front(), -1);
    return j >= 0 ? j : host(k, other, c.beams.back(), +1);
  };
  auto mark = [&](Detection& d, int j) {
    d.attached = true;
    d.attached_to_m = clusters[static_cast<std::size_t>(j)].centroid;
  };
  std::vector<int> near;  // clusters within a leg pairing of a two-leg detection
  for (Detection& d : dets) {
    bool found = false;
    for (int k = 0; k < m && !found; ++k) {
      const Cluster& c = clusters[static_cast<std::size_t>(k)];
      if (c.npoints() != d.npoints || c.width_m != d.width_m || (c.centroid - d.position_m).norm() > 0.2) continue;
      found = true;
      if (const int j = cut(k, -1); j >= 0) mark(d, j);
    }
    // Two legs: at the midpoint of their clusters (each within a leg pairing
    // distance of it), their point counts summed.
    if (found) continue;
    near.clear();
    for (int k = 0; k < m; ++k) {
      const Cluster& c = clusters[static_cast<std::size_t>(k)];
      if (c.npoints() < d.npoints && (c.centroid - d.position_m).norm() <= 1.0) near.push_back(k);
    }
    for (std::size_t x = 0; x < near.size() && !found; ++x)
      for (std::size_t y = x + 1; y < near.size() && !found; ++y) {
        const int a = near[x], b = near[y];
        const Cluster& ca = clusters[static_cast<std::size_t>(a)];
        const Cluster& cb = clusters[static_cast<std::size_t>(b)];
        if (ca.npoints() + cb.npoints() != d.npoints || (0.5 * (ca.centroid + cb.centroid) - d.position_m).norm() > 0.1)
          continue;
        found = true;
        int j = cut(a, b);
        if (j < 0) j = cut(b, a);
        if (j >= 0) mark(d, j);
      }
  }
}

/// Neither neighbour of the cluster (the first returns outside it) lies
/// within `free_m` behind it or in front of it: it stands free of walls.
bool standsFree(const Cluster& c, const sensors::Scan& scan, double free_m) {
  if (c.beams.empty()) return false;
  const int n = static_cast<int>(scan.size());
  auto sideFree = [&](int i, int step) {
    for (int k = 0; k < 3; ++k, i += step) {  // skip up to two no-returns
      if (i < 0 || i >= n) return true;
      if (!scan.isReturn(static_cast<std::size_t>(i))) continue;
      return scan.ranges_m[static_cast<std::size_t>(i)] > c.range_m + free_m;
    }
    return true;
  };
  return sideFree(c.beams.front() - 1, -1) && sideFree(c.beams.back() + 1, +1);
}
}  // namespace

void DetectionPipeline::setStaticMap(std::shared_ptr<const mapping::StaticMap> map, const geometry::Pose2& T_site_sensor) {
  map_ = std::move(map);
  T_site_sensor_ = T_site_sensor;
}

void DetectionPipeline::setEvidence(const mapping::EvidenceGrid* grid, const geometry::Pose2& T_site_sensor) {
  evidence_ = grid;
  T_evidence_sensor_ = T_site_sensor;
}

void DetectionPipeline::refreshDirections(const sensors::Scan& scan) {
  const std::size_t n = scan.size();
  if (cos_.size() == n && dir_angle_min_rad_ == scan.angle_min_rad && dir_increment_rad_ == scan.angle_increment_rad)
    return;
  cos_.resize(n);
  sin_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = scan.angle(i);  // as scan.point() computes it: the same values
    cos_[i] = std::cos(a);
    sin_[i] = std::sin(a);
  }
  dir_angle_min_rad_ = scan.angle_min_rad;
  dir_increment_rad_ = scan.angle_increment_rad;
}

SensorDetections DetectionPipeline::process(const sensors::Scan& scan) {
  const std::size_t n = scan.size();
  refreshDirections(scan);
  moving_.assign(n, 0);
  moving_beams_.clear();
  moving_points_.clear();
  if (background_) {
    if (background_->beams() != 0 && background_->beams() != n) {
      throw InputError("sensor '" + sensor_ + "': scan with " + std::to_string(n) +
                       " beams, the background model has " + std::to_string(background_->beams()));
    }
    if (options_.learn_online) {
      background_->classifyAndUpdate(scan, states_);
    } else {
      background_->classify(scan, states_);
    }
  } else {
    states_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      states_[i] = scan.isReturn(i) ? mapping::BeamState::kForeground : mapping::BeamState::kNoReturn;
    }
  }
  if (reference_) {
    const std::string bad = reference_->geometryMismatch(scan);
    if (!bad.empty()) throw InputError("sensor '" + sensor_ + "': the empty-site reference does not match: " + bad);
    reference_->classify(scan, ref_states_);
    off_ref_.assign(n, 0);
  } else {
    off_ref_.clear();
  }
  const double range_limit =
      background_ && scan.range_max_m > 0
          ? scan.range_max_m - std::max(options_.range_limit_margin_m, options_.range_limit_margin_rel * scan.range_max_m)
          : std::numeric_limits<double>::infinity();
  const bool look_absorbed = !reference_ && background_ && options_.absorbed_shape;
  absorbed_.assign(look_absorbed ? n : 0, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (look_absorbed && states_[i] == mapping::BeamState::kBackground && scan.ranges_m[i] <= range_limit)
      absorbed_[i] = 1;
    if (reference_ && ref_states_[i] == mapping::BeamState::kForeground && scan.ranges_m[i] <= range_limit) {
      // In front of the empty site: kept whatever the learnt background
      // says (it absorbs a person who stands long enough).
      off_ref_[i] = 1;
      states_[i] = mapping::BeamState::kForeground;
    }
    if (states_[i] != mapping::BeamState::kForeground) continue;
    if (scan.ranges_m[i] > range_limit) {
      states_[i] = mapping::BeamState::kBackground;  // at the range limit: flicker, not a person
      continue;
    }
    const Eigen::Vector2d p = point(scan, i);
    if (evidence_ && !(reference_ && off_ref_[i]) && evidence_->isStatic(T_evidence_sensor_ * p)) {
      states_[i] = mapping::BeamState::kBackground;  // a surface that is always there
      continue;
    }
    if (map_ && !(reference_ && off_ref_[i])) {
      const Eigen::Vector2d p_site = T_site_sensor_ * p;
      if (map_->isStatic(p_site) || (options_.map_require_free && map_->stateAt(p_site) != mapping::CellState::kFree)) {
        states_[i] = mapping::BeamState::kBackground;
        continue;
      }
    }
    moving_[i] = 1;
    moving_beams_.push_back(static_cast<int>(i));
    moving_points_.push_back(p);
  }
  clusterPoints(scan, moving_beams_, moving_points_, options_.cluster, clusters_, spare_clusters_);
  DetectorContext ctx;
  ctx.scan = &scan;
  ctx.mount = mount_;
  ctx.kept_beams = &moving_;
  SensorDetections out;
  out.sensor = sensor_;
  out.stamp_ns = scan.stamp_ns;
  out.seq = scan.seq;
  out.detections = detector_->detect(clusters_, ctx);
  if (reference_) markOffReference(out.detections, scan, moving_, off_ref_);
  markAttached(out.detections, clusters_, scan, options_.attached_gap_beams);
  absorbed_detections_.clear();
  if (look_absorbed) {
    std::vector<Cluster> free;
    for (Cluster& c : clusterScan(scan, absorbed_, options_.cluster))
      if (c.width_m <= 1.0 && standsFree(c, scan, options_.absorbed_free_m)) free.push_back(std::move(c));
    if (!free.empty()) {
      std::vector<uint8_t> kept(n, 0);
      for (const Cluster& c : free)
        for (int b : c.beams) kept[static_cast<std::size_t>(b)] = 1;
      DetectorContext actx = ctx;
      actx.kept_beams = &kept;
      for (Detection& d : detector_->detect(free, actx))
        if (d.likelihood >= options_.absorbed_min_likelihood) absorbed_detections_.push_back(d);
    }
  }
  return out;
}

}  // namespace laflector::detection
