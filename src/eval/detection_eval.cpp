#include "eval/detection_eval.h"
#include "eval/json_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/time.h"
#include "eval/assignment.h"
#include "eval/clear_mot.h"
#include "eval/sequence.h"

namespace laflector::eval {
namespace {

/// Greedy closest-first pairing of labels closer than `within_m`.
std::vector<Point> mergeLegs(const std::vector<Point>& legs, double within_m, int64_t& merged) {
  struct Pair {
    double d;
    std::size_t a, b;
  };
  std::vector<Pair> pairs;
  for (std::size_t a = 0; a < legs.size(); ++a)
    for (std::size_t b = a + 1; b < legs.size(); ++b) {
      const double d = distanceM(legs[a], legs[b]);
      if (d < within_m) pairs.push_back({d, a, b});
    }
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.d < y.d; });
  std::vector<char> used(legs.size(), 0);
  std::vector<Point> out;
  for (const Pair& p : pairs) {
    if (used[p.a] || used[p.b]) continue;
    used[p.a] = used[p.b] = 1;
    out.push_back({0.5 * (legs[p.a].x_m + legs[p.b].x_m), 0.5 * (legs[p.a].y_m + legs[p.b].y_m)});
    ++merged;
  }
  for (std::size_t i = 0; i < legs.size(); ++i)
    if (!used[i]) out.push_back(legs[i]);
  return out;
}


}  // namespace

