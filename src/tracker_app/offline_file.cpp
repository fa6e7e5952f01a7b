// Separate from offline.cpp so that code running the pipeline on in-memory
// sources does not need the recording readers.
#include "tracker_app/offline.h"

#include "common/error.h"

namespace laflector::tracker_app {

OfflineResult runOfflineFile(const OfflineOptions& o) {
  if (o.site_path.empty()) throw ConfigError("--site is required");
  if (o.input.empty()) throw ConfigError("--input is required");
  if (o.tracks_csv.empty()) throw ConfigError("--tracks-csv is required");
  const site::Site site = site::loadSite(o.site_path);
  sensors::SourceOptions so;
  so.clock = o.header_clock ? sensors::Clock::kHeaderStamp : sensors::Clock::kRecordTime;
  so.topics = o.topics;
  so.quiet = o.quiet;
  if (!site.platform) {
    if (!o.platform_poses_csv.empty())
      throw ConfigError("--platform-poses-csv: " + o.site_path + " declares no platform (site key 'platform:')");
    return runOffline(site, [&] { return sensors::openRecording(o.input, so); }, o);
  }
  sensors::OdometryReadOptions oo;
  oo.topic = site.platform->odometry;
  oo.odom_frame = site.platform->odom_frame;
  oo.base_frame = site.platform->base_frame;
  oo.clock = so.clock;
  oo.quiet = o.quiet;
  const sensors::OdometryLog odometry = sensors::readOdometry(o.input, oo);
  return runOffline(site, [&] { return sensors::openRecording(o.input, so); }, o, &odometry);
}

}  // namespace laflector::tracker_app
