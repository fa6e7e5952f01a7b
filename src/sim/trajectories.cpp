#include "sim/trajectories.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "common/error.h"
#include "sim/rng.h"

namespace laflector::sim {
namespace {

using Eigen::Vector2d;

std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open the trajectory file");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

/// Parses a whole field as a double ("nan"/"inf" parse, as non-finite);
/// false when it is not a number.
bool parseNumber(const std::string& field, double& v) {
  const std::string f = trim(field);
  if (f.empty()) return false;
  errno = 0;
  char* end = nullptr;
  v = std::strtod(f.c_str(), &end);
  return end == f.c_str() + f.size();
}

/// Sorts one person's raw samples by time, drops repeated times (counted) and
/// builds the set (people with a single sample are counted skips).
void finishSet(TrajectorySet& set, std::map<int64_t, std::vector<PathSample>>& raw) {
  for (auto& [id, samples] : raw) {
    std::stable_sort(samples.begin(), samples.end(),
                     [](const PathSample& a, const PathSample& b) { return a.t_s < b.t_s; });
    std::vector<PathSample> kept;
    for (const auto& s : samples) {
      if (!kept.empty() && s.t_s <= kept.back().t_s + 1e-9) {
        set.skips.skip("repeated sample", "person " + std::to_string(id) + " at t " + std::to_string(s.t_s));
        continue;
      }
      kept.push_back(s);
    }
    if (kept.size() < 2) {
      set.skips.skip("person with a single sample", "person " + std::to_string(id));
      continue;
    }
    finishPath(kept);
    set.people.push_back({id, 0, std::move(kept)});
  }
  if (set.people.empty())
    throw InputError(set.source + ": no usable trajectory (" + std::to_string(set.rows) + " rows; skipped: " +
                     set.skips.summary() + ")");
}

int64_t integerField(double v, const std::string& what, const std::string& where) {
  if (std::abs(v - std::round(v)) > 1e-6 || std::abs(v) > 1e15)
    throw InputError(where + ": " + what + " must be an integer, not " + std::to_string(v));
  return static_cast<int64_t>(std::llround(v));
}

}  // namespace

double TrajectorySet::tMin() const {
  double t = std::numeric_limits<double>::infinity();
  for (const auto& p : people) t = std::min(t, p.tFirst());
  return t;
}

double TrajectorySet::tMax() const {
  double t = -std::numeric_limits<double>::infinity();
  for (const auto& p : people) t = std::max(t, p.tLast());
  return t;
}

double mostCommonFrameStep(const std::vector<std::pair<int64_t, double>>& rows) {
  std::map<int64_t, std::vector<double>> frames;
  for (const auto& [id, f] : rows) frames[id].push_back(f);
  std::map<double, int64_t> diffs;
  for (auto& [id, f] : frames) {
    std::sort(f.begin(), f.end());
    for (std::size_t i = 1; i < f.size(); ++i)
      if (f[i] > f[i - 1]) diffs[f[i] - f[i - 1]]++;
  }
  double best = 0.0;
  int64_t n = 0;
  for (const auto& [d, c] : diffs)  // ascending: ties keep the smaller step
    if (c > n) {
      best = d;
      n = c;
    }
  return best;
}

TrajectorySet parseObsmat(const std::string& text, const std::string& where, double sample_period_s) {
  TrajectorySet set;
  set.source = where;
  set.format = "obsmat";
  set.skips = SkipCounter(where);
  struct Row {
    int64_t id;
    double frame;
    Vector2d p;
  };
  std::vector<Row> rows;
  std::istringstream in(text);
  std::string line;
  int64_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    ++set.rows;
    const std::string at = where + ":" + std::to_string(line_no);
    std::istringstream fields(t);
    std::vector<double> v;
    for (std::string f; fields >> f;) {
      double x = 0;
      if (!parseNumber(f, x)) throw InputError(at + ": '" + f + "' is not a number (obsmat rows: frame id x z y vx vz vy)");
      v.push_back(x);
    }
    if (v.size() > 8) throw InputError(at + ": " + std::to_string(v.size()) + " columns, expected 8 (frame id x z y vx vz vy)");
    if (v.size() < 8) {
      set.skips.skip("truncated row", at + ": " + std::to_string(v.size()) + " of 8 columns");
      continue;
    }
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) || !std::isfinite(v[4])) {
      set.skips.skip("non-finite value", at);
      continue;
    }
    const int64_t frame = integerField(v[0], "the frame", at);
    rows.push_back({integerField(v[1], "the person id", at), static_cast<double>(frame), {v[2], v[4]}});
  }
  std::vector<std::pair<int64_t, double>> id_frames;
  for (const auto& r : rows) id_frames.emplace_back(r.id, r.frame);
  set.frame_step = mostCommonFrameStep(id_frames);
  if (set.frame_step <= 0)
    throw InputError(where + ": no person has two samples, so the frame step (frames per " +
                     std::to_string(sample_period_s) + " s) cannot be found");
  set.seconds_per_frame = sample_period_s / set.frame_step;
  std::map<int64_t, std::vector<PathSample>> raw;
  for (const auto& r : rows) {
    PathSample s;
    s.t_s = r.frame * set.seconds_per_frame;
    s.p = r.p;
    raw[r.id].push_back(s);
  }
  finishSet(set, raw);
  return set;
}

