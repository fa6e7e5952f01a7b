#include "eval/eval_app.h"

#include <fstream>
#include <ostream>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "eval/csv_io.h"
#include "eval/detection_eval.h"
#include "eval/held_apart_split.h"
#include "eval/platform_frame.h"
#include "eval/plot.h"
#include "eval/lcm_io.h"

namespace laflector::eval {

void addEvalFlags(CLI::App& app, EvalAppArgs& a) {
  app.description(
      "Scores tracks against ground truth (CLEAR MOT, IDF1, HOTA, PeTra error, paper criteria),\n"
      "or detections against labelled positions (precision/recall).");
  app.add_option("--gt", a.gt, "ground truth CSV (t,person_id,x,y) or LCM log (GROUND_TRUTH)");
  app.add_option("--tracks", a.tracks, "tracks CSV (t,track_id,x,y,vx,vy) or LCM log (TRACKS)");
  app.add_option("--gt-labels", a.gt_labels,
                 "a label CSV (scan_stamp_ns,id,x,y[,...], no header) as the ground truth (t = stamp, person = id)");
  app.add_option("--platform-poses", a.platform_poses,
                 "platform poses CSV t,x,y,yaw_rad (laflector-tracker --platform-poses-csv): score the tracks in the "
                 "platform frame (labels made in the frame of a sensor mounted at the platform origin)");
  app.add_option("--json", a.json, "write the JSON summary here");
  app.add_option("--png", a.png, "write a plot of the error over time per person here");
  app.add_option("--detections", a.detections, "detections CSV (t,sensor,x,y,score): detection mode");
  app.add_option("--labels", a.labels, "label CSV (scan_stamp_ns,id,x,y[,...], no header): detection mode");
  app.add_option("--threshold-m", a.options.match.threshold_m, "matching distance threshold [m]")
      ->capture_default_str();
  app.add_option("--time-tolerance-s", a.options.time_tolerance_s, "track row to GT frame time tolerance [s]")
      ->capture_default_str();
  app.add_option("--hota-zero-similarity-m", a.options.hota.zero_similarity_m,
                 "HOTA: distance of zero similarity [m]")
      ->capture_default_str();
  app.add_option("--petra-penalty-m", a.options.petra.penalty_m, "PeTra: error when no estimate [m]")
      ->capture_default_str();
  app.add_option("--max-gap-s", a.options.criteria.max_gap_s, "paper positioning: longest unmatched stretch [s]")
      ->capture_default_str();
  app.add_option("--max-mean-error-m", a.options.criteria.max_mean_error_m,
                 "paper positioning: mean matched error per person [m]")
      ->capture_default_str();
  app.add_option("--min-count-fraction", a.options.criteria.min_count_fraction,
                 "paper classification: fraction of frames with the right track count")
      ->capture_default_str();
  app.add_option("--min-dominant-fraction", a.options.criteria.min_dominant_fraction,
                 "paper identification: person frames covered by its dominant track")
      ->capture_default_str();
  app.add_option("--standing-radius-m", a.options.standing.max_radius_m,
                 "standing for the whole window: in every frame and never farther than this from the mean position [m]")
      ->capture_default_str();
  app.add_option("--track-channel", a.track_channel, "tracks channel in an LCM log")->capture_default_str();
  app.add_option("--gt-channel", a.gt_channel, "ground truth channel in an LCM log")->capture_default_str();
  app.add_option("--track-states", a.track_states,
                 "track_t states scored from an LCM log (tentative,confirmed,coasting,deleted,occluded,all)")
      ->capture_default_str();
  app.add_option("--sensor", a.detection.sensor, "detection mode: only detections of this sensor");
  app.add_option("--label-tag", a.detection.label_tag, "detection mode: only labels with this frame id / tag");
  app.add_flag("--per-leg", a.detection.per_leg, "detection mode: score against every leg label, no merging");
  app.add_option("--merge-legs-within-m", a.detection.merge_legs_within_m,
                 "detection mode: merge labels closer than this into one person [m]")
      ->capture_default_str();
  app.add_option("--min-score", a.detection.min_score, "detection mode: drop detections with a lower score");
  app.add_option("--region-radius-m", a.detection.region_radius_m,
                 "detection mode: score only detections within this distance of a label of their frame (partial labels)");
  app.add_option("--held-apart", a.held_apart,
                 "detection mode: score only the train or test part of the label file's held-apart split (train|test|all)")
      ->capture_default_str();
  app.add_flag("--exclude-sitting", a.options.gt_filter.exclude_sitting,
               "do not score GT people out of the scan plane (sitting=1 / visible_plane=0)");
  app.add_flag("--fill-empty-frames", a.options.gt_filter.fill_empty_frames,
               "score empty frames inside GT gaps (tracks there are false positives)");
  app.add_flag("--exclude-unseen", a.options.gt_filter.exclude_unseen,
               "do not score GT people no beam hit (visible=0)");
  app.add_flag("--quiet", a.quiet, "no table on stdout");
}

namespace {

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f || !(f << text)) throw InputError(path + ": cannot write");
}

