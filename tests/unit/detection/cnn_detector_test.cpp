// The occupancy image (exact pixels), the shipped network against PyTorch's
// output, blobs and pairing on known probability maps, and model errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <opencv2/core.hpp>

#include "common/error.h"
#include "detection/cnn_detector.h"
#include "detection/detection_pipeline.h"
#include "detection/synthetic_scene.h"
#include "testing/test_util.h"

namespace laflector::detection {
namespace {

sensors::Scan scanOf(double angle_min_deg, double increment_deg, std::vector<float> ranges) {
  sensors::Scan s;
  s.sensor = "test";
  s.angle_min_rad = static_cast<float>(angle_min_deg * M_PI / 180.0);
  s.angle_increment_rad = static_cast<float>(increment_deg * M_PI / 180.0);
  s.range_min_m = 0.02f;
  s.range_max_m = 20.0f;
  s.ranges_m = std::move(ranges);
  return s;
}

std::vector<std::pair<int, int>> nonZero(const cv::Mat& img) {
  std::vector<std::pair<int, int>> out;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      if (img.at<uint8_t>(r, c)) out.emplace_back(r, c);
    }
  }
  return out;
}

TEST(OccupancyImage, CentredWindowPutsKnownPointsOnKnownPixels) {
  // 270 deg: four beams at -135, -45, 45, 135 deg hitting (+-1.01, +-1.01) m,
  // one without return and one beyond the 2.56 m half width of the image.
  const float r = static_cast<float>(1.01 * std::sqrt(2.0));
  sensors::Scan four = scanOf(-135, 90, {r, r, r, r});
  four.ranges_m.push_back(std::numeric_limits<float>::infinity());  // no return at 225 deg
  four.ranges_m.push_back(4.0f);                                     // 315 deg: (2.83, -2.83), outside
  const ImageGeometry g = imageGeometry(four, OccupancyImageOptions{});
  EXPECT_DOUBLE_EQ(g.x0_m, -2.56);
  EXPECT_DOUBLE_EQ(g.y0_m, -2.56);
  const cv::Mat img = renderOccupancy(sensors::returnPoints(four), g);
  ASSERT_EQ(img.rows, 256);
  ASSERT_EQ(img.cols, 256);
  ASSERT_EQ(img.type(), CV_8U);
  // row = floor((y + 2.56) / 0.02), col = floor((x + 2.56) / 0.02).
  const std::vector<std::pair<int, int>> expected{{77, 77}, {77, 178}, {178, 77}, {178, 178}};
  EXPECT_EQ(nonZero(img), expected);
}

TEST(OccupancyImage, ForwardSensorGetsTheForwardWindow) {
  // 86 deg ahead (as person_following_outdoor): the image starts 0.10 m
  // behind the sensor and reaches 5.02 m ahead.
  const sensors::Scan s = scanOf(-43, 43, {2.0f, 1.01f, 4.9f});
  const ImageGeometry g = imageGeometry(s, OccupancyImageOptions{});
  EXPECT_DOUBLE_EQ(g.x0_m, -0.10);
  EXPECT_DOUBLE_EQ(g.y0_m, -2.56);
  const cv::Mat img = renderOccupancy(sensors::returnPoints(s), g);
  // Beam 1 at 0 deg: x = 1.01 -> col floor(1.11 / 0.02) = 55, row 128.
  // Beam 0 at -43 deg, 2 m: x = 1.4627, y = -1.3640 -> col 78, row 59.
  // Beam 2 at +43 deg, 4.9 m: x = 3.5836, y = 3.3418 -> outside (y > 2.56).
  const std::vector<std::pair<int, int>> expected{{59, 78}, {128, 55}};
  EXPECT_EQ(nonZero(img), expected);
  OccupancyImageOptions centred;
  centred.window = ImageWindow::kCentred;
  EXPECT_DOUBLE_EQ(imageGeometry(s, centred).x0_m, -2.56);
}

