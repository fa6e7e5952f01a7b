// The occupancy-image network on the held-out halves of the labelled real
// recordings (never seen in training): PeTra figures on
// person_following_outdoor (moving platform, no background) and
// precision/recall on the two-laser leg labels, beside the heuristic's.
#include <gtest/gtest.h>

#include <cstdio>

#include "cnn_data/labelled_data.h"
#include "testing/test_util.h"

namespace laflector::cnn_data {
namespace {

detection::DetectorOptions optionsFor(const std::string& detector, bool background) {
  detection::DetectorOptions o;
  o.detector = detector;
  o.use_background = background;
  return o;
}

void report(const std::string& what, const HeldOutFigures& f) {
  std::printf("%-44s scans %5lld  P %.3f R %.3f F1 %.3f  PeTra %.3f +- %.3f m  detected %.1f %%  any %.1f %%  %.2f ms/scan\n",
              what.c_str(), static_cast<long long>(f.scans), f.precision, f.recall, f.f1, f.petra_mean_m, f.petra_std_m,
              100 * f.detected_fraction, 100 * f.any_detection_fraction, f.ms_per_scan);
}

TEST(CnnReal, PersonFollowingTestHalfPetraError) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/person_following_outdoor.bag.zip");
  const LabelledRecording rec = personFollowingOutdoor(testing::dataDir());
  const auto scans = readScans(rec.recording);
  // Every 4th of the 3088 test scans keeps the test short; the README
  // figures use every scan (test_stride 1).
  const HeldOutFigures cnn = evaluateHeldOut(rec, scans, optionsFor("cnn", false), 4);
  const HeldOutFigures heur = evaluateHeldOut(rec, scans, optionsFor("heuristic", false), 4);
  report("person_following test half, cnn", cnn);
  report("person_following test half, heuristic", heur);
  RecordProperty("cnn_petra_mean_m", std::to_string(cnn.petra_mean_m));
  RecordProperty("cnn_detected_fraction", std::to_string(cnn.detected_fraction));
  EXPECT_EQ(cnn.scans, 772);
  EXPECT_LE(cnn.petra_mean_m, 0.10);
  EXPECT_GE(cnn.detected_fraction, 0.95);
}

TEST(CnnReal, TwoLaserTestPartPrecisionRecall) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/two_lasers_walkers.bag");
  const LabelledRecording rec = twoLasersWalkers(testing::dataDir());
  const auto scans = readScans(rec.recording);
  const HeldOutFigures cnn = evaluateHeldOut(rec, scans, optionsFor("cnn", false));
  const HeldOutFigures heur = evaluateHeldOut(rec, scans, optionsFor("heuristic", false));
  report("two_lasers test part, cnn, no background", cnn);
  report("two_lasers test part, heuristic, no background", heur);
  RecordProperty("cnn_recall", std::to_string(cnn.recall));
  RecordProperty("cnn_precision", std::to_string(cnn.precision));
  EXPECT_GT(cnn.scans, 300);
  EXPECT_GE(cnn.recall, 0.80);
  EXPECT_GE(cnn.precision, 0.30);  // the labels cover only part of the legs in view
}

}  // namespace
}  // namespace laflector::cnn_data