TrajectorySet parseTrajectoryCsv(const std::string& text, const std::string& where) {
  TrajectorySet set;
  set.source = where;
  set.format = "csv";
  set.skips = SkipCounter(where);
  std::istringstream in(text);
  std::string line;
  int64_t line_no = 0;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::istringstream s(l + ",");
    for (std::string x; std::getline(s, x, ',');) f.push_back(trim(x));
    return f;
  };
  // Header.
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++line_no;
    if (!trim(line).empty()) header = split(trim(line));
  }
  if (header.empty()) throw InputError(where + ": empty file (expected a header t,person_id,x,y)");
  int col[4] = {-1, -1, -1, -1};
  const char* names[4] = {"t", "person_id", "x", "y"};
  for (std::size_t c = 0; c < header.size(); ++c) {
    int k = -1;
    for (int i = 0; i < 4; ++i)
      if (header[c] == names[i]) k = i;
    if (k < 0) throw InputError(where + ":" + std::to_string(line_no) + ": unknown column '" + header[c] +
                                "' (the columns are t, person_id, x, y in any order)");
    if (col[k] >= 0) throw InputError(where + ":" + std::to_string(line_no) + ": column '" + header[c] + "' twice");
    col[k] = static_cast<int>(c);
  }
  for (int i = 0; i < 4; ++i)
    if (col[i] < 0) throw InputError(where + ": no column '" + std::string(names[i]) + "' (need t, person_id, x, y)");
  std::map<int64_t, std::vector<PathSample>> raw;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    ++set.rows;
    const std::string at = where + ":" + std::to_string(line_no);
    const auto f = split(t);
    if (f.size() < header.size()) {
      set.skips.skip("truncated row", at + ": " + std::to_string(f.size()) + " of " + std::to_string(header.size()) +
                                          " columns");
      continue;
    }
    if (f.size() > header.size())
      throw InputError(at + ": " + std::to_string(f.size()) + " fields for " + std::to_string(header.size()) + " columns");
    double v[4];
    for (int i = 0; i < 4; ++i)
      if (!parseNumber(f[static_cast<std::size_t>(col[i])], v[i]))
        throw InputError(at + ": " + names[i] + " '" + f[static_cast<std::size_t>(col[i])] + "' is not a number");
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]) || !std::isfinite(v[3])) {
      set.skips.skip("non-finite value", at);
      continue;
    }
    PathSample s;
    s.t_s = v[0];
    s.p = {v[2], v[3]};
    raw[integerField(v[1], "person_id", at)].push_back(s);
  }
  finishSet(set, raw);
  return set;
}

