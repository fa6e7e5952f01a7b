#include "eval/evaluate.h"
#include "eval/json_format.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <nlohmann/json.hpp>

namespace laflector::eval {
namespace {

using Json = nlohmann::ordered_json;

/// Integer-looking ids are written as numbers, others as strings.
Json idJson(const std::string& id) {
  char* end = nullptr;
  const long long v = std::strtoll(id.c_str(), &end, 10);
  if (!id.empty() && *end == '\0') return Json(v);
  return Json(id);
}


}  // namespace

EvalReport evaluate(const std::vector<GtSample>& gt, const std::vector<TrackSample>& tracks,
                    const EvalOptions& options) {
  EvalReport r;
  r.options = options;
  GtFilter filter = options.gt_filter;
  filter.excluded_radius_m = options.match.threshold_m;
  r.seq = buildSequence(gt, tracks, options.time_tolerance_s, filter);
  r.mot = computeClearMot(r.seq, options.match);
  r.identity = computeIdentity(r.seq, options.match);
  r.hota = computeHota(r.seq, options.hota);
  r.petra = computePetra(r.seq, options.petra);
  r.criteria = computeCriteria(r.seq, r.mot, options.criteria);
  r.standing = computeStanding(gt, r.seq, r.mot, options.standing);
  return r;
}

std::string reportJson(const EvalReport& r) {
  const auto& m = r.mot;
  Json j;
  j["mota"] = jsonNumber(m.mota);
  j["motp_m"] = jsonNumber(m.motp_m);
  j["idf1"] = jsonNumber(r.identity.idf1);
  j["idp"] = jsonNumber(r.identity.idp);
  j["idr"] = jsonNumber(r.identity.idr);
  j["id_switches"] = m.id_switches;
  j["false_positives"] = m.false_positives;
  j["misses"] = m.misses;
  j["matches"] = m.matches;
  j["fragmentations"] = m.fragmentations;
  j["mostly_tracked"] = m.mostly_tracked;
  j["partially_tracked"] = m.partially_tracked;
  j["mostly_lost"] = m.mostly_lost;
  j["idtp"] = r.identity.idtp;
  j["idfp"] = r.identity.idfp;
  j["idfn"] = r.identity.idfn;
  j["hota"] = jsonNumber(r.hota.hota_mean);
  j["deta"] = jsonNumber(r.hota.deta_mean);
  j["assa"] = jsonNumber(r.hota.assa_mean);
  j["loca"] = jsonNumber(r.hota.loca_mean);
  j["hota_alpha_0_5"] = jsonNumber(r.hota.hota_at_05);
  j["petra_mean_m"] = jsonNumber(r.petra.mean_m);
  j["petra_std_m"] = jsonNumber(r.petra.std_m);
  j["petra_penalised_samples"] = r.petra.penalised;
  j["standing_recall"] = {{"people", r.standing.people},
                           {"min", jsonNumber(r.standing.min_recall)},
                           {"mean", jsonNumber(r.standing.mean_recall)},
                           {"max_radius_m", r.options.standing.max_radius_m}};
  j["num_frames"] = r.seq.frames.size();
  j["num_gt_people"] = r.seq.person_ids.size();
  j["num_tracks"] = r.seq.track_ids.size();
  j["unmatched_tracks"] = m.unmatched_tracks;
  j["scored_span_s"] = r.seq.frames.empty() ? 0.0 : r.seq.frames.back().t_s - r.seq.frames.front().t_s;
  j["num_gt_samples"] = r.seq.num_gt_samples;
  j["num_track_samples"] = r.seq.num_track_samples;
  j["track_rows_outside_tolerance"] = r.seq.track_rows_outside_tolerance;
  j["duplicate_track_rows"] = r.seq.duplicate_track_rows;
  j["duplicate_gt_rows"] = r.seq.duplicate_gt_rows;
  j["excluded_gt_rows"] = r.seq.excluded_gt_rows;
  j["track_rows_on_excluded"] = r.seq.track_rows_on_excluded;
  j["filled_empty_frames"] = r.seq.filled_frames;
  j["skipped_gt_rows"] = r.skipped_gt_rows;
  j["skipped_track_rows"] = r.skipped_track_rows;
  const CriteriaResult& c = r.criteria;
  j["paper"] = {{"pass", c.pass},
                {"positioning_pass", c.positioning_pass},
                {"classification_pass", c.classification_pass},
                {"identification_pass", c.identification_pass},
                {"count_correct_fraction", jsonNumber(c.count_correct_fraction)},
                {"distinct_tracks", c.distinct_tracks},
                {"distinct_people", c.distinct_people}};
  Json persons = Json::array();
  for (std::size_t p = 0; p < r.seq.person_ids.size(); ++p) {
    const PersonTrackStats& ps = m.persons[p];
    const PersonCriteria& pc = c.persons[p];
    const int dom = ps.dominant_track;
    const int idt = r.identity.track_of_person[p];
    persons.push_back({{"person_id", idJson(r.seq.person_ids[p])},
                       {"frames", ps.frames_present},
                       {"matched", ps.frames_matched},
                       {"recall", jsonNumber(r.standing.recall[p])},
                       {"standing", static_cast<bool>(r.standing.standing[p])},
                       {"id_switches", ps.id_switches},
                       {"fragmentations", ps.fragmentations},
                       {"distinct_tracks", ps.distinct_tracks},
                       {"dominant_track", dom >= 0 ? idJson(r.seq.track_ids[dom]) : Json(nullptr)},
                       {"dominant_fraction", jsonNumber(pc.dominant_fraction)},
                       {"idf1_track", idt >= 0 ? idJson(r.seq.track_ids[idt]) : Json(nullptr)},
                       {"mean_error_m", jsonNumber(pc.mean_error_m)},
                       {"longest_gap_s", jsonNumber(pc.longest_gap_s)},
                       {"petra_mean_m", jsonNumber(r.petra.persons[p].mean_m)},
                       {"petra_std_m", jsonNumber(r.petra.persons[p].std_m)},
                       {"positioning_pass", pc.positioning_pass},
                       {"identification_pass", pc.identification_pass}});
  }
  j["persons"] = persons;
  // Every ID switch: "swap" when the new track was another person's, "new"
  // when it had never been matched (a track reborn or a duplicate); whether
  // the old track was still there, and how far from the person.
  Json switches = Json::array();
  for (const IdSwitch& s : m.switches) {
    switches.push_back({{"t", r.seq.frames[s.frame].t_s},
                        {"person_id", idJson(r.seq.person_ids[s.person])},
                        {"from_track", idJson(r.seq.track_ids[s.from_track])},
                        {"to_track", idJson(r.seq.track_ids[s.to_track])},
                        {"kind", s.to_was_person >= 0 ? "swap" : "new"},
                        {"to_was_person", s.to_was_person >= 0 ? idJson(r.seq.person_ids[s.to_was_person]) : Json(nullptr)},
                        {"from_present", s.from_present},
                        {"from_distance_m", s.from_present ? Json(s.from_distance_m) : Json(nullptr)}});
  }
  j["switches"] = switches;
  Json per_alpha;
  per_alpha["alpha"] = r.hota.alphas;
  per_alpha["hota"] = r.hota.hota;
  per_alpha["deta"] = r.hota.deta;
  per_alpha["assa"] = r.hota.assa;
  per_alpha["loca"] = r.hota.loca;
  j["hota_per_alpha"] = per_alpha;
  const EvalOptions& o = r.options;
  j["options"] = {{"threshold_m", o.match.threshold_m},
                  {"time_tolerance_s", o.time_tolerance_s},
                  {"hota_zero_similarity_m", o.hota.zero_similarity_m},
                  {"petra_penalty_m", o.petra.penalty_m},
                  {"criteria_max_gap_s", o.criteria.max_gap_s},
                  {"criteria_max_mean_error_m", o.criteria.max_mean_error_m},
                  {"criteria_min_count_fraction", o.criteria.min_count_fraction},
                  {"criteria_min_dominant_fraction", o.criteria.min_dominant_fraction},
                  {"exclude_sitting", o.gt_filter.exclude_sitting},
                  {"exclude_unseen", o.gt_filter.exclude_unseen},
                  {"fill_empty_frames", o.gt_filter.fill_empty_frames}};
  j["inputs"] = {{"gt", r.gt_source}, {"tracks", r.tracks_source}};
  return j.dump(2) + "\n";
}

std::string reportTable(const EvalReport& r) {
  const auto& m = r.mot;
  std::ostringstream s;
  s << "laflector-eval: " << r.seq.frames.size() << " frames, " << r.seq.person_ids.size() << " people, "
    << r.seq.track_ids.size() << " tracks (threshold " << formatFixed(r.options.match.threshold_m, 2) << " m, time tolerance "
    << formatFixed(r.options.time_tolerance_s, 3) << " s)\n";
  if (r.seq.track_rows_outside_tolerance || r.seq.duplicate_track_rows || r.skipped_gt_rows || r.skipped_track_rows ||
      r.seq.excluded_gt_rows)
    s << "  not scored: " << r.seq.track_rows_outside_tolerance << " track rows off every GT frame, "
      << r.seq.duplicate_track_rows << " duplicate track rows, " << r.skipped_gt_rows + r.skipped_track_rows
      << " NaN/inf rows, " << r.seq.excluded_gt_rows << " GT rows excluded\n";
  s << "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-8s %-8s %-8s %-7s %-7s %-7s %-5s %-5s %-6s %-6s %-4s %-4s %-4s\n", "MOTA",
                "MOTP[m]", "IDF1", "HOTA", "DetA", "AssA", "IDSW", "FRAG", "FP", "FN", "MT", "PT", "ML");
  s << line;
  std::snprintf(line, sizeof line, "%-8s %-8s %-8s %-7s %-7s %-7s %-5lld %-5lld %-6lld %-6lld %-4d %-4d %-4d\n",
                formatFixed(m.mota).c_str(), formatFixed(m.motp_m).c_str(), formatFixed(r.identity.idf1).c_str(),
                formatFixed(r.hota.hota_mean).c_str(), formatFixed(r.hota.deta_mean).c_str(), formatFixed(r.hota.assa_mean).c_str(),
                static_cast<long long>(m.id_switches), static_cast<long long>(m.fragmentations),
                static_cast<long long>(m.false_positives), static_cast<long long>(m.misses), m.mostly_tracked,
                m.partially_tracked, m.mostly_lost);
  s << line;
  s << "matches " << m.matches << " of " << m.num_gt_samples << " GT samples; IDP " << formatFixed(r.identity.idp)
    << ", IDR " << formatFixed(r.identity.idr) << "; PeTra error " << formatFixed(r.petra.mean_m) << " +- " << formatFixed(r.petra.std_m)
    << " m (" << r.petra.penalised << " samples penalised " << formatFixed(r.options.petra.penalty_m, 1) << " m)\n\n";
  std::snprintf(line, sizeof line, "%-10s %-7s %-7s %-5s %-5s %-10s %-7s %-9s %-8s %-11s %-5s %-5s\n", "person",
                "frames", "matched", "IDSW", "FRAG", "track", "dom", "err[m]", "gap[s]", "PeTra[m]", "pos", "id");
  s << line;
  for (std::size_t p = 0; p < r.seq.person_ids.size(); ++p) {
    const PersonTrackStats& ps = m.persons[p];
    const PersonCriteria& pc = r.criteria.persons[p];
    const std::string trk = ps.dominant_track >= 0 ? r.seq.track_ids[ps.dominant_track] : "-";
    const std::string petra = formatFixed(r.petra.persons[p].mean_m, 2) + "+-" + formatFixed(r.petra.persons[p].std_m, 2);
    std::snprintf(line, sizeof line, "%-10s %-7lld %-7lld %-5lld %-5lld %-10s %-7s %-9s %-8s %-11s %-5s %-5s\n",
                  r.seq.person_ids[p].c_str(), static_cast<long long>(ps.frames_present),
                  static_cast<long long>(ps.frames_matched), static_cast<long long>(ps.id_switches),
                  static_cast<long long>(ps.fragmentations), trk.c_str(), formatFixed(pc.dominant_fraction, 2).c_str(),
                  formatFixed(pc.mean_error_m).c_str(), formatFixed(pc.longest_gap_s, 2).c_str(), petra.c_str(),
                  pc.positioning_pass ? "pass" : "FAIL", pc.identification_pass ? "pass" : "FAIL");
    s << line;
  }
  if (r.standing.people > 0)
    s << "\nstanding for the whole window (every frame, within " << formatFixed(r.options.standing.max_radius_m, 2)
      << " m of their mean): " << r.standing.people << " people, recall min " << formatFixed(r.standing.min_recall)
      << " mean " << formatFixed(r.standing.mean_recall) << "\n";
  const CriteriaResult& c = r.criteria;
  s << "\npaper criteria: positioning " << (c.positioning_pass ? "pass" : "FAIL") << ", classification "
    << (c.classification_pass ? "pass" : "FAIL") << " (right count in " << formatFixed(100.0 * c.count_correct_fraction, 1)
    << "% of frames, " << c.distinct_tracks << " tracks for " << c.distinct_people << " people), identification "
    << (c.identification_pass ? "pass" : "FAIL") << " -> run " << (c.pass ? "PASS" : "FAIL") << "\n";
  return s.str();
}

}  // namespace laflector::eval
