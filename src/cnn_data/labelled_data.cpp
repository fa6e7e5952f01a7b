#include "cnn_data/labelled_data.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "eval/csv_io.h"
#include "eval/detection_eval.h"
#include "eval/held_apart_split.h"
#include "eval/petra.h"
#include "sensors/scan_source.h"

namespace laflector::cnn_data {

namespace {
constexpr int64_t kStampTolerance_ns = 2'000'000;

std::string requireFile(const std::string& data_dir, const std::string& rel) {
  const std::string p = data_dir + "/" + rel;
  if (!std::filesystem::exists(p)) throw InputError("labelled data: '" + p + "' not found");
  return p;
}

/// Labels of one file for one sensor key, and that file's held-apart split.
void addLabels(LabelledRecording& rec, const std::string& path, const std::string& sensor) {
  const auto r = eval::readLabelsCsv(path);
  if (r.samples.empty()) throw InputError("labelled data: no labels in '" + path + "'");
  const eval::HeldApartSplit* split = eval::heldApartSplitFor(path);
  if (!split) throw InputError("labelled data: '" + path + "' has no held-apart split");
  std::vector<int64_t> stamps;
  for (const auto& l : r.samples) {
    rec.labels[sensor][l.stamp_ns].push_back({l.p.x_m, l.p.y_m});
    stamps.push_back(l.stamp_ns);
  }
  rec.test_start_ns[sensor] = eval::testStartNs(stamps, split->by, split->train_fraction);
}
}  // namespace

bool LabelledRecording::isTrain(const sensors::Scan& scan) const {
  auto it = test_start_ns.find(scan.sensor);
  if (it == test_start_ns.end()) it = test_start_ns.find("");
  return it != test_start_ns.end() && eval::splitPartOf(scan.header_stamp_ns, it->second) == eval::SplitPart::kTrain;
}

const std::vector<Eigen::Vector2d>* LabelledRecording::labelsOf(const sensors::Scan& scan) const {
  for (const std::string& key : {scan.sensor, std::string()}) {
    const auto it = labels.find(key);
    if (it == labels.end()) continue;
    const auto& m = it->second;
    auto j = m.lower_bound(scan.header_stamp_ns - kStampTolerance_ns);
    if (j != m.end() && std::abs(j->first - scan.header_stamp_ns) <= kStampTolerance_ns) return &j->second;
  }
  return nullptr;
}

LabelledRecording twoLasersWalkers(const std::string& data_dir) {
  LabelledRecording rec;
  rec.name = "two_lasers_walkers";
  rec.recording = requireFile(data_dir, "ros1/two_lasers_walkers.bag");
  addLabels(rec, requireFile(data_dir, "labels/two_lasers_walkers_front_legs.csv"), "front_laser_link");
  addLabels(rec, requireFile(data_dir, "labels/two_lasers_walkers_back_legs.csv"), "back_laser_link");
  return rec;
}

LabelledRecording personFollowingOutdoor(const std::string& data_dir) {
  LabelledRecording rec;
  rec.name = "person_following_outdoor";
  rec.person_labels = true;
  rec.recording = requireFile(data_dir, "ros1/person_following_outdoor.bag.zip");
  // Label stamps are the scans' header stamps (130 s behind bag time).
  addLabels(rec, requireFile(data_dir, "labels/person_following_outdoor_gt.csv"), "");
  return rec;
}

std::vector<sensors::Scan> readScans(const std::string& path) {
  sensors::SourceOptions o;
  o.quiet = true;
  return sensors::readAllScans(path, o);
}

HeldOutFigures evaluateHeldOut(const LabelledRecording& rec, const std::vector<sensors::Scan>& scans,
                               const detection::DetectorOptions& options, int test_stride, bool train_part) {
  std::map<std::string, detection::DetectionPipeline> pipes;
  std::vector<eval::DetectionSample> dets;
  std::vector<eval::LabelSample> labels;
  HeldOutFigures f;
  double petra_sum = 0, petra_sq = 0, seconds = 0, radial = 0, lateral = 0;
  int64_t petra_n = 0, detected = 0, with_any = 0, processed = 0, test_seen = 0;
  for (const auto& s : scans) {
    const auto* l = rec.labelsOf(s);
    const bool scored = l && rec.isTrain(s) == train_part && test_seen++ % std::max(1, test_stride) == 0;
    if (!scored && !options.use_background) continue;
    auto it = pipes.find(s.sensor);
    if (it == pipes.end()) it = pipes.emplace(s.sensor, detection::DetectionPipeline(s.sensor, site::MountHeight::kLeg, options)).first;
    const auto t0 = std::chrono::steady_clock::now();
    const auto out = it->second.process(s);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++processed;
    if (!scored) continue;
    ++f.scans;
    const double t = static_cast<double>(s.header_stamp_ns) * 1e-9;
    for (const auto& d : out.detections) dets.push_back({t, s.sensor, {d.position_m.x(), d.position_m.y()}, d.likelihood});
    for (const auto& p : *l) labels.push_back({s.header_stamp_ns, s.sensor, {p.x(), p.y()}});
    with_any += !out.detections.empty();
    if (rec.person_labels) {
      for (const auto& p : *l) {
        double best = eval::PetraOptions{}.penalty_m;  // no detection: the PeTra penalty
        Eigen::Vector2d nearest = p;
        for (const auto& d : out.detections) {
          const double e = (d.position_m - p).norm();
          if (e < best) best = e, nearest = d.position_m;
        }
        petra_sum += best, petra_sq += best * best, ++petra_n;
        if (best <= 0.5) {
          ++detected;
          const Eigen::Vector2d ray = p.normalized(), side(-ray.y(), ray.x());
          radial += (nearest - p).dot(ray), lateral += (nearest - p).dot(side);
        }
      }
    }
  }
  // Per sensor, so that two lasers with equal stamps are not one frame.
  int64_t tp = 0, fp = 0, fn = 0;
  for (const auto& [sensor, pipe] : pipes) {
    eval::DetectionEvalOptions eo;
    eo.sensor = sensor;
    eo.label_tag = sensor;
    eo.per_leg = false;
    const auto r = eval::evaluateDetections(dets, labels, eo);  // eo.sensor keeps this sensor's detections
    tp += r.true_positives, fp += r.false_positives, fn += r.misses, f.labels += r.labels;
  }
  f.precision = tp + fp ? static_cast<double>(tp) / (tp + fp) : NAN;
  f.recall = tp + fn ? static_cast<double>(tp) / (tp + fn) : NAN;
  f.f1 = 2 * f.precision * f.recall / (f.precision + f.recall);
  f.petra_mean_m = petra_n ? petra_sum / petra_n : NAN;
  f.petra_std_m = petra_n ? std::sqrt(std::max(0.0, petra_sq / petra_n - f.petra_mean_m * f.petra_mean_m)) : NAN;
  f.detected_fraction = petra_n ? static_cast<double>(detected) / petra_n : NAN;
  f.mean_radial_error_m = detected ? radial / detected : NAN;
  f.mean_lateral_error_m = detected ? lateral / detected : NAN;
  f.any_detection_fraction = f.scans ? static_cast<double>(with_any) / f.scans : NAN;
  f.ms_per_scan = processed ? 1e3 * seconds / processed : 0;
  return f;
}

}  // namespace laflector::cnn_data
