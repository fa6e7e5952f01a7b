// The occupancy-image network on the held-out halves of the labelled real
// recordings (never seen in training): PeTra figures on
// person_following_outdoor (moving platform, no background) and
// precision/recall on the two-laser leg labels, beside the heuristic's.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cnn_data/labelled_data.h"
#include "cnn_data/training_export.h"
#include "detection/cnn_detector.h"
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
  // Every 8th of the 3090 labelled test scans keeps the test short; the
  // docs/detection.md figures use every scan (0.086 +- 0.080 m, 99.9 %).
  const HeldOutFigures cnn = evaluateHeldOut(rec, scans, optionsFor("cnn", false), 8);
  const HeldOutFigures heur = evaluateHeldOut(rec, scans, optionsFor("heuristic", false), 8);
  report("person_following test half, cnn", cnn);
  report("person_following test half, heuristic", heur);
  RecordProperty("cnn_petra_mean_m", std::to_string(cnn.petra_mean_m));
  RecordProperty("cnn_detected_fraction", std::to_string(cnn.detected_fraction));
  EXPECT_EQ(cnn.scans, 387);
  EXPECT_LE(cnn.petra_mean_m, 0.10);  // the target
  EXPECT_GE(cnn.detected_fraction, 0.95);
  EXPECT_GE(cnn.recall, 0.98);
}

TEST(CnnReal, TwoLaserTestPartPrecisionRecall) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/two_lasers_walkers.bag");
  const LabelledRecording rec = twoLasersWalkers(testing::dataDir());
  const auto scans = readScans(rec.recording);
  // Every 2nd of the 456 labelled test scans (docs/detection.md, every scan: P 0.323, R 0.808).
  const HeldOutFigures cnn = evaluateHeldOut(rec, scans, optionsFor("cnn", false), 2);
  const HeldOutFigures heur = evaluateHeldOut(rec, scans, optionsFor("heuristic", false), 2);
  report("two_lasers test part, cnn, no background", cnn);
  report("two_lasers test part, heuristic, no background", heur);
  RecordProperty("cnn_recall", std::to_string(cnn.recall));
  RecordProperty("cnn_precision", std::to_string(cnn.precision));
  EXPECT_EQ(cnn.scans, 228);
  EXPECT_GE(cnn.recall, 0.75);
  EXPECT_GE(cnn.precision, 0.28);  // the labels cover only part of the people in view
}

TEST(CnnReal, ExportWritesTheDetectorsOwnImagesAndTheSplit) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/person_following_outdoor.bag.zip");
  LAFLECTOR_REQUIRE_DATA(two, "ros1/two_lasers_walkers.bag");
  ExportOptions o;
  o.data_dir = testing::dataDir();
  o.out_dir = testing::makeTempDir("cnn_export");
  o.sim_scenarios = {"single"};
  o.sim_runs = 1;
  o.quiet = true;
  const ExportSummary sum = exportTrainingData(o);
  // 6179 labelled scans of the followed person (3 without a cluster near the
  // label), the 1097 two-laser labelled scans, 250 simulated scans (single, run 1).
  EXPECT_EQ(sum.images, sum.train + sum.test);
  EXPECT_EQ(sum.skipped_no_legs, 3);
  EXPECT_EQ(sum.test, 3088 + 456);
  EXPECT_EQ(sum.images, 6176 + 1097 + 250);
  EXPECT_EQ(static_cast<int64_t>(std::filesystem::file_size(o.out_dir + "/inputs.bits")), sum.images * 256 * 256 / 8);
  EXPECT_EQ(static_cast<int64_t>(std::filesystem::file_size(o.out_dir + "/targets.bits")), sum.images * 256 * 256 / 8);
  // Image 0 is the first labelled two-laser scan: exactly what the detector draws.
  const LabelledRecording rec = twoLasersWalkers(testing::dataDir());
  const auto scans = readScans(rec.recording);
  const sensors::Scan* first = nullptr;
  for (const auto& s : scans) {
    if (rec.labelsOf(s)) {
      first = &s;
      break;
    }
  }
  ASSERT_NE(first, nullptr);
  detection::DetectorContext ctx;
  ctx.scan = first;
  detection::ImageGeometry g;
  const cv::Mat img = detection::cnnInputImage({}, ctx, detection::CnnOptions{}, g);
  std::ifstream f(o.out_dir + "/inputs.bits", std::ios::binary);
  std::vector<unsigned char> bits(256 * 256 / 8);
  f.read(reinterpret_cast<char*>(bits.data()), static_cast<std::streamsize>(bits.size()));
  int differ = 0, set = 0;
  for (int k = 0; k < 256 * 256; ++k) {
    const bool b = bits[k / 8] & (0x80 >> (k % 8));
    differ += b != (img.at<uint8_t>(k / 256, k % 256) != 0);
    set += b;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(set, 100);
  std::ifstream index(o.out_dir + "/index.csv");
  std::string header, row0;
  std::getline(index, header);
  std::getline(index, row0);
  EXPECT_EQ(header, "i,source,sensor,stamp_ns,split,legs,window");
  EXPECT_EQ(row0.rfind("0,two_lasers_walkers," + first->sensor + "," + std::to_string(first->header_stamp_ns) + ",train,", 0), 0u)
      << row0;
}

}  // namespace
}  // namespace laflector::cnn_data