void applyGroups(TrajectorySet& set, const std::string& text, const std::string& where) {
  std::map<int64_t, TrajectoryPerson*> by_id;
  for (auto& p : set.people) by_id[p.id] = &p;
  std::istringstream in(text);
  std::string line;
  int64_t line_no = 0;
  set.groups_source = where;
  set.groups = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line.substr(0, line.find('#')));
    if (t.empty()) continue;
    std::istringstream fields(t);
    std::vector<TrajectoryPerson*> members;
    for (std::string f; fields >> f;) {
      double v = 0;
      if (!parseNumber(f, v) || !std::isfinite(v))
        throw InputError(where + ":" + std::to_string(line_no) + ": '" + f + "' is not a person id");
      const auto it = by_id.find(integerField(v, "a person id", where + ":" + std::to_string(line_no)));
      if (it != by_id.end() && std::find(members.begin(), members.end(), it->second) == members.end())
        members.push_back(it->second);
    }
    if (members.size() < 2) continue;
    ++set.groups;
    for (auto* p : members) p->group = set.groups;
  }
}

TrajectorySet readTrajectories(const std::string& path) {
  const std::string text = readText(path);
  // CSV when the first non-empty line has a letter other than an exponent.
  std::istringstream in(text);
  std::string first;
  while (std::getline(in, first) && trim(first).empty()) {
  }
  bool csv = false;
  for (char c : first)
    if (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E') csv = true;
  if (first.find(',') != std::string::npos) csv = true;
  if (csv) return parseTrajectoryCsv(text, path);
  TrajectorySet set = parseObsmat(text, path);
  namespace fs = std::filesystem;
  const fs::path p(path);
  std::string stem = p.filename().string();
  const std::string suffix = "_obsmat.txt";
  if (stem.size() > suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
    stem = stem.substr(0, stem.size() - suffix.size());
  else
    stem = p.stem().string();
  const fs::path groups = p.parent_path() / (stem + "_groups.txt");
  std::error_code ec;
  if (fs::is_regular_file(groups, ec)) applyGroups(set, readText(groups.string()), groups.string());
  return set;
}

double meanPeoplePresent(const TrajectorySet& set, double start, double duration) {
  if (duration <= 0) return 0.0;
  double sum = 0.0;
  for (const auto& p : set.people)
    sum += std::max(0.0, std::min(p.tLast(), start + duration) - std::max(p.tFirst(), start));
  return sum / duration;
}

namespace {

int64_t peopleIn(const TrajectorySet& set, double start, double duration) {
  int64_t n = 0;
  for (const auto& p : set.people) n += p.tFirst() < start + duration && p.tLast() >= start;
  return n;
}

}  // namespace

TimeWindow densestWindow(const TrajectorySet& set, double duration) {
  const double t0 = set.tMin(), t1 = set.tMax();
  TimeWindow w;
  w.duration_s = std::min(duration, t1 - t0);
  if (w.duration_s <= 0) w.duration_s = duration;
  std::vector<double> starts = {t0};
  for (const auto& p : set.people)
    for (double e : {p.tFirst(), p.tLast()})
      for (double s : {e, e - w.duration_s})
        if (s >= t0 && s <= t1 - w.duration_s) starts.push_back(s);
  std::sort(starts.begin(), starts.end());
  w.start_s = t0;
  w.mean_people = -1.0;
  for (double s : starts) {
    const double m = meanPeoplePresent(set, s, w.duration_s);
    if (m > w.mean_people + 1e-9) {
      w.mean_people = m;
      w.start_s = s;
    }
  }
  w.people = peopleIn(set, w.start_s, w.duration_s);
  return w;
}

TimeWindow checkedWindow(const TrajectorySet& set, double start, double duration) {
  if (!std::isfinite(start) || !std::isfinite(duration) || duration <= 0)
    throw ConfigError("--window: START,DUR with DUR > 0 (seconds of the file)");
  TimeWindow w{start, duration, meanPeoplePresent(set, start, duration), peopleIn(set, start, duration)};
  if (w.people == 0) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "--window %.3f,%.3f: nobody is present in it (%s spans %.3f to %.3f s)", start,
                  duration, set.source.c_str(), set.tMin(), set.tMax());
    throw ConfigError(buf);
  }
  return w;
}

