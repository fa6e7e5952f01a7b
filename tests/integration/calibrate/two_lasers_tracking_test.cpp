// Tracking the real two-laser bag with the calibrated site: a walker seen by
// both lasers is one track, not two (as it is with a wrong extrinsic).

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "calibration/calibrate_job.h"
#include "two_lasers_site.h"
#include "site/site.h"
#include "testing/test_util.h"
#include "tracker_app/offline.h"

namespace laflector {
namespace {

TEST(CalibrateRealBag, TrackingWithTheCalibratedSiteGivesOneTrackPerWalker) {
  LAFLECTOR_REQUIRE_DATA(bag, "ros1/two_lasers_walkers.bag");
  const std::string dir = testing::makeTempDir("calibrate_two_lasers_track");
  const calibration::CalibrateJobOptions c = testing::twoLasersCalibration(dir, bag);
  std::ostringstream log;
  calibration::runCalibrateJob(c, log);

  // The same site with the back laser's extrinsic wrong by 180 degrees.
  site::Site wrong = site::loadSite(c.out_path);
  wrong.sensors[1].pose = geometry::Pose2(wrong.sensors[1].pose->x, wrong.sensors[1].pose->y,
                                          wrong.sensors[1].pose->yaw + geometry::kPi);
  site::saveSite(wrong, dir + "/wrong.yaml");

  auto track = [&](const std::string& site_path) {
    tracker_app::OfflineOptions o;
    o.site_path = site_path;
    o.tracks_csv = site_path + ".tracks.csv";
    o.input = bag;
    o.progress = false;
    o.quiet = true;
    return tracker_app::runOfflineFile(o);
  };
  const auto good = track(c.out_path);
  const auto bad = track(dir + "/wrong.yaml");
  std::printf("calibrated: %lld unique tracks, at most %lld at once; wrong extrinsic: %lld unique, %lld at once\n",
              static_cast<long long>(good.unique_tracks), static_cast<long long>(good.max_concurrent),
              static_cast<long long>(bad.unique_tracks), static_cast<long long>(bad.max_concurrent));
  // 2-3 walkers in the bag.
  EXPECT_LE(good.max_concurrent, 3);
  EXPECT_LT(good.max_concurrent, bad.max_concurrent);
  EXPECT_LT(good.unique_tracks, bad.unique_tracks);
  // Issue 5: no confirmed track on static structure for more than 1 s
  // (a static-sensor recording: the robot is parked). 0.08 s today.
  std::printf("calibrated: longest stay on static structure %.2f s\n", good.max_on_static_s);
  EXPECT_LT(good.max_on_static_s, 1.0);
}

}  // namespace
}  // namespace laflector
