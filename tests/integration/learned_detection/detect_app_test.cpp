// laflector-detect as a user runs it: the CSV format and its exact rows on a
// small synthetic recording, and clear errors on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "detection/synthetic_scene.h"
#include "sensors/ros1_bag_writer.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

/// Two scans of a room with one person (legs at (3, 0.5)) and one of the
/// empty room, noise-free, on topic /front/scan.
std::string smallBag(const std::string& dir) {
  detection::SyntheticScene room = detection::SyntheticScene::room(-1, -3, 6, 3);
  detection::SyntheticLidar lidar = detection::SyntheticLidar::make(181, 3.14159265358979, 10.0);
  lidar.noise_sigma_m = 0.0;
  std::mt19937 rng(1);
  const std::string path = dir + "/small.bag";
  sensors::Ros1BagWriter w(path);
  detection::SyntheticScene person = room;
  person.addLegs({3.0, 0.5}, 0.0);
  const int64_t t0 = 1'700'000'000'000'000'000LL;
  w.write("/front/scan", renderScan(person, lidar, t0 + 100'000'000, rng), "front");
  w.write("/front/scan", renderScan(person, lidar, t0 + 200'000'000, rng), "front");
  w.write("/front/scan", renderScan(room, lidar, t0 + 300'000'000, rng), "front");
  w.close();
  return path;
}

std::string detect(const std::string& args) {
  return testing::binDir() + "/laflector-detect " + args;
}

TEST(DetectApp, CsvFormatAndExactRows) {
  const std::string dir = testing::makeTempDir();
  const std::string bag = smallBag(dir);
  // One person in each of the first two scans (legs' midpoint, moved back by
  // the leg centre offset); none in the empty room. Without a background the
  // heuristic also takes the wall piece seen between the two legs' shadows
  // (6 m away, leg-wide) for a lone leg; the trees' jump features reject it.
  const std::map<std::string, std::string> expected = {
      {"heuristic",
       "t,sensor,x,y,score\n"
       "1700000000.100000,front_scan,2.9764,0.4987,1.0000\n"
       "1700000000.100000,front_scan,6.0296,1.0091,0.6000\n"
       "1700000000.200000,front_scan,2.9764,0.4987,1.0000\n"
       "1700000000.200000,front_scan,6.0296,1.0091,0.6000\n"},
      {"trees",
       "t,sensor,x,y,score\n"
       "1700000000.100000,front_scan,2.9961,0.5020,0.8030\n"
       "1700000000.200000,front_scan,2.9961,0.5020,0.8030\n"}};
  for (const auto& [detector, want] : expected) {
    const std::string csv = dir + "/" + detector + ".csv";
    const auto r = testing::runCommand(detect("--input " + bag + " --detector " + detector +
                                              " --no-background --detections-csv " + csv));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("3 scans"), std::string::npos) << r.output;
    EXPECT_EQ(testing::readFile(csv), want) << detector;
  }
}

TEST(TrainApp, TrainsATreesModelThatDetectTakes) {
  // Simulated data only (the real recordings are docs/detection.md's command): the
  // listing counts what was used, and the model file works in laflector-detect.
  const std::string dir = testing::makeTempDir();
  const auto r = testing::runCommand(testing::binDir() + "/laflector-train --detector trees --no-real --sim crossing --out " +
                                     dir + "/m.yml.gz --listing " + dir + "/m.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string listing = testing::readFile(dir + "/m.txt");
  EXPECT_NE(listing.find("sim:crossing/1, 327, 859\n"), std::string::npos) << listing;
  EXPECT_NE(listing.find("# total 1186 samples (327 positive, 859 negative)"), std::string::npos) << listing;
  const std::string bag = smallBag(dir);
  const auto d = testing::runCommand(detect("--input " + bag + " --detector trees --model " + dir +
                                            "/m.yml.gz --no-background --detections-csv " + dir + "/d.csv"));
  ASSERT_EQ(d.exit_code, 0) << d.output;
  std::istringstream in(testing::readFile(dir + "/d.csv"));
  std::string line;
  std::getline(in, line);
  int near_person = 0, rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::istringstream f(line);
    std::string t, sensor, x, y;
    std::getline(f, t, ','), std::getline(f, sensor, ','), std::getline(f, x, ','), std::getline(f, y, ',');
    near_person += std::hypot(std::stod(x) - 3.0, std::stod(y) - 0.5) < 0.1;
  }
  EXPECT_EQ(near_person, 2) << testing::readFile(dir + "/d.csv");
  EXPECT_LE(rows, 3);
}

TEST(DetectApp, BadInputIsOneClearLine) {
  const std::string dir = testing::makeTempDir();
  const std::string bag = smallBag(dir);
  const std::string out = " --detections-csv " + dir + "/out.csv";
  auto run = [&](const std::string& args) { return testing::runCommand(detect("--input " + bag + " " + args + out)); };
  const auto unknown = run("--detector svm");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("laflector-detect: unknown person detector 'svm' (known: heuristic, trees"),
            std::string::npos)
      << unknown.output;
  const auto missing = run("--detector trees --model " + dir + "/nope.yml.gz");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find(dir + "/nope.yml.gz' not found"), std::string::npos) << missing.output;
  std::ofstream(dir + "/corrupt.yml") << "%YAML:1.0\nopencv_ml_rtrees: [broken\n";
  const auto corrupt = run("--detector trees --model " + dir + "/corrupt.yml");
  EXPECT_EQ(corrupt.exit_code, 1);
  EXPECT_NE(corrupt.output.find("corrupt.yml"), std::string::npos) << corrupt.output;
  const auto no_input = testing::runCommand(detect("--input " + dir + "/none.bag" + out));
  EXPECT_EQ(no_input.exit_code, 1);
  EXPECT_NE(no_input.output.find("none.bag"), std::string::npos) << no_input.output;
  const auto train = testing::runCommand(testing::binDir() + "/laflector-train --detector svm");
  EXPECT_EQ(train.exit_code, 1);
  EXPECT_NE(train.output.find("laflector-train: unknown --detector 'svm'"), std::string::npos) << train.output;
}

}  // namespace
}  // namespace laflector