TimeWindow parseWindow(const std::string& text) {
  const std::string usage = "--window '" + text + "': expected START,DUR in seconds of the file (DUR > 0)";
  const auto comma = text.find(',');
  if (comma == std::string::npos) throw ConfigError(usage);
  TimeWindow w;
  if (!parseNumber(text.substr(0, comma), w.start_s) || !parseNumber(text.substr(comma + 1), w.duration_s) ||
      !std::isfinite(w.start_s) || !std::isfinite(w.duration_s) || w.duration_s <= 0)
    throw ConfigError(usage);
  return w;
}

Scenario makeTrajectoryScenario(const TrajectorySet& set, const TrajectorySceneOptions& o, TimeWindow* chosen) {
  if (o.sensors < 1 || o.sensors > 8) throw ConfigError("--sensors: 1..8, not " + std::to_string(o.sensors));
  const TimeWindow w = o.has_window ? checkedWindow(set, o.window_start_s, o.window_duration_s)
                                    : densestWindow(set, o.window_duration_s > 0 ? o.window_duration_s : 60.0);
  if (w.people == 0) throw ConfigError(set.source + ": nobody is present in the window");
  if (chosen) *chosen = w;
  const std::string file = std::filesystem::path(set.source).filename().string();
  Scenario sc;
  sc.name = "trajectories";
  sc.run = 1;
  sc.seed = o.seed;
  sc.rng_seed = mixSeed(hashString("trajectories:" + file), o.seed);
  sc.duration_s = w.duration_s;
  char desc[300];
  std::snprintf(desc, sizeof desc, "real trajectories of %s, %.1f s from %.3f s (%lld people, %.2f at once on average)",
                file.c_str(), w.duration_s, w.start_s, static_cast<long long>(w.people), w.mean_people);
  sc.description = desc;
  const double end = w.start_s + w.duration_s;
  Vector2d lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vector2d hi = -lo;
  for (const auto& tp : set.people) {
    if (!(tp.tFirst() < end && tp.tLast() >= w.start_s)) continue;
    Person p = makeRandomPerson(tp.id, mixSeed(sc.rng_seed, static_cast<uint64_t>(tp.id)));
    p.group = tp.group;
    // Samples from the one before the window to the one after it: the curve
    // inside the window is the same as on the whole path.
    const auto& s = tp.samples;
    std::size_t a = 0, b = s.size() - 1;
    while (a + 1 < s.size() && s[a + 1].t_s <= w.start_s) ++a;
    while (b > 0 && s[b - 1].t_s >= end) --b;
    for (std::size_t i = a; i <= b; ++i) {
      PathSample q = s[i];
      q.t_s -= w.start_s;
      p.path.push_back(q);
    }
    p.path_from_s = std::max(tp.tFirst(), w.start_s) - w.start_s;
    p.path_until_s = std::min(tp.tLast(), end) - w.start_s;
    // Extent of the curve while the person is in the window (0.05 s steps and the ends).
    for (double t = p.path_from_s;; t = std::min(t + 0.05, p.path_until_s)) {
      Vector2d c, v;
      pathAt(p.path, t, c, v);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
      if (t >= p.path_until_s) break;
    }
    sc.people.push_back(std::move(p));
  }
  lo -= Vector2d::Constant(o.wall_margin_m);
  hi += Vector2d::Constant(o.wall_margin_m);
  World& world = sc.world;
  std::string stem = std::filesystem::path(file).stem().string();
  if (stem.size() > 7 && stem.compare(stem.size() - 7, 7, "_obsmat") == 0) stem.resize(stem.size() - 7);
  std::string name = "traj_" + stem;
  for (char& c : name) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  world.name = name;
  world.walls.push_back({{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}, {lo.x(), lo.y()}});
  const double diagonal = (hi - lo).norm();
  sc.sensors = perimeterSensors(lo, hi, o.sensors, "lidar", std::max(30.0, std::ceil(diagonal + 1.0)));
  sc.gt_rate_hz = 15.0;
  return sc;
}

}  // namespace laflector::sim
