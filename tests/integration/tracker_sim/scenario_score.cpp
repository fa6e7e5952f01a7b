#include "scenario_score.h"

#include "testing/test_util.h"
#include "vector_source.h"

#include <cstdlib>
#include <fstream>

namespace laflector::tracker_app {

ScenarioScore scoreScenario(const std::string& name, int run, double duration_s, const std::string& model,
                            bool keep_sim, bool exclude_unseen, uint64_t seed) {
  ScenarioScore s;
  sim::SimOptions so;
  so.duration_s = duration_s;
  sim::SimOutput out = sim::simulate(sim::makeScenario(name, run, seed), so);
  OfflineOptions o;
  o.quiet = true;
  o.progress = false;
  o.model = model;
  // The simulator has no clutter the background cannot learn, and its people
  // often stand where they start: the clutter rule is off here (defaults
  // keep it on for real recordings).
  static const std::string opts = [] {
    const std::string path = testing::makeTempDir("scenario_opts") + "/tracker.yaml";
    std::ofstream(path) << "lifecycle:\n  confirm_min_travel_m: 0.0\n";
    return path;
  }();
  o.options_path = opts;
  // LAFLECTOR_DEBUG_DIR=dir keeps the tracks and ground truth of every run.
  const char* debug_dir = std::getenv("LAFLECTOR_DEBUG_DIR");
  if (debug_dir) {
    const std::string stem = std::string(debug_dir) + "/" + name + std::to_string(run) + (model.empty() ? "" : "_" + model);
    o.tracks_csv = stem + "_tracks.csv";
    o.include_coasting = true;
    std::ofstream(stem + "_gt.csv") << sim::groundTruthCsv(out.ground_truth);
  }
  s.result = runOffline(out.site, [&] { return std::make_unique<VectorSource>(out.scans); }, o);
  std::vector<eval::GtSample> gt;
  for (const auto& g : out.ground_truth) {
    eval::GtSample x{g.t(), std::to_string(g.person_id), {g.x, g.y}};
    x.in_scan_plane = !g.sitting;
    x.seen = g.visible();
    gt.push_back(x);
  }
  eval::EvalOptions eo;
  eo.gt_filter.exclude_sitting = true;          // laflector-eval --exclude-sitting
  eo.gt_filter.exclude_unseen = exclude_unseen;  // [--exclude-unseen]
  std::vector<eval::TrackSample> tracks;
  for (const auto& r : s.result.track_rows)
    tracks.push_back({r.t, std::to_string(r.id), {r.x, r.y}, r.vx, r.vy});
  s.report = eval::evaluate(gt, tracks, eo);
  if (keep_sim) s.sim = std::move(out);
  return s;
}

}  // namespace laflector::tracker_app
