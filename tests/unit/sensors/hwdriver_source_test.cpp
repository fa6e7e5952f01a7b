#include "sensors/hwdriver_source.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/error.h"
#include "sensors/mrpt_scan_convert.h"
#include "sensors/sim_hokuyo_device.h"
#include "testing/test_util.h"

namespace laflector::sensors {
namespace {

mrpt::obs::CObservation2DRangeScan makeObs(bool right_to_left) {
  mrpt::obs::CObservation2DRangeScan o;
  o.aperture = static_cast<float>(M_PI * 0.75);
  o.rightToLeft = right_to_left;
  o.maxRange = 8.0f;
  o.resizeScan(5);
  const float r[5] = {1.0f, 2.5f, 0.001f, 7.25f, 3.0f};
  for (int i = 0; i < 5; ++i) {
    o.setScanRange(i, r[i]);
    o.setScanRangeValidity(i, i != 2);
  }
  o.setScanHasIntensity(true);
  for (int i = 0; i < 5; ++i) o.setScanIntensity(i, 100 * i);
  o.timestamp = mrpt::Clock::fromDouble(1'700'000'000.25);
  return o;
}

TEST(HwDriverConvertTest, FollowsMrptsBeamModelExactly) {
  for (bool rtl : {true, false}) {
    const auto obs = makeObs(rtl);
    const Scan s = fromMrpt(obs, "lidar_h");
    ASSERT_EQ(s.size(), 5u);
    EXPECT_EQ(s.sensor, "lidar_h");
    for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(s.angle(i), obs.getScanAngle(i), 1e-6) << "rtl " << rtl << " i " << i;
    EXPECT_EQ(s.angle_increment_rad > 0, rtl);
    EXPECT_NEAR(std::abs(s.fovRad()), obs.aperture, 1e-6);
    EXPECT_EQ(s.ranges_m[0], 1.0f);
    EXPECT_EQ(s.ranges_m[3], 7.25f);
    EXPECT_TRUE(std::isinf(s.ranges_m[2]));  // invalid in MRPT -> no return
    EXPECT_EQ(s.beamClass(2), BeamClass::kNoReturn);
    EXPECT_EQ(s.range_max_m, 8.0f);
    EXPECT_EQ(s.intensities[4], 400.0f);
    EXPECT_NEAR(static_cast<double>(s.stamp_ns), 1'700'000'000.25e9, 1000.0);
    EXPECT_EQ(checkScan(s), "");
  }
}

TEST(HwDriverConfigTest, EveryShippedIniSectionLoads) {
  const std::map<std::string, std::map<std::string, std::string>> expected = {
      {"rplidar.ini", {{"RPLIDAR", "CRoboPeakLidar"}}},
      {"hokuyo_eth.ini", {{"HOKUYO_ETH", "CHokuyoURG"}}},
      {"hokuyo_usb.ini", {{"HOKUYO_USB", "CHokuyoURG"}}},
      {"sick_lms100.ini",
       {{"LMS100", "CLMS100Eth"}, {"TIM561", "CSICKTim561Eth"}, {"LMS2XX_SERIAL", "CSickLaserSerial"},
        {"LMS2XX_USB", "CSickLaserUSB"}}},
      {"sim.ini", {{"SIM", "CHokuyoURG"}}},
  };
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::sourceDir() + "/maps/drivers")) {
    const std::string name = entry.path().filename().string();
    ASSERT_EQ(expected.count(name), 1u) << "untested driver file " << name;
    ++files;
    for (const auto& [section, cls] : expected.at(name)) {
      EXPECT_EQ(driverClassOf(entry.path().string(), section), cls) << name;
      EXPECT_EQ(checkDriverConfig(entry.path().string(), section), cls) << name << " [" << section << "]";
    }
  }
  EXPECT_EQ(files, 5);
}

TEST(HwDriverConfigTest, BadConfigurationsNameFileSectionAndKey) {
  const std::string dir = testing::makeTempDir("hwcfg");
  const std::string ini = dir + "/bad.ini";
  std::ofstream(ini) << "[NODRIVER]\nIP_DIR = 1.2.3.4\n[UNKNOWN]\ndriver = CFooLaser\n[BOTH]\ndriver = CHokuyoURG\n"
                        "IP_DIR = 127.0.0.1\nCOM_port_LIN = /dev/ttyACM0\n";
  auto message = [&](const std::string& section) {
    try {
      checkDriverConfig(ini, section);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("NODRIVER").find("missing key 'driver'"), std::string::npos);
  EXPECT_NE(message("NOSUCH").find("[NOSUCH]"), std::string::npos);
  EXPECT_NE(message("UNKNOWN").find("CFooLaser"), std::string::npos);
  const std::string both = message("BOTH");
  EXPECT_NE(both.find("bad.ini [BOTH]"), std::string::npos) << both;
  EXPECT_NE(both.find("rejects its configuration"), std::string::npos) << both;
  EXPECT_THROW(checkDriverConfig(dir + "/missing.ini", "X"), ConfigError);
}

TEST(HwDriverSourceTest, NoDeviceIsAnInputError) {
  HwDriverOptions o;
  o.section = "S";
  o.sensor = "x";
  o.ini_text = "[S]\ndriver = CHokuyoURG\nIP_DIR = 127.0.0.1\nPORT_DIR = 1\n";  // nothing listens on port 1
  EXPECT_THROW(HwDriverSource src(o), InputError);
}

// The real MRPT CHokuyoURG driver parses the simulated device's SCIP 2.0 bytes:
// every scan equals the frame the device served, beam for beam.
TEST(HwDriverSourceTest, RealHokuyoDriverReadsTheSimulatedDeviceExactly) {
  SimHokuyoOptions so;
  so.port = 0;
  so.rate_hz = 40.0;
  SimHokuyoDevice device(so);
  HwDriverOptions o;
  o.section = "SIM";
  o.sensor = "sim_a";
  o.ini_text = "[SIM]\ndriver = CHokuyoURG\nIP_DIR = 127.0.0.1\nPORT_DIR = " + std::to_string(device.port()) + "\n";
  HwDriverSource src(o);
  EXPECT_EQ(src.driverClass(), "CHokuyoURG");
  const float aperture = static_cast<float>(1081 * 2 * M_PI / 1440);
  int64_t frame = -1;
  for (int k = 0; k < 12; ++k) {
    Scan s;
    ASSERT_TRUE(src.next(s)) << "scan " << k;
    EXPECT_EQ(s.sensor, "sim_a");
    EXPECT_EQ(s.seq, k);
    ASSERT_EQ(s.size(), 1081u);
    EXPECT_FLOAT_EQ(s.angle_min_rad, -0.5f * aperture);
    EXPECT_FLOAT_EQ(s.angle_increment_rad, aperture / 1080.0f);
    EXPECT_EQ(s.range_max_m, 10.0f);
    // The frame it equals beam for beam: the next one, unless the driver
    // dropped a frame that arrived too slowly (MRPT's timeouts on a loaded machine).
    bool found = false;
    for (int64_t f = frame + 1; f <= frame + 4 && !found; ++f) {
      const std::vector<int> mm = device.room().rangesMm(f);
      int mismatches = 0;
      for (std::size_t i = 0; i < mm.size(); ++i) {
        const float e = mm[i] > 0 ? static_cast<float>(mm[i]) * 0.001f : std::numeric_limits<float>::infinity();
        mismatches += !(s.ranges_m[i] == e);
      }
      if (mismatches == 0) {
        found = true;
        frame = f;
      }
    }
    EXPECT_TRUE(found) << "scan " << k << " is none of the frames after " << frame;
  }
  EXPECT_LE(frame, 14);
  // The device counts a scan once its send() returns, which may be after the
  // driver has already parsed it: give the device's thread a moment.
  for (int i = 0; i < 200 && device.scansServed() < 12; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_GE(device.scansServed(), 12);
  EXPECT_EQ(device.connections(), 1);
}

TEST(SimHokuyoDeviceTest, ScipEncodingAndChecksum) {
  EXPECT_EQ(scipSum("00"), 'P');
  EXPECT_EQ(scipSum("99"), 'b');
  EXPECT_EQ(scipEncode(4300, 3), std::string({static_cast<char>(0x30 + 1), static_cast<char>(0x30 + 3),
                                              static_cast<char>(0x30 + 12)}));  // 4300 = 1*4096 + 3*64 + 12
  EXPECT_EQ(scipEncode(0, 4), "0000");
}

}  // namespace
}  // namespace laflector::sensors
