// Detection without a background model (a sensor on a moving platform): every
// valid return reaches the clusters and the detector, whichever detector.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "common/error.h"
#include "detection/detection_pipeline.h"
#include "detection/synthetic_scene.h"
#include "testing/test_util.h"

namespace laflector::detection {
namespace {

/// Records what the pipeline hands to a detector.
class RecordingDetector : public PersonDetector {
 public:
  std::string name() const override { return "recording"; }
  std::vector<Detection> detect(const std::vector<Cluster>& clusters, const DetectorContext& ctx) override {
    clusters_seen = clusters.size();
    kept = ctx.kept_beams ? *ctx.kept_beams : std::vector<uint8_t>{};
    had_scan = ctx.scan != nullptr;
    return {};
  }
  std::size_t clusters_seen = 0;
  std::vector<uint8_t> kept;
  bool had_scan = false;
};

struct Room {
  SyntheticScene room = SyntheticScene::room(-1, -4, 8, 4);
  SyntheticLidar lidar = SyntheticLidar::make(360, 3.14159265, 12.0);
  std::mt19937 rng{11};
  int64_t t_ns = 0;
  sensors::Scan next(const SyntheticScene& s) { return renderScan(s, lidar, t_ns += 100'000'000, rng); }
};

TEST(NoBackground, DetectorSeesEveryValidReturn) {
  Room r;
  DetectorOptions o;
  o.use_background = false;
  DetectionPipeline p("platform", site::MountHeight::kLeg, o);
  auto rec = std::make_unique<RecordingDetector>();
  RecordingDetector* seen = rec.get();
  p.setPersonDetector(std::move(rec));
  EXPECT_EQ(p.personDetector().name(), "recording");
  SyntheticScene scene = r.room;
  scene.addLegs({3.0, 1.0});
  sensors::Scan scan = r.next(scene);
  scan.ranges_m[10] = std::numeric_limits<float>::quiet_NaN();  // a no-return beam is never kept
  p.process(scan);
  ASSERT_TRUE(seen->had_scan);
  ASSERT_EQ(seen->kept.size(), scan.size());
  std::size_t returns = 0, kept = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    returns += scan.isReturn(i);
    kept += seen->kept[i];
    EXPECT_EQ(seen->kept[i] != 0, scan.isReturn(i)) << "beam " << i;
  }
  EXPECT_GT(returns, 300u);
  EXPECT_EQ(kept, returns);
  EXPECT_EQ(seen->clusters_seen, p.clusters().size());
  EXPECT_GE(p.clusters().size(), 3u);  // walls and the two legs
}

TEST(NoBackground, WithBackgroundOnlyForegroundIsKept) {
  Room r;
  DetectionPipeline p("static", site::MountHeight::kLeg);
  for (int k = 0; k < 100; ++k) p.process(r.next(r.room));
  auto rec = std::make_unique<RecordingDetector>();
  RecordingDetector* seen = rec.get();
  p.setPersonDetector(std::move(rec));
  SyntheticScene scene = r.room;
  scene.addLegs({3.0, 1.0});
  p.process(r.next(scene));
  std::size_t kept = 0;
  for (uint8_t k : seen->kept) kept += k;
  EXPECT_EQ(kept, p.movingBeams().size());
  EXPECT_GT(kept, 4u);
  EXPECT_LT(kept, 40u);  // only the legs, not the walls
}

TEST(NoBackground, LearnedOptionsFromYaml) {
  const std::string dir = testing::makeTempDir();
  std::ofstream(dir + "/ok.yaml") << "use_background: false\nmodel: my_model.yml\nmin_score: 0.7\n";
  std::ofstream(dir + "/abs.yaml") << "model: /abs/model.yml\n";
  std::ofstream(dir + "/bad_score.yaml") << "min_score: 1.5\n";
  const auto o = DetectorOptions::fromYaml(dir + "/ok.yaml");
  EXPECT_FALSE(o.use_background);
  EXPECT_EQ(o.learned.model, dir + "/my_model.yml");  // relative to the YAML's folder
  EXPECT_DOUBLE_EQ(o.learned.min_score, 0.7);
  EXPECT_EQ(DetectorOptions::fromYaml(dir + "/abs.yaml").learned.model, "/abs/model.yml");
  try {
    DetectorOptions::fromYaml(dir + "/bad_score.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("min_score"), std::string::npos) << e.what();
  }
}

TEST(NoBackground, UnknownDetectorNameListsTheKnownOnes) {
  try {
    makePersonDetector("svm", {}, {});
    FAIL();
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'svm'"), std::string::npos) << m;
    for (const auto& n : personDetectorNames()) EXPECT_NE(m.find(n), std::string::npos) << m;
  }
  DetectorOptions o;
  o.detector = "svm";
  EXPECT_THROW(DetectionPipeline("x", site::MountHeight::kLeg, o), ConfigError);
}

}  // namespace
}  // namespace laflector::detection
