#pragma once
/// @file laflector-tracker on several recordings at once (several --input,
/// or a folder of recordings): one output of each kind per recording, the
/// recordings tracked in parallel (each exactly as alone: same bytes), one
/// progress bar, a summary table.

#include <iosfwd>
#include <string>
#include <vector>

#include "tracker_app/offline.h"

namespace laflector::tracker_app {

/// The recordings named by --input values: a recording (file or ROS 2 bag
/// folder) is itself; another folder stands for the recordings directly in
/// it (files and ROS 2 bag folders whose format sensors::detectFormat
/// knows), in name order. Throws InputError for a path that does not exist
/// or a folder without recordings.
std::vector<std::string> expandInputs(const std::vector<std::string>& inputs);

/// The name of each recording in output file names: its path relative to
/// the folder all recordings share, '/' as '_', without the recording's
/// extension (.bag, .lcmlog, .rawlog, .rawlog.gz, .db3, .zip) unless that
/// makes two names one: {a/scans.lcmlog, b/scans.lcmlog} -> {a_scans,
/// b_scans}; {d/x.bag, d/y.bag} -> {x, y}; {d/scans.bag, d/scans.lcmlog} ->
/// {scans.bag, scans.lcmlog}. Throws ConfigError when two recordings still
/// get the same name (one recording given twice).
std::vector<std::string> recordingNames(const std::vector<std::string>& recordings);

/// Output `path` for the recording called `name`: OUT.ext -> OUT_name.ext
/// (runs/tracks.csv, recording a -> runs/tracks_a.csv); empty stays empty.
std::string outputFor(const std::string& path, const std::string& name);

struct BatchRow {
  std::string input;
  std::string name;
  bool ok = false;
  std::string error;       ///< why it failed (ok false)
  OfflineResult result;    ///< when ok
};

/// Tracks every recording with the options `o` (its input ignored; every
/// output named in `o` becomes one per recording, outputFor), up to
/// `o.threads` recordings at once (0: the machine's cores), each on one
/// thread. Prints the table to `table`. A recording that fails does not stop
/// the others.
std::vector<BatchRow> runOfflineBatch(const OfflineOptions& o, const std::vector<std::string>& recordings,
                                      std::ostream& table);

}  // namespace laflector::tracker_app
