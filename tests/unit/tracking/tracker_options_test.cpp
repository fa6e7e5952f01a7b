#include "tracking/tracker_options.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "common/error.h"
#include "testing/test_util.h"

namespace laflector::tracking {
namespace {

TEST(TrackerOptionsTest, YamlRoundTrip) {
  TrackerOptions o;
  o.motion.model = MotionModel::kParticle;
  o.motion.accel_psd_m2ps3 = 0.7;
  o.lifecycle.confirm_hits = 6;
  o.lifecycle.max_unseen_occluded_s = 5.5;
  o.lifecycle.beside_distance_m = 0.45;
  o.lifecycle.beside_confirm_likelihood = 0.7;
  o.lifecycle.max_shown_occluded_s = 2.5;
  o.association.pass_distance_m = 0.55;
  o.association.pass_min_relative_speed_mps = 0.4;
  o.smoothing.lag_s = 4.5;
  o.smoothing.swap_repair = false;
  o.smoothing.swap_min_evidence = 7.5;
  o.smoothing.swap_accel_psd_m2ps3 = 0.2;
  const TrackerOptions back = parseTrackerOptions(YAML::Load(trackerOptionsToYaml(o)), "t.yaml");
  EXPECT_EQ(back.motion.model, MotionModel::kParticle);
  EXPECT_DOUBLE_EQ(back.motion.accel_psd_m2ps3, 0.7);
  EXPECT_EQ(back.lifecycle.confirm_hits, 6);
  EXPECT_DOUBLE_EQ(back.lifecycle.max_unseen_occluded_s, 5.5);
  EXPECT_DOUBLE_EQ(back.lifecycle.beside_distance_m, 0.45);
  EXPECT_DOUBLE_EQ(back.lifecycle.beside_confirm_likelihood, 0.7);
  EXPECT_DOUBLE_EQ(back.lifecycle.max_shown_occluded_s, 2.5);
  EXPECT_DOUBLE_EQ(back.association.pass_distance_m, 0.55);
  EXPECT_DOUBLE_EQ(back.association.pass_min_relative_speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(back.smoothing.lag_s, 4.5);
  EXPECT_FALSE(back.smoothing.swap_repair);
  EXPECT_DOUBLE_EQ(back.smoothing.swap_min_evidence, 7.5);
  EXPECT_DOUBLE_EQ(back.smoothing.swap_accel_psd_m2ps3, 0.2);
  EXPECT_EQ(trackerOptionsToYaml(back), trackerOptionsToYaml(o));
}

TEST(TrackerOptionsTest, UnknownKeyAndBadValueAreNamed) {
  try {
    parseTrackerOptions(YAML::Load("lifecycle:\n  confirm_hitz: 3\n"), "opts.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("confirm_hitz"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("opts.yaml"), std::string::npos);
  }
  EXPECT_THROW(parseTrackerOptions(YAML::Load("motion:\n  model: magic\n"), "o.yaml"), ConfigError);
  EXPECT_THROW(parseTrackerOptions(YAML::Load("association:\n  gate_chi2: -1\n"), "o.yaml"), ConfigError);
  EXPECT_THROW(parseTrackerOptions(YAML::Load("association:\n  gate_chi2: abc\n"), "o.yaml"), ConfigError);
}

TEST(TrackerOptionsTest, ShippedOptionsLoad) {
  const std::string path = testing::sourceDir() + "/maps/tracker_default.yaml";
  ASSERT_TRUE(std::filesystem::exists(path));
  const TrackerOptions o = loadTrackerOptions(path);
  EXPECT_EQ(o.motion.model, MotionModel::kKalman);
  EXPECT_GE(o.lifecycle.confirm_hits, 1);
  // The shipped file spells out the built-in defaults.
  EXPECT_EQ(trackerOptionsToYaml(o), trackerOptionsToYaml(TrackerOptions{}));
  EXPECT_THROW(parseTrackerOptions(YAML::Load("smoothing:\n  lag_s: 0\n"), "o.yaml"), ConfigError);
  EXPECT_THROW(parseTrackerOptions(YAML::Load("smoothing:\n  swap_window_s: -1\n"), "o.yaml"), ConfigError);
  EXPECT_THROW(parseTrackerOptions(YAML::Load("smoothing:\n  swap_min_evidence: -1\n"), "o.yaml"), ConfigError);
}

}  // namespace
}  // namespace laflector::tracking
