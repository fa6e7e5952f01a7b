// Scoring in the platform frame: labels as ground truth, track rows moved by
// the platform pose at their time.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/platform_frame.h"

namespace laflector::eval {
namespace {

TEST(PlatformFrame, LabelsBecomeGroundTruthOnTheirScanStamps) {
  const auto gt = labelsAsGroundTruth({{1400160223374193937LL, "2", {1.18, 0.21}}});
  ASSERT_EQ(gt.size(), 1u);
  EXPECT_NEAR(gt[0].t_s, 1400160223.374193937, 1e-6);
  EXPECT_EQ(gt[0].person_id, "2");
  EXPECT_DOUBLE_EQ(gt[0].p.x_m, 1.18);
}

TEST(PlatformFrame, TrackRowsAreMovedIntoThePlatformFrameAtTheirTime) {
  // The platform at (1, 2) facing +y at t = 0, at (1, 3) facing -x at t = 1 (poses given out of order).
  const double pi = 3.14159265358979323846;
  std::vector<PoseSample> poses = {{1.0, {1.0, 3.0}, pi}, {0.0, {1.0, 2.0}, 0.5 * pi}};
  std::vector<TrackSample> tracks(4);
  tracks[0] = {0.0, "a", {1.0, 4.0}, 1.0, 0.0};  // 2 m ahead of it, moving +x (its right)
  tracks[1] = {1.0, "a", {0.0, 3.0}, 0.0, 0.0};  // 1 m ahead of it
  tracks[2] = {0.5, "a", {1.0, 2.5}, 0.0, 0.0};  // where it is halfway (yaw 135 deg): 0
  tracks[3] = {3.0, "b", {0.0, 0.0}, 0.0, 0.0};  // no pose within 0.05 s: dropped
  SkipCounter skips;
  const auto out = tracksInPlatformFrame(tracks, poses, skips, 0.6);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[0].p.x_m, 2.0, 1e-9);
  EXPECT_NEAR(out[0].p.y_m, 0.0, 1e-9);
  EXPECT_NEAR(out[0].vx_mps, 0.0, 1e-9);
  EXPECT_NEAR(out[0].vy_mps, -1.0, 1e-9);
  EXPECT_NEAR(out[1].p.x_m, 1.0, 1e-9);
  EXPECT_NEAR(out[1].p.y_m, 0.0, 1e-9);
  EXPECT_NEAR(out[2].p.x_m, 0.0, 1e-9);
  EXPECT_NEAR(out[2].p.y_m, 0.0, 1e-9);
  EXPECT_EQ(skips.total(), 1);
  // Two poses further apart than twice the gap are not interpolated between.
  SkipCounter skips2;
  EXPECT_EQ(tracksInPlatformFrame({tracks[2]}, poses, skips2, 0.05).size(), 0u);
  EXPECT_EQ(skips2.total(), 1);
}

}  // namespace
}  // namespace laflector::eval
