// The tracker on the simulator's scenarios, scored by the eval library.
#include <cstdlib>
#include <iostream>

#include <gtest/gtest.h>

#include "scenario_score.h"

namespace laflector::tracker_app {
namespace {

void print(const std::string& name, int run, const ScenarioScore& s) {
  const auto& r = s.report;
  std::cout << name << " run " << run << ": MOTA " << r.mot.mota << " IDF1 " << r.identity.idf1 << " IDSW "
            << r.mot.id_switches << " FP " << r.mot.false_positives << " FN " << r.mot.misses << " tracks "
            << s.result.unique_tracks << " people " << r.criteria.distinct_people << " paper pos/cls/id "
            << r.criteria.positioning_pass << r.criteria.classification_pass << r.criteria.identification_pass
            << " (count ok " << r.criteria.count_correct_fraction << ")\n";
}

class PaperScenario : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

// The default tracks CSV (smoothed, occluded rows included) scored on every
// person, hidden or not, as laflector-eval does by default.
TEST_P(PaperScenario, NoPositioningClassificationOrIdentificationFailure) {
  const auto [name, run] = GetParam();
  const ScenarioScore s = scoreScenario(name, run, 0.0, "", false, /*exclude_unseen=*/false);
  print(name, run, s);
  EXPECT_TRUE(s.report.criteria.positioning_pass);
  EXPECT_TRUE(s.report.criteria.classification_pass);
  EXPECT_TRUE(s.report.criteria.identification_pass);
  EXPECT_EQ(s.report.mot.id_switches, 0);
  if (name == "behind") {
    // Hidden 1.2-1.5 s behind the shelf: rows all along (occluded, the
    // smoothed path), no gap beyond the first confirmation (0.27-0.33 s).
    EXPECT_GT(s.result.occluded_rows, 5);
    ASSERT_EQ(s.report.criteria.persons.size(), 1u);
    EXPECT_LE(s.report.criteria.persons[0].longest_gap_s, 0.4);  // 1.0-1.6 s before
    EXPECT_GE(s.report.mot.mota, 0.98);
  }
}

INSTANTIATE_TEST_SUITE_P(Runs, PaperScenario,
                         ::testing::Combine(::testing::Values("single", "two", "crossing", "behind"),
                                            ::testing::Range(1, 6)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace laflector::tracker_app

namespace laflector::tracker_app {
namespace {

TEST(OtherScenarios, Print) {
  const char* which = std::getenv("SCEN");
  if (!which) GTEST_SKIP();
  const char* model = std::getenv("MODEL");
  for (int run = 1; run <= 5; ++run) {
    const ScenarioScore s = scoreScenario(which, run, 0.0, model ? model : "");
    print(which, run, s);
    std::cout << "  wall " << s.result.wall_s << " s, scans " << s.result.scans << "\n";
  }
}

}  // namespace
}  // namespace laflector::tracker_app
