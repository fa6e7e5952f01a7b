#include "detection/detection_pipeline.h"

#include <algorithm>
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
  o.learned.model = m.get<std::string>("model", o.learned.model);
  o.learned.min_score = m.get<double>("min_score", o.learned.min_score);
  o.learned.leg_centre_offset_m = m.get<double>("leg_centre_offset_m", o.learned.leg_centre_offset_m);
  if (auto b = m.map("background")) o.background = mapping::BackgroundOptions::fromMap(*b);
  if (auto c = m.map("cluster")) {
    ClusterOptions& x = o.cluster;
    x.split_base_m = c->get<double>("split_base_m", x.split_base_m);
    x.split_beam_factor = c->get<double>("split_beam_factor", x.split_beam_factor);
    x.max_gap_beams = c->get<int>("max_gap_beams", x.max_gap_beams);
    x.min_points = c->get<int>("min_points", x.min_points);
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
  background.validate(where + ": background");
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

void DetectionPipeline::setStaticMap(std::shared_ptr<const mapping::StaticMap> map, const geometry::Pose2& T_site_sensor) {
  map_ = std::move(map);
  T_site_sensor_ = T_site_sensor;
}

SensorDetections DetectionPipeline::process(const sensors::Scan& scan) {
  const std::size_t n = scan.size();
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
  const double range_limit =
      background_ && scan.range_max_m > 0
          ? scan.range_max_m - std::max(options_.range_limit_margin_m, options_.range_limit_margin_rel * scan.range_max_m)
          : std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (states_[i] != mapping::BeamState::kForeground) continue;
    if (scan.ranges_m[i] > range_limit) {
      states_[i] = mapping::BeamState::kBackground;  // at the range limit: flicker, not a person
      continue;
    }
    if (map_) {
      const Eigen::Vector2d p_site = T_site_sensor_ * scan.point(i);
      if (map_->isStatic(p_site) || (options_.map_require_free && map_->stateAt(p_site) != mapping::CellState::kFree)) {
        states_[i] = mapping::BeamState::kBackground;
        continue;
      }
    }
    moving_[i] = 1;
    moving_beams_.push_back(static_cast<int>(i));
    moving_points_.push_back(scan.point(i));
  }
  clusters_ = clusterScan(scan, moving_, options_.cluster);
  DetectorContext ctx;
  ctx.scan = &scan;
  ctx.mount = mount_;
  ctx.kept_beams = &moving_;
  SensorDetections out;
  out.sensor = sensor_;
  out.stamp_ns = scan.stamp_ns;
  out.seq = scan.seq;
  out.detections = detector_->detect(clusters_, ctx);
  return out;
}

}  // namespace laflector::detection
