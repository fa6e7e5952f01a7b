#include "training/training_data.h"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>

#include "common/error.h"
#include "eval/csv_io.h"
#include "mapping/background_model.h"
#include "sensors/scan_source.h"
#include "sim/simulate.h"

namespace laflector::training {

namespace {

std::vector<sensors::Scan> readScans(const std::string& path, const std::string& topic = "") {
  sensors::SourceOptions so;
  so.quiet = true;
  if (!topic.empty()) so.topics.push_back(topic);
  auto out = sensors::readAllScans(path, so);
  if (out.empty()) throw InputError(path + ": no scans");
  return out;
}

std::string fileName(const std::string& p) { return std::filesystem::path(p).filename().string(); }

struct Labels {
  std::map<int64_t, std::vector<Eigen::Vector2d>> by_stamp;
  std::string tag;  ///< tag of the first row (the sensor's frame id for leg labels)
  int64_t test_start_ns = std::numeric_limits<int64_t>::min();
};

Labels readLabels(const std::string& csv, eval::SplitSelection part) {
  const auto rows = eval::readLabelsCsv(csv);
  if (rows.samples.empty()) throw InputError(csv + ": no labels");
  Labels l;
  l.tag = rows.samples.front().tag;
  std::vector<int64_t> stamps;
  for (const auto& r : rows.samples) stamps.push_back(r.stamp_ns);
  if (part != eval::SplitSelection::kAll) {
    const auto* split = eval::heldApartSplitFor(csv);
    if (!split) throw ConfigError(csv + ": no held-apart split is defined for this label file");
    l.test_start_ns = eval::testStartNs(stamps, split->by, split->train_fraction);
  }
  for (const auto& r : rows.samples) {
    const bool test = eval::splitPartOf(r.stamp_ns, l.test_start_ns) == eval::SplitPart::kTest;
    if (part == eval::SplitSelection::kTrain && test) continue;
    if (part == eval::SplitSelection::kTest && !test) continue;
    l.by_stamp[r.stamp_ns].push_back({r.p.x_m, r.p.y_m});
  }
  return l;
}

double nearest(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& q) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& x : q) best = std::min(best, (x - p).norm());
  return best;
}

/// Offline background of one sensor over the whole recording, then the
/// fraction of each cluster's beams that are background (each scan is
/// classified once, for all its clusters; the model no longer learns).
struct StaticCheck {
  mapping::BackgroundModel model;
  std::vector<mapping::BeamState> states;
  const sensors::Scan* classified = nullptr;  // the scan `states` describes
  double fraction(const sensors::Scan& s, const detection::Cluster& c) {
    if (classified != &s) {
      model.classify(s, states);
      classified = &s;
    }
    std::size_t bg = 0;
    for (int b : c.beams) bg += states[static_cast<std::size_t>(b)] == mapping::BeamState::kBackground;
    return c.beams.empty() ? 0.0 : static_cast<double>(bg) / static_cast<double>(c.beams.size());
  }
};

}  // namespace

std::vector<Sample> legLabelSamples(const std::string& recording, const std::string& labels_csv,
                                    eval::SplitSelection part, const DataOptions& o) {
  const Labels labels = readLabels(labels_csv, part);
  std::vector<sensors::Scan> scans;
  for (auto& s : readScans(recording))
    if (s.sensor == labels.tag || s.topic == labels.tag || s.topic == "/" + labels.tag) scans.push_back(std::move(s));
  if (scans.empty()) throw InputError(recording + ": no scans of sensor '" + labels.tag + "' (labels " + labels_csv + ")");
  StaticCheck bg;
  for (const auto& s : scans) bg.model.update(s);
  std::vector<Sample> out;
  const std::string source = fileName(labels_csv);
  for (const auto& s : scans) {
    const auto it = labels.by_stamp.find(s.header_stamp_ns);
    if (it == labels.by_stamp.end()) continue;
    for (const auto& c : detection::clusterAllReturns(s, o.cluster)) {
      const double d = nearest(c.centroid, it->second);
      int label = -1;
      if (d <= o.leg_positive_m) {
        label = 1;
      } else if (d > 0.5 && bg.fraction(s, c) >= o.static_fraction) {
        label = 0;
      }
      if (label >= 0) out.push_back({detection::computeClusterFeatures(c, s), label, source});
    }
  }
  return out;
}

