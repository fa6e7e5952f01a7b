// Kept apart from map_job.cpp: it is the only user of sensors::openRecording,
// so tests that call runMapJob() on in-memory sources do not need the readers.
#include <iostream>

#include "common/error.h"
#include "maptool/map_job.h"

namespace laflector::maptool {

void runMapApp(const std::string& site_path, const std::string& input, const std::string& out_dir,
               const std::string& options_path, bool quiet, const std::vector<std::string>& topics,
               double quietest_s, bool reference, const std::string& site_out) {
  const site::Site site = site::loadSite(site_path);
  MapJobOptions o;
  o.out_dir = out_dir;
  o.quiet = quiet;
  o.topics = topics;
  o.quietest_s = quietest_s;
  o.reference = reference;
  o.site_out = site_out;
  if (!options_path.empty()) o.detector = detection::DetectorOptions::fromYaml(options_path);
  sensors::SourceOptions so;
  so.quiet = quiet;
  so.topics = topics;
  const MapJobResult r = runMapJob(site, [&] { return sensors::openRecording(input, so); }, o);
  for (const auto& s : r.sensors) {
    std::cout << s.name << ": " << s.scans << " scans, " << s.beams << " beams, background learnt on "
              << static_cast<int>(100 * s.learnt_fraction + 0.5) << "% of beams, " << s.moving_points
              << " moving points, " << s.detections << " detections" << (s.in_map ? "" : " (no pose: not in the map)")
              << "\n";
  }
  if (r.quietest_foreground >= 0)
    std::cout << "learnt from the quietest " << quietest_s << " s: " << (r.learnt_from_ns - r.first_stamp_ns) * 1e-9
              << " to " << (r.learnt_to_ns - r.first_stamp_ns) * 1e-9 << " s after the start (" << r.quietest_foreground
              << " returns in front of the background)\n";
  if (!r.site_written.empty())
    std::cout << r.site_written << ": reference: set (the tracker and the view use it by default)\n";
  if (r.scans_skipped) std::cout << r.scans_skipped << " scans of topics not in the site skipped\n";
  std::cout << "map: " << r.map.sizeX() << " x " << r.map.sizeY() << " cells of " << r.map.resolution() << " m\n";
  for (const auto& f : r.written) std::cout << "wrote " << f << "\n";
}

}  // namespace laflector::maptool