TEST(OccupancyImage, DiscOfTenCentimetresHasTheLatticePointsOfRadiusFive) {
  const ImageGeometry g = imageGeometry(scanOf(-135, 1, {1.0f}), OccupancyImageOptions{});
  // Pixel (128, 128) has its centre at (0.01, 0.01) m; radius 5 px holds the
  // 81 lattice points of the Gauss circle problem N(5) (1 mm more so that
  // the points on the circle are in whatever the rounding).
  const cv::Mat disc = renderDiscs({{0.01, 0.01}}, 0.101, g);
  EXPECT_EQ(cv::countNonZero(disc), 81);
  EXPECT_EQ(disc.at<uint8_t>(128, 133), 1);
  EXPECT_EQ(disc.at<uint8_t>(128, 134), 0);
  EXPECT_EQ(disc.at<uint8_t>(124, 125), 1);  // 4^2 + 3^2 = 25
  EXPECT_EQ(disc.at<uint8_t>(124, 124), 0);  // 4^2 + 4^2 = 32
  // Cut at the border: a disc centred on pixel (0, 0) keeps one quadrant and two half axes.
  EXPECT_EQ(cv::countNonZero(renderDiscs({g.toPoint(0, 0)}, 0.101, g)), 26);
}

std::vector<float> readFloats(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  f.seekg(0, std::ios::end);
  const auto bytes = static_cast<std::size_t>(f.tellg());
  f.seekg(0);
  std::vector<float> v(bytes / 4);
  f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * 4));
  return v;
}

TEST(CnnDetector, ShippedModelReproducesPyTorchOutput) {
  CnnDetector det;  // the default model, maps/models/petra_cnn.onnx
  EXPECT_EQ(det.modelPath(), testing::sourceDir() + "/maps/models/petra_cnn.onnx");
  const std::string dir = testing::sourceDir() + "/tests/data/cnn/";
  const auto in = readFloats(dir + "reference_input_64x96.f32");
  const auto ref = readFloats(dir + "reference_output_64x96.f32");
  ASSERT_EQ(in.size(), 64u * 96u);
  ASSERT_EQ(ref.size(), 64u * 96u);
  cv::Mat img(64, 96, CV_32F, const_cast<float*>(in.data()));
  EXPECT_GT(cv::countNonZero(img), 5) << "the reference input has points";
  const cv::Mat p = det.probability(img);
  ASSERT_EQ(p.rows, 64);
  ASSERT_EQ(p.cols, 96);
  double max_diff = 0, max_p = 0;
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 96; ++c) {
      max_diff = std::max(max_diff, std::abs(static_cast<double>(p.at<float>(r, c)) - ref[r * 96 + c]));
      max_p = std::max(max_p, static_cast<double>(ref[r * 96 + c]));
    }
  }
  std::printf("ONNX (OpenCV) vs PyTorch on the reference window: max difference %.3g\n", max_diff);
  EXPECT_LT(max_diff, 1e-4);
  EXPECT_GT(max_p, 0.5) << "the reference window holds a leg";
}

cv::Mat probabilityWithDiscs(const ImageGeometry& g, const std::vector<Eigen::Vector2d>& centres, float value) {
  cv::Mat p;
  renderDiscs(centres, 0.081, g).convertTo(p, CV_32F, value);
  return p;
}