int runTracking(const EvalAppArgs& a, std::ostream& out) {
  if ((a.gt.empty() && a.gt_labels.empty()) || a.tracks.empty())
    throw ConfigError("laflector-eval needs --gt (or --gt-labels) and --tracks (or --detections and --labels)");
  if (!a.gt.empty() && !a.gt_labels.empty()) throw ConfigError("give --gt or --gt-labels, not both");
  ReadResult<GtSample> gt{{}, SkipCounter(a.gt_labels)};
  if (!a.gt_labels.empty()) {
    auto labels = readLabelsCsv(a.gt_labels);
    gt.samples = labelsAsGroundTruth(labels.samples);
    gt.skips = std::move(labels.skips);
  } else {
    gt = isLcmLog(a.gt) ? readGroundTruthLcmLog(a.gt, a.gt_channel) : readGroundTruthCsv(a.gt);
  }
  ReadResult<TrackSample> tracks;
  if (isLcmLog(a.tracks)) {
    LcmTracksOptions lo;
    lo.channel = a.track_channel;
    lo.states = parseTrackStates(a.track_states);
    tracks = readTracksLcmLog(a.tracks, lo);
  } else {
    tracks = readTracksCsv(a.tracks);
  }
  const std::string gt_source = a.gt.empty() ? a.gt_labels : a.gt;
  if (gt.samples.empty()) throw InputError(gt_source + ": no ground-truth rows to score");
  if (!a.platform_poses.empty()) {
    const auto poses = readPlatformPosesCsv(a.platform_poses);
    if (poses.samples.empty()) throw InputError(a.platform_poses + ": no platform poses");
    tracks.samples = tracksInPlatformFrame(tracks.samples, poses.samples, tracks.skips);
  }
  EvalReport report = evaluate(gt.samples, tracks.samples, a.options);
  report.gt_source = gt_source;
  report.tracks_source = a.tracks;
  report.skipped_gt_rows = gt.skips.total();
  report.skipped_track_rows = tracks.skips.total();
  if (!a.quiet) out << reportTable(report);
  if (!a.json.empty()) writeText(a.json, reportJson(report));
  if (!a.png.empty()) writeErrorPlot(report, a.png);
  return 0;
}

int runDetections(const EvalAppArgs& a, std::ostream& out) {
  if (a.detections.empty() || a.labels.empty())
    throw ConfigError("detection mode needs both --detections and --labels");
  DetectionEvalOptions o = a.detection;
  o.threshold_m = a.options.match.threshold_m;
  o.time_tolerance_s = a.options.time_tolerance_s;
  o.petra = a.options.petra;
  const auto det = readDetectionsCsv(a.detections);
  const auto labels = readLabelsCsv(a.labels);
  if (labels.samples.empty()) throw InputError(a.labels + ": no labels to score");
  const SplitSelection part = parseSplitSelection(a.held_apart);
  if (part != SplitSelection::kAll) {
    const HeldApartSplit* split = heldApartSplitFor(a.labels);
    if (!split) throw ConfigError(a.labels + ": --held-apart: no held-apart split is defined for this label file");
    std::vector<int64_t> stamps;
    for (const auto& l : labels.samples) stamps.push_back(l.stamp_ns);
    const int64_t start = testStartNs(stamps, split->by, split->train_fraction);
    if (part == SplitSelection::kTest) o.from_stamp_ns = start;
    else o.to_stamp_ns = start;
  }
  const DetectionEvalResult r = evaluateDetections(det.samples, labels.samples, o);
  if (!a.quiet) out << detectionTable(r, o);
  if (!a.json.empty()) writeText(a.json, detectionJson(r, o, a.detections, a.labels));
  return 0;
}

}  // namespace

int runEvalApp(const EvalAppArgs& a, std::ostream& out) {
  if (!a.detections.empty() || !a.labels.empty()) return runDetections(a, out);
  return runTracking(a, out);
}

}  // namespace laflector::eval
