#pragma once
/// @file laflector-site's job:
///   laflector-site up SITE.yaml [--recording FILE] [--lcm-url URL] ...   run and keep up a whole site
///   laflector-site plan SITE.yaml [...]                                 print the commands `up` would run
///   laflector-site exec-node SITE.yaml SENSOR [--lcm-url URL]           become that sensor's laflector-node
///                                                                       (the systemd unit laflector-node@SENSOR)

namespace laflector::site_runner {

/// Parses argv and runs; returns the exit code (errors are printed on one line).
int runSiteApp(int argc, char** argv);

}  // namespace laflector::site_runner