TEST(CnnDetector, BlobsPairIntoPeopleAtTheirMidpoint) {
  CnnOptions no_offset;
  no_offset.center_offset_m = 0.0;
  CnnDetector det(no_offset);
  const ImageGeometry g = imageGeometry(scanOf(-135, 1, {1.0f}), OccupancyImageOptions{});
  const cv::Mat occ = cv::Mat::zeros(256, 256, CV_8U);
  // (min_score 0.5 by default: a lone blob of 0.9 gives 0.9 * single_leg_factor.)
  // Two legs 0.30 m apart (one person) and one leg 1.5 m away (alone).
  const cv::Mat p = probabilityWithDiscs(g, {{1.01, 0.21}, {1.01, -0.09}, {-1.49, 0.51}}, 0.9f);
  const auto blobs = det.blobs(p, occ, g);
  ASSERT_EQ(blobs.size(), 3u);
  for (const auto& b : blobs) {
    EXPECT_EQ(b.area_px, 49);  // N(4)
    EXPECT_NEAR(b.score, 0.9, 1e-6);
  }
  const auto people = det.people(blobs);
  ASSERT_EQ(people.size(), 2u);
  EXPECT_NEAR(people[0].position_m.x(), 1.01, 1e-6);
  EXPECT_NEAR(people[0].position_m.y(), 0.06, 1e-6);
  EXPECT_NEAR(people[0].likelihood, 0.9, 1e-6);
  EXPECT_NEAR(people[1].position_m.x(), -1.49, 1e-6);
  EXPECT_NEAR(people[1].likelihood, 0.9 * 0.6, 1e-6);
  // The default moves each person 3 cm further along its ray.
  const auto moved = CnnDetector().people(blobs);
  ASSERT_EQ(moved.size(), 2u);
  EXPECT_NEAR(moved[1].position_m.norm(), Eigen::Vector2d(-1.49, 0.51).norm() + 0.03, 1e-6);
  EXPECT_NEAR(moved[1].position_m.normalized().dot(Eigen::Vector2d(-1.49, 0.51).normalized()), 1.0, 1e-9);
  // Below the threshold: nothing.
  EXPECT_TRUE(det.blobs(probabilityWithDiscs(g, {{1.01, 0.21}}, 0.4f), occ, g).empty());
}

TEST(CnnDetector, FindsTheLegsOfASyntheticPerson) {
  // The shipped network on a rendered scene without background: a person
  // 1.5 m ahead of a 270 deg sensor in a room.
  SyntheticScene scene = SyntheticScene::room(-2, -3, 4, 3);
  scene.addLegs({1.5, 0.4}, 0.0);
  const SyntheticLidar lidar = SyntheticLidar::make(1080, 4.712, 12.0);
  std::mt19937 rng(3);
  DetectorOptions o;
  o.detector = "cnn";
  o.use_background = false;
  DetectionPipeline p("test", site::MountHeight::kLeg, o);
  const auto d = p.process(renderScan(scene, lidar, 100'000'000, rng));
  double best = 1e9;
  for (const auto& x : d.detections) best = std::min(best, (x.position_m - Eigen::Vector2d(1.5, 0.4)).norm());
  EXPECT_LT(best, 0.15) << d.detections.size() << " detections";
}

TEST(CnnDetector, MissingOrCorruptModelIsAClearConfigError) {
  LearnedDetectorOptions o;
  o.model = testing::makeTempDir("cnn") + "/none.onnx";
  try {
    CnnDetector det({}, o);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(o.model + "': no such file"), std::string::npos) << e.what();
  }
  o.model = testing::makeTempDir("cnn") + "/garbage.onnx";
  std::ofstream(o.model) << "this is not a protobuf";
  try {
    makePersonDetector("cnn", {}, o);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(o.model + "': not an ONNX model"), std::string::npos) << e.what();
  }
  DetectorOptions d;
  d.detector = "cnn";
  d.learned = o;
  EXPECT_THROW(DetectionPipeline("x", site::MountHeight::kLeg, d), ConfigError);
}

TEST(CnnDetector, OptionsFromYaml) {
  const std::string path = testing::makeTempDir("cnn") + "/det.yaml";
  std::ofstream(path) << "detector: cnn\nuse_background: false\ncnn:\n  threshold: 0.6\n  draw_whole_scan: true\n"
                         "  image: {width_px: 320, window: forward}\n";
  const DetectorOptions o = DetectorOptions::fromYaml(path);
  EXPECT_EQ(o.detector, "cnn");
  EXPECT_DOUBLE_EQ(o.cnn.threshold, 0.6);
  EXPECT_TRUE(o.cnn.draw_whole_scan);
  EXPECT_EQ(o.cnn.image.width_px, 320);
  EXPECT_EQ(o.cnn.image.window, ImageWindow::kForward);
  std::ofstream(path) << "cnn:\n  image: {window: sideways}\n";
  EXPECT_THROW(DetectorOptions::fromYaml(path), ConfigError);
  std::ofstream(path) << "cnn:\n  treshold: 0.6\n";
  try {
    DetectorOptions::fromYaml(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("treshold"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace laflector::detection
