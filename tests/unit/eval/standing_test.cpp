// Per-person recall and "standing for the whole window" (eval/standing.h).
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "eval/evaluate.h"

namespace laflector::eval {
namespace {

TEST(StandingRecall, StandingPeopleAreInEveryFrameWithinTheRadiusAndTheirRecallIsScored) {
  std::vector<GtSample> gt;
  std::vector<TrackSample> tracks;
  for (int f = 0; f < 10; ++f) {
    const double t = 0.1 * f;
    // A stands (sways 0.1 m); tracked in 9 of 10 frames, and unseen (not scored) in frame 5.
    GtSample a{t, "A", {1.0 + 0.1 * std::sin(f), 1.0}};
    a.seen = f != 5;
    gt.push_back(a);
    if (f != 2) tracks.push_back({t, "1", {a.p.x_m, 1.05}});
    // B walks 0.3 m per frame (2.7 m in all); tracked throughout.
    gt.push_back({t, "B", {0.3 * f, 4.0}});
    tracks.push_back({t, "2", {0.3 * f, 4.0}});
    // C stands but is absent from frame 7 on; D drifts 0.12 m per frame (0.54 m from the mean at the ends).
    if (f < 7) gt.push_back({t, "C", {5.0, 5.0}});
    gt.push_back({t, "D", {8.0 + 0.12 * f, 8.0}});
  }
  EvalOptions o;
  o.gt_filter.exclude_unseen = true;
  const EvalReport r = evaluate(gt, tracks, o);
  ASSERT_EQ(r.seq.person_ids, (std::vector<std::string>{"A", "B", "C", "D"}));
  EXPECT_EQ(r.standing.standing, (std::vector<bool>{true, false, false, false}));
  EXPECT_DOUBLE_EQ(r.standing.recall[0], 8.0 / 9.0);  // 9 scored frames (frame 5 unseen), missed in frame 2
  EXPECT_DOUBLE_EQ(r.standing.recall[1], 1.0);
  EXPECT_DOUBLE_EQ(r.standing.recall[2], 0.0);
  EXPECT_EQ(r.standing.people, 1);
  EXPECT_DOUBLE_EQ(r.standing.min_recall, 8.0 / 9.0);
  EXPECT_DOUBLE_EQ(r.standing.mean_recall, 8.0 / 9.0);
  // A radius of 0.6 m takes in D (never tracked): min 0, mean 4/9.
  o.standing.max_radius_m = 0.6;
  const EvalReport r6 = evaluate(gt, tracks, o);
  EXPECT_EQ(r6.standing.people, 2);
  EXPECT_DOUBLE_EQ(r6.standing.min_recall, 0.0);
  EXPECT_DOUBLE_EQ(r6.standing.mean_recall, 4.0 / 9.0);

  const auto j = nlohmann::json::parse(reportJson(r));
  EXPECT_EQ(j.at("standing_recall").at("people").get<int>(), 1);
  EXPECT_DOUBLE_EQ(j.at("standing_recall").at("min").get<double>(), 8.0 / 9.0);
  EXPECT_DOUBLE_EQ(j.at("standing_recall").at("max_radius_m").get<double>(), 0.5);
  EXPECT_TRUE(j.at("persons").at(0).at("standing").get<bool>());
  EXPECT_DOUBLE_EQ(j.at("persons").at(1).at("recall").get<double>(), 1.0);
  EXPECT_NE(reportTable(r).find("1 people, recall min 0.889 mean 0.889"), std::string::npos) << reportTable(r);
}

TEST(StandingRecall, NobodyStandingGivesNullFigures) {
  std::vector<GtSample> gt = {{0.0, "1", {0, 0}}, {0.1, "1", {1.2, 0}}, {0.1, "2", {3, 3}}};
  const EvalReport r = evaluate(gt, {}, EvalOptions{});
  EXPECT_EQ(r.standing.people, 0);  // 1 moves 1.2 m, 2 misses the first frame
  const auto j = nlohmann::json::parse(reportJson(r));
  EXPECT_TRUE(j.at("standing_recall").at("min").is_null());
  EXPECT_TRUE(j.at("standing_recall").at("mean").is_null());
  EXPECT_EQ(reportTable(r).find("standing for the whole window"), std::string::npos);
}

}  // namespace
}  // namespace laflector::eval
