// Detection mode: partial labels (region radius), a time window (held-apart
// part) and the PeTra error, on a hand-worked case.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/detection_eval.h"

namespace laflector::eval {
namespace {

// Frame 1 s: label (0,0); detections (0.1,0) TP, (0.7,0) FP inside 1 m, (3,0) outside.
// Frame 2 s: label (1,1); no detection (PeTra penalty 5.6 m).
// Frame 3 s: label (0,0); detection (0,0.3) TP.
std::vector<DetectionSample> dets() {
  return {{1.0, "s", {0.1, 0.0}, 0.9}, {1.0, "s", {0.7, 0.0}, 0.9}, {1.0, "s", {3.0, 0.0}, 0.9}, {3.0, "s", {0.0, 0.3}, 0.9}};
}
std::vector<LabelSample> labels() {
  return {{1'000'000'000, "p", {0.0, 0.0}}, {2'000'000'000, "p", {1.0, 1.0}}, {3'000'000'000, "p", {0.0, 0.0}}};
}

TEST(DetectionRegionTest, DetectionsOutsideTheLabelledRegionAreNotScored) {
  DetectionEvalOptions o;
  const auto all = evaluateDetections(dets(), labels(), o);
  EXPECT_EQ(all.false_positives, 2);
  EXPECT_EQ(all.detections_outside_region, 0);
  o.region_radius_m = 1.0;
  const auto r = evaluateDetections(dets(), labels(), o);
  EXPECT_EQ(r.true_positives, 2);
  EXPECT_EQ(r.false_positives, 1);
  EXPECT_EQ(r.misses, 1);
  EXPECT_EQ(r.detections, 3);
  EXPECT_EQ(r.detections_outside_region, 1);
  EXPECT_NEAR(r.precision, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.recall, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.mean_error_m, 0.2, 1e-12);
  // PeTra: errors 0.1, 5.6 (no detection), 0.3; the region does not apply.
  EXPECT_NEAR(r.petra_mean_m, 2.0, 1e-12);
  EXPECT_NEAR(r.petra_std_m, std::sqrt((1.9 * 1.9 + 3.6 * 3.6 + 1.7 * 1.7) / 3.0), 1e-12);
  EXPECT_EQ(r.petra_penalised, 1);
}

TEST(DetectionRegionTest, OnlyLabelFramesInTheWindowAreScored) {
  DetectionEvalOptions o;
  o.from_stamp_ns = 2'000'000'000;
  const auto r = evaluateDetections(dets(), labels(), o);
  EXPECT_EQ(r.frames, 2);
  EXPECT_EQ(r.frames_outside_window, 1);
  EXPECT_EQ(r.true_positives, 1);
  EXPECT_EQ(r.false_positives, 0);
  EXPECT_EQ(r.misses, 1);
  EXPECT_EQ(r.scans_not_scored, 0);  // the 1 s scan keeps its own (unscored) frame
  EXPECT_NEAR(r.petra_mean_m, (5.6 + 0.3) / 2.0, 1e-12);
  o.from_stamp_ns = std::numeric_limits<int64_t>::min();
  o.to_stamp_ns = 2'000'000'000;
  const auto t = evaluateDetections(dets(), labels(), o);
  EXPECT_EQ(t.frames, 1);
  EXPECT_EQ(t.true_positives, 1);
  EXPECT_EQ(t.false_positives, 2);
}

}  // namespace
}  // namespace laflector::eval