std::vector<Sample> followedPersonSamples(const std::string& recording, const std::string& labels_csv,
                                          eval::SplitSelection part, const DataOptions& o) {
  const Labels labels = readLabels(labels_csv, part);
  std::vector<Sample> out;
  const std::string source = fileName(labels_csv);
  for (const auto& s : readScans(recording)) {
    const auto it = labels.by_stamp.find(s.header_stamp_ns);
    if (it == labels.by_stamp.end()) continue;
    for (const auto& c : detection::clusterAllReturns(s, o.cluster)) {
      const double d = nearest(c.centroid, it->second);
      int label = -1;
      if (d <= o.person_positive_m && c.width_m < 0.8) label = 1;
      else if (d > o.person_negative_m) label = 0;
      if (label >= 0) out.push_back({detection::computeClusterFeatures(c, s), label, source});
    }
  }
  return out;
}

std::vector<Sample> staticNegativeSamples(const std::string& recording, const DataOptions& o) {
  const auto scans = readScans(recording);
  std::map<std::string, StaticCheck> bg;
  for (const auto& s : scans) bg[s.sensor].model.update(s);
  std::map<std::string, int> count;
  std::vector<Sample> out;
  const std::string source = fileName(recording);
  for (const auto& s : scans) {
    if (count[s.sensor]++ % std::max(1, o.static_every_n_scans) != 0) continue;
    for (const auto& c : detection::clusterAllReturns(s, o.cluster))
      if (bg[s.sensor].fraction(s, c) >= o.static_fraction)
        out.push_back({detection::computeClusterFeatures(c, s), 0, source});
  }
  return out;
}

std::vector<Sample> simulatedSamples(const std::string& scenario_name, int run, const DataOptions& o) {
  const sim::Scenario sc = sim::makeScenario(scenario_name, run);
  const sim::SimOutput sim_out = sim::simulate(sc);
  std::map<std::string, std::size_t> sensor_index;
  for (std::size_t i = 0; i < sc.sensors.size(); ++i) sensor_index[sc.sensors[i].name] = i;
  std::vector<Sample> out;
  const std::string source = "sim:" + scenario_name + "/" + std::to_string(run);
  std::map<std::string, int> count;
  for (const auto& s : sim_out.scans) {
    const auto si = sensor_index.find(s.sensor);
    if (si == sensor_index.end()) continue;
    if (count[s.sensor]++ % std::max(1, o.sim_every_n_scans) != 0) continue;
    const sim::SensorSpec& spec = sc.sensors[si->second];
    if (spec.isTorso()) continue;  // leg-height model
    const geometry::Pose2 T_sensor_site = spec.pose.inverse();
    const double t_s = static_cast<double>(s.record_stamp_ns - sc.epoch_ns) * 1e-9;
    std::vector<Eigen::Vector2d> legs, centres;
    for (const auto& p : sc.people) {
      const sim::BodyParts b = p.at(t_s);
      if (!b.present) continue;
      centres.push_back(T_sensor_site * b.center);
      if (b.sitting) continue;
      for (const auto& leg : b.legs) legs.push_back(T_sensor_site * leg.center);
    }
    for (const auto& c : detection::clusterAllReturns(s, o.cluster)) {
      int label = -1;
      if (!legs.empty() && nearest(c.centroid, legs) <= o.leg_positive_m) label = 1;
      else if (centres.empty() || nearest(c.centroid, centres) > o.sim_negative_m) label = 0;
      if (label >= 0) out.push_back({detection::computeClusterFeatures(c, s), label, source});
    }
  }
  return out;
}

}  // namespace laflector::training
