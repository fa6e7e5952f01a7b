#pragma once
/// @file One call that scores tracks against ground truth with every metric,
/// and the report's text table and JSON summary.

#include <string>
#include <vector>

#include "eval/clear_mot.h"
#include "eval/criteria.h"
#include "eval/hota.h"
#include "eval/identity.h"
#include "eval/petra.h"
#include "eval/sequence.h"
#include "eval/standing.h"
#include "eval/types.h"

namespace laflector::eval {

struct EvalOptions {
  MatchOptions match;              ///< threshold_m = 0.5 (CLEAR MOT, IDF1, criteria)
  double time_tolerance_s = 0.05;  ///< track row -> nearest GT frame within this [s]
  HotaOptions hota;                ///< zero_similarity_m = 1.0
  PetraOptions petra;              ///< penalty_m = 5.6
  CriteriaOptions criteria;
  StandingOptions standing;        ///< max_radius_m = 0.5 (eval/standing.h)
  GtFilter gt_filter;              ///< by default every GT row is scored
};

struct EvalReport {
  EvalOptions options;
  Sequence seq;
  ClearMotResult mot;
  IdentityResult identity;
  HotaResult hota;
  PetraResult petra;
  CriteriaResult criteria;
  StandingResult standing;         ///< per-person recall, standing people, standing_recall
  std::string gt_source;
  std::string tracks_source;
  int64_t skipped_gt_rows = 0;     ///< NaN/inf rows of the inputs (counted, not scored)
  int64_t skipped_track_rows = 0;
};

EvalReport evaluate(const std::vector<GtSample>& gt, const std::vector<TrackSample>& tracks,
                    const EvalOptions& options);

/// The JSON summary (NaN values are written as null). Top-level keys
/// include mota, motp_m, idf1, id_switches, false_positives, misses, matches,
/// standing_recall {people, min, mean}; each of `persons` has its `recall`
/// and `standing` (eval/standing.h).
std::string reportJson(const EvalReport& report);
/// The plain-text table printed by laflector-eval.
std::string reportTable(const EvalReport& report);

}  // namespace laflector::eval
