#pragma once
/// @file Real pedestrian trajectories as a simulator scene
/// (laflector-sim --trajectories FILE).
///
/// Inputs:
///  - ETH/UCY obsmat: whitespace rows `frame id x z y vx vz vy` [m]; x and y
///    are the ground plane. Samples are annotated every 0.4 s; the file's
///    frame step (frames per sample) is the most common frame difference
///    between consecutive samples of one person, so t = frame * 0.4 / step.
///    `<name>_groups.txt` beside `<name>_obsmat.txt` (one line of ids per
///    group walking together) is read when present.
///  - CSV: a header naming exactly the columns t, person_id, x, y (any order;
///    t in seconds, positions in metres, integer ids).
/// Between samples a person follows the cubic Hermite curve of
/// sim::finishPath (exact at the samples, C1 between); a person exists from
/// their first to their last sample.
///
/// Bad input: a non-numeric field, an unknown/missing/duplicated CSV column,
/// a non-integer frame or id, or a file without any usable trajectory is an
/// InputError naming the file (and line); a truncated row, a NaN/inf value,
/// a repeated (id, time) sample and a person with a single sample are counted
/// skips (TrajectorySet::skips).

#include <cstdint>
#include <string>
#include <vector>

#include "common/skip_counter.h"
#include "sim/person.h"
#include "sim/scenario.h"

namespace laflector::sim {

struct TrajectoryPerson {
  int64_t id = 0;
  int64_t group = 0;                ///< 0: walks alone
  std::vector<PathSample> samples;  ///< file time [s], sorted, finished (finishPath)
  double tFirst() const { return samples.front().t_s; }
  double tLast() const { return samples.back().t_s; }
};

struct TrajectorySet {
  std::string source;           ///< the file read
  std::string format;           ///< "obsmat" or "csv"
  double frame_step = 0.0;      ///< obsmat: frames per 0.4 s sample (0 for CSV)
  double seconds_per_frame = 0.0;  ///< obsmat: 0.4 / frame_step (0 for CSV)
  std::string groups_source;    ///< groups file read ("" when none)
  int64_t groups = 0;           ///< groups with at least two known people
  std::vector<TrajectoryPerson> people;  ///< sorted by id; each has >= 2 samples
  SkipCounter skips;
  int64_t rows = 0;             ///< data rows read (usable or skipped)
  double tMin() const;
  double tMax() const;
};

/// Parses obsmat text; `where` names it in errors. `sample_period_s` is the
/// annotation interval (0.4 s for ETH/UCY).
TrajectorySet parseObsmat(const std::string& text, const std::string& where, double sample_period_s = 0.4);
/// Parses the plain CSV `t,person_id,x,y`.
TrajectorySet parseTrajectoryCsv(const std::string& text, const std::string& where);
/// Reads a file: CSV when its first non-empty line has a letter, else obsmat;
/// an obsmat file also reads `<stem>_groups.txt` when it exists
/// (stem = the name without `_obsmat.txt`, or without the extension).
TrajectorySet readTrajectories(const std::string& path);
/// Applies a groups text (one group of whitespace-separated ids per line;
/// ids not in the set are ignored; '#' starts a comment). Group ids are line
/// numbers among the groups with at least two known people, from 1.
void applyGroups(TrajectorySet& set, const std::string& text, const std::string& where);

/// The frame difference seen most often between consecutive samples of one
/// person (ties: the smaller); 0 when no person has two samples.
double mostCommonFrameStep(const std::vector<std::pair<int64_t, double>>& id_frame_rows);

struct TimeWindow {
  double start_s = 0.0;     ///< file time [s]
  double duration_s = 0.0;  ///< [s]
  double mean_people = 0.0; ///< mean number of people present over the window
  int64_t people = 0;       ///< people present at some time in the window
};

/// Mean number of people present over [start, start + duration) (each person
/// counts for the part of [first, last] inside it, divided by the duration).
double meanPeoplePresent(const TrajectorySet& set, double start_s, double duration_s);
/// The window of `duration_s` (the whole span when shorter) with the highest
/// mean number of people present; ties go to the earliest. Exact: the mean is
/// piecewise linear in the start, so only starts where a window edge meets a
/// person's first or last sample are tried.
TimeWindow densestWindow(const TrajectorySet& set, double duration_s = 60.0);
/// The window [start, start + duration) as given, with its counts. Throws
/// ConfigError when duration <= 0, a value is not finite, or nobody is
/// present in it (naming the file's span).
TimeWindow checkedWindow(const TrajectorySet& set, double start_s, double duration_s);

/// Parses "START,DUR" (seconds of the file); throws ConfigError.
TimeWindow parseWindow(const std::string& text);

struct TrajectorySceneOptions {
  bool has_window = false;  ///< false: densestWindow(set, 60 s)
  double window_start_s = 0.0;
  double window_duration_s = 60.0;
  int sensors = 4;           ///< 1..8: corners first, then the middles of the walls
  uint64_t seed = 0;         ///< bodies, gait phases and range noise
  double wall_margin_m = 1.5;  ///< walls this far outside the extent of the window's trajectories
};

/// The scene of a window: a rectangular room, N LiDARs placed like the
/// crowd scenario's (sim::perimeterSensors), every person present in the
/// window with a random body (seeded by seed and id) on their recorded path.
/// Scenario time 0 is the window's start. Deterministic for (set, options).
/// `chosen` receives the window used.
Scenario makeTrajectoryScenario(const TrajectorySet& set, const TrajectorySceneOptions& options,
                                TimeWindow* chosen = nullptr);

}  // namespace laflector::sim
