// laflector-map: learn the background and build the static map from a recording.
#include <CLI/CLI.hpp>
#include <iostream>

#include "maptool/map_job.h"

int main(int argc, char** argv) {
  std::string site, input, out, options;
  std::vector<std::string> topics;
  bool quiet = false, reference = false;
  double quietest = 0.0;
  std::string site_out;
  CLI::App app{"Learn every sensor's background from a recording, build the site's static map, draw the moving points"};
  app.add_option("--site", site, "site file (sensors, poses)")->required();
  app.add_option("--input", input, "recording (ROS 1/2 bag, rawlog, LCM log)")->required();
  app.add_option("--out", out, "output folder (map.gridmap.gz, map.png, map.yaml, background_<sensor>.yaml, moving_points.png)")
      ->required();
  app.add_option("--topic", topics, "read only these scan topics (a one-sensor site takes the one given)");
  app.add_option("--options", options, "detector options YAML (background, cluster, heuristic)");
  app.add_option("--quietest", quietest,
                 "learn from the quietest S seconds only (fewest returns in front of the whole recording's background)");
  app.add_flag("--reference", reference,
               "write the backgrounds as the site's empty-site reference and set the site file's reference: key");
  app.add_option("--site-out", site_out, "with --reference: write the site file here instead of over --site");
  app.add_flag("--quiet", quiet, "no progress lines");
  CLI11_PARSE(app, argc, argv);
  try {
    laflector::maptool::runMapApp(site, input, out, options, quiet, topics, quietest, reference, site_out);
  } catch (const std::exception& e) {
    std::cerr << "laflector-map: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
