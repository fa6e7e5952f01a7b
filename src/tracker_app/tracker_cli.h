#pragma once
/// @file laflector-tracker's flags and job, so that its main stays a few
/// lines and tests can run the whole app in-process.

#include "tracker_app/live.h"
#include "tracker_app/offline.h"

namespace CLI {
class App;
}

namespace laflector::tracker_app {

struct TrackerAppArgs {
  OfflineOptions offline;   ///< --site, outputs, options (also used live)
  /// --input (repeatable): recordings, or folders of recordings. One
  /// recording: the job as always; several: runOfflineBatch.
  std::vector<std::string> inputs;
  LiveOptions live;         ///< --lcm-url, --duration
  bool run_live = false;    ///< --live
  bool reorder_window_given = false;  ///< --reorder-window set (live default differs)
};

/// Registers every flag of laflector-tracker on `app`.
void addTrackerFlags(CLI::App& app, TrackerAppArgs& args);

/// Runs the offline job (one recording, or several: tracker_app/offline_batch.h),
/// or the live one until --duration or SIGINT/SIGTERM
/// (which stop it cleanly: pending scans are tracked and published, the CSV
/// is closed). Throws ConfigError/InputError.
void runTrackerApp(TrackerAppArgs args);

}  // namespace laflector::tracker_app
