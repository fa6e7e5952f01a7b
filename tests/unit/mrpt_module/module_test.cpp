// liblaflector_mrpt.so (src/mrpt_module): the apps start without MRPT's
// maps, observations and ICP and without OpenCV's image codecs, load the
// module when they need it, and say which file is missing when it is not
// there. (ctest runs every case in a process of its own: the module is
// loaded at most once per process.)
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "mapping/static_map.h"
#include "mrpt_module/client.h"
#include "testing/test_util.h"

namespace laflector {
namespace {

TEST(MrptModule, AppsDoNotLinkMrptMapsOrTheImageCodecs) {
  for (const char* app : {"laflector-tracker", "laflector-sim"}) {
    const auto r = testing::runCommand("ldd " + testing::binDir() + "/" + app);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* heavy : {"libmrpt-maps", "libmrpt-obs", "libmrpt-slam", "libmrpt-opengl", "libmrpt-img",
                              "libopencv_imgcodecs", "libopencv_videoio", "libgdal"})
      EXPECT_EQ(r.output.find(heavy), std::string::npos) << app << " loads " << heavy << " at start";
    int libraries = 0;
    for (char c : r.output) libraries += c == '\n';
    EXPECT_LT(libraries, 100) << app << ": " << r.output;  // 60 for the tracker; 309 with MRPT's maps
  }
}

TEST(MrptModule, AMissingModuleIsAnErrorNamingIt) {
  setenv("LAFLECTOR_MRPT_MODULE", "/nonexistent/liblaflector_mrpt.so", 1);
  try {
    mrpt_module::api();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/liblaflector_mrpt.so"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(mrpt_module::loaded());
  // A map file still says what went wrong.
  EXPECT_THROW(mapping::StaticMap::blank(0, 1, 0, 1).saveGridmap(testing::makeTempDir("mrpt_module") + "/m.gridmap.gz"),
               Error);
}

TEST(MrptModule, LoadedOnFirstUseForGridmapsAndPictures) {
  EXPECT_FALSE(mrpt_module::loaded());
  const std::string dir = testing::makeTempDir("mrpt_module");
  mapping::StaticMap m = mapping::StaticMap::blank(-1.0, 2.0, -0.5, 1.5);
  m.setCell(3, 4, mapping::CellState::kOccupied);
  m.setCell(10, 7, mapping::CellState::kFree);
  m.saveGridmap(dir + "/m.gridmap.gz");
  EXPECT_TRUE(mrpt_module::loaded());
  const mapping::StaticMap back = mapping::StaticMap::loadGridmap(dir + "/m.gridmap.gz");
  ASSERT_EQ(back.sizeX(), m.sizeX());
  ASSERT_EQ(back.sizeY(), m.sizeY());
  for (int cy = 0; cy < m.sizeY(); ++cy)
    for (int cx = 0; cx < m.sizeX(); ++cx) ASSERT_EQ(back.cell(cx, cy), m.cell(cx, cy)) << cx << " " << cy;
  cv::Mat img(5, 7, CV_8UC1, cv::Scalar(205));
  img.at<uint8_t>(2, 3) = 0;
  ASSERT_TRUE(mrpt_module::writeImage(dir + "/p.png", img));
  const cv::Mat read = mrpt_module::readImage(dir + "/p.png", cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(read.rows, 5);
  ASSERT_EQ(read.cols, 7);
  EXPECT_EQ(cv::countNonZero(read != img), 0);
}

}  // namespace
}  // namespace laflector
