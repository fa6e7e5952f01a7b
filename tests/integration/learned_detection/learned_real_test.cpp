// The learned detectors on the held-apart real data, through the apps as the
// docs/detection.md "Learned detection" table is made: laflector-detect, then laflector-eval --held-apart test.
#include <gtest/gtest.h>

#include <cstdio>

#include <nlohmann/json.hpp>

#include "testing/test_util.h"

namespace laflector {
namespace {

struct Figures {
  double precision = 0, recall = 0, petra_mean_m = 0, petra_std_m = 0;
};

std::string bin(const std::string& app) { return testing::binDir() + "/laflector-" + app; }

std::string detectCsv(const std::string& dir, const std::string& recording, const std::string& detector, bool background) {
  const std::string csv = dir + "/" + detector + (background ? "_bg" : "_nobg") + ".csv";
  const auto r = testing::runCommand(bin("detect") + " --quiet --input " + recording + " --detector " + detector +
                                         (background ? "" : " --no-background") + " --detections-csv " + csv,
                                     240);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return csv;
}

Figures evalCsv(const std::string& csv, const std::string& labels, const std::string& extra) {
  const std::string json = csv + ".json";
  const auto r = testing::runCommand(bin("eval") + " --quiet --detections " + csv + " --labels " + labels +
                                     " --held-apart test --json " + json + " " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(testing::readFile(json));
  return {j["precision"].get<double>(), j["recall"].get<double>(), j["petra_mean_m"].get<double>(),
          j["petra_std_m"].get<double>()};
}

TEST(LearnedReal, TreesOnTheHeldApartLegLabels) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/two_lasers_walkers.bag");
  LAFLECTOR_REQUIRE_DATA(front, "labels/two_lasers_walkers_front_legs.csv");
  LAFLECTOR_REQUIRE_DATA(back, "labels/two_lasers_walkers_back_legs.csv");
  const std::string dir = testing::makeTempDir();
  struct Want {
    bool background;
    std::string side, labels;
    double min_precision, min_recall;
  };
  // Levels reached by the shipped model (docs/detection.md table), less a small margin.
  const std::vector<Want> wants = {{true, "front", front, 0.96, 0.97},
                                   {true, "back", back, 0.96, 0.97},
                                   {false, "front", front, 0.93, 0.97},
                                   {false, "back", back, 0.90, 0.97}};
  std::string csv_bg = detectCsv(dir, bag, "trees", true), csv_nobg = detectCsv(dir, bag, "trees", false);
  for (const Want& w : wants) {
    const Figures f = evalCsv(w.background ? csv_bg : csv_nobg, w.labels,
                              "--sensor " + w.side + "_laser_link --region-radius-m 1.0 --merge-legs-within-m 0.6");
    std::printf("trees %s %s: precision %.3f recall %.3f\n", w.side.c_str(), w.background ? "background" : "no background",
                f.precision, f.recall);
    EXPECT_GE(f.precision, w.min_precision) << w.side << " background " << w.background;
    EXPECT_GE(f.recall, w.min_recall) << w.side << " background " << w.background;
  }
}

TEST(LearnedReal, TreesPetraOnPersonFollowingOutdoor) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/person_following_outdoor.bag.zip");
  LAFLECTOR_REQUIRE_DATA(gt, "labels/person_following_outdoor_gt.csv");
  const std::string dir = testing::makeTempDir();
  const Figures f = evalCsv(detectCsv(dir, bag, "trees", false), gt, "");
  std::printf("trees outdoor (test half, no background): PeTra %.3f +- %.3f m, detected %.4f, precision %.3f\n",
              f.petra_mean_m, f.petra_std_m, f.recall, f.precision);
  // The target: mean error <= 0.10 m with a detection in >= 95 % of labelled scans.
  EXPECT_LE(f.petra_mean_m, 0.10);
  EXPECT_GE(f.recall, 0.99);
  EXPECT_GE(f.precision, 0.40);  // only the followed person is labelled: the rest are unscored others and objects
}

}  // namespace
}  // namespace laflector