DetectionEvalResult evaluateDetections(const std::vector<DetectionSample>& detections,
                                       const std::vector<LabelSample>& labels, const DetectionEvalOptions& o) {
  DetectionEvalResult r;
  // Label frames by stamp.
  std::map<int64_t, std::vector<Point>> frames;
  for (const LabelSample& l : labels)
    if (o.label_tag.empty() || l.tag == o.label_tag) frames[l.stamp_ns].push_back(l.p);
  // Frames outside the window still take their scans (so a scan is never
  // moved to a neighbouring frame), but are not scored.
  auto outside = [&](int64_t stamp) { return stamp < o.from_stamp_ns || stamp >= o.to_stamp_ns; };
  for (const auto& f : frames) r.frames_outside_window += outside(f.first);
  std::vector<int64_t> stamps;
  for (const auto& [s, v] : frames) stamps.push_back(s);

  // Detection scans by (sensor, stamp).
  std::map<std::pair<std::string, int64_t>, std::vector<Point>> scans;
  for (const DetectionSample& d : detections) {
    if (!o.sensor.empty() && d.sensor != o.sensor) continue;
    auto& scan = scans[{d.sensor, secondsToNs(d.t_s)}];
    if (d.score >= o.min_score) scan.push_back(d.p);
  }
  const int64_t tol_ns = secondsToNs(o.time_tolerance_s);
  std::map<int64_t, std::pair<int64_t, const std::vector<Point>*>> scan_of_frame;  // stamp -> (|dt|, scan)
  for (const auto& [key, pts] : scans) {
    const int64_t t = key.second;
    auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
    int64_t best = -1, dt = 0;
    if (it != stamps.end()) {
      best = *it;
      dt = *it - t;
    }
    if (it != stamps.begin() && (best < 0 || t - *(it - 1) <= dt)) {
      best = *(it - 1);
      dt = t - best;
    }
    if (best < 0 || dt > tol_ns) {
      ++r.scans_not_scored;
      continue;
    }
    auto f = scan_of_frame.find(best);
    if (f == scan_of_frame.end()) {
      scan_of_frame[best] = {dt, &pts};
    } else {
      ++r.scans_not_scored;
      if (dt < f->second.first) f->second = {dt, &pts};
    }
  }

  double err_sum = 0.0;
  Sequence petra_seq;  // label frames with their detections, for computePetra
  petra_seq.person_ids = {"label"};
  for (const auto& [stamp, raw] : frames) {
    if (outside(stamp)) continue;
    const std::vector<Point> truth = o.per_leg ? raw : mergeLegs(raw, o.merge_legs_within_m, r.merged_pairs);
    static const std::vector<Point> kNone;
    const auto sf = scan_of_frame.find(stamp);
    const std::vector<Point>& all_det = sf == scan_of_frame.end() ? kNone : *sf->second.second;
    if (sf == scan_of_frame.end()) ++r.frames_without_scan;
    Frame pf;
    pf.t_s = static_cast<double>(stamp) * 1e-9;
    pf.gt.assign(truth.size(), 0);
    pf.gt_pos = truth;
    pf.trk_pos = all_det;
    petra_seq.frames.push_back(std::move(pf));
    std::vector<Point> det;
    for (const Point& d : all_det) {
      bool inside = !std::isfinite(o.region_radius_m);
      for (const Point& l : raw) inside = inside || distanceM(d, l) <= o.region_radius_m;
      if (inside) det.push_back(d);
      else ++r.detections_outside_region;
    }
    CostMatrix c(static_cast<int>(truth.size()), static_cast<int>(det.size()), std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < truth.size(); ++i)
      for (std::size_t j = 0; j < det.size(); ++j) {
        const double d = distanceM(truth[i], det[j]);
        if (d <= o.threshold_m) c.at(static_cast<int>(i), static_cast<int>(j)) = d;
      }
    const auto pairs = solveAssignment(c);
    for (const auto& [i, j] : pairs) err_sum += c.at(i, j);
    ++r.frames;
    r.labels += static_cast<int64_t>(truth.size());
    r.detections += static_cast<int64_t>(det.size());
    r.true_positives += static_cast<int64_t>(pairs.size());
    r.false_positives += static_cast<int64_t>(det.size() - pairs.size());
    r.misses += static_cast<int64_t>(truth.size() - pairs.size());
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.precision = r.detections > 0 ? static_cast<double>(r.true_positives) / r.detections : nan;
  r.recall = r.labels > 0 ? static_cast<double>(r.true_positives) / r.labels : nan;
  r.f1 = (r.detections + r.labels) > 0 ? 2.0 * r.true_positives / (r.detections + r.labels) : nan;
  r.mean_error_m = r.true_positives > 0 ? err_sum / r.true_positives : nan;
  const PetraResult petra = computePetra(petra_seq, o.petra);
  r.petra_mean_m = petra.samples > 0 ? petra.mean_m : nan;
  r.petra_std_m = petra.samples > 0 ? petra.std_m : nan;
  r.petra_penalised = petra.penalised;
  return r;
}

std::string detectionJson(const DetectionEvalResult& r, const DetectionEvalOptions& o, const std::string& det_source,
                          const std::string& label_source) {
  nlohmann::ordered_json j;
  j["mode"] = "detection";
  j["precision"] = jsonNumber(r.precision);
  j["recall"] = jsonNumber(r.recall);
  j["f1"] = jsonNumber(r.f1);
  j["true_positives"] = r.true_positives;
  j["false_positives"] = r.false_positives;
  j["misses"] = r.misses;
  j["mean_error_m"] = jsonNumber(r.mean_error_m);
  j["num_frames"] = r.frames;
  j["num_labels"] = r.labels;
  j["num_detections"] = r.detections;
  j["merged_label_pairs"] = r.merged_pairs;
  j["frames_without_scan"] = r.frames_without_scan;
  j["scans_not_scored"] = r.scans_not_scored;
  j["detections_outside_region"] = r.detections_outside_region;
  j["frames_outside_window"] = r.frames_outside_window;
  j["petra_mean_m"] = jsonNumber(r.petra_mean_m);
  j["petra_std_m"] = jsonNumber(r.petra_std_m);
  j["petra_penalised"] = r.petra_penalised;
  j["options"] = {{"threshold_m", o.threshold_m},
                  {"time_tolerance_s", o.time_tolerance_s},
                  {"per_leg", o.per_leg},
                  {"merge_legs_within_m", o.merge_legs_within_m},
                  {"min_score", jsonNumber(o.min_score)},
                  {"sensor", o.sensor},
                  {"label_tag", o.label_tag},
                  {"region_radius_m", jsonNumber(o.region_radius_m)},
                  {"from_stamp_ns", o.from_stamp_ns},
                  {"to_stamp_ns", o.to_stamp_ns},
                  {"petra_penalty_m", o.petra.penalty_m}};
  j["inputs"] = {{"detections", det_source}, {"labels", label_source}};
  return j.dump(2) + "\n";
}

std::string detectionTable(const DetectionEvalResult& r, const DetectionEvalOptions& o) {
  std::ostringstream s;
  s << "laflector-eval (detections): " << r.frames << " labelled frames, " << r.labels
    << (o.per_leg ? " leg labels" : " people (legs closer than " + formatFixed(o.merge_legs_within_m, 2) + " m merged)")
    << ", " << r.detections << " detections (threshold " << formatFixed(o.threshold_m, 2) << " m)\n";
  if (r.frames_without_scan || r.scans_not_scored)
    s << "  " << r.frames_without_scan << " labelled frames without a detection scan, " << r.scans_not_scored
      << " scans not scored\n";
  s << "precision " << formatFixed(r.precision) << "  recall " << formatFixed(r.recall) << "  F1 " << formatFixed(r.f1) << "  (TP "
    << r.true_positives << ", FP " << r.false_positives << ", FN " << r.misses << ", mean error "
    << formatFixed(r.mean_error_m) << " m)\n";
  if (std::isfinite(o.region_radius_m) || r.frames_outside_window)
    s << "  scored: detections within " << formatFixed(o.region_radius_m, 2) << " m of a label ("
      << r.detections_outside_region << " outside), " << r.frames_outside_window << " label frames outside the window\n";
  s << "PeTra error " << formatFixed(r.petra_mean_m) << " +- " << formatFixed(r.petra_std_m) << " m (" << r.petra_penalised
    << " labels penalised " << formatFixed(o.petra.penalty_m, 1) << " m)\n";
  return s.str();
}

}  // namespace laflector::eval
