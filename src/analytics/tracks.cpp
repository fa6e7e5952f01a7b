#include "analytics/tracks.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <limits>
#include <sstream>

#include "common/csv.h"
#include "common/error.h"

namespace laflector::analytics {
namespace {

/// A finite number (the CSV rules every reader shares: common/csv.h).
bool parseDouble(const std::string& s, double& v) {
  const auto x = csv::parseNumber(s);
  if (!x) return false;
  v = *x;
  return std::isfinite(v);
}

bool parseInt(const std::string& s, int64_t& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtoll(s.c_str(), &end, 10);
  if (end == s.c_str() + s.size()) return true;
  // Accept "3.0" (ids written as doubles by some tools) when integral.
  double d = 0;
  if (!parseDouble(s, d) || d != std::floor(d) || std::abs(d) > 9e15) return false;
  v = static_cast<int64_t>(d);
  return true;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::size_t TrackSet::sampleCount() const {
  std::size_t n = 0;
  for (const auto& t : tracks) n += t.samples.size();
  return n;
}

double TrackSet::firstTime() const {
  double t = std::numeric_limits<double>::infinity();
  for (const auto& tr : tracks)
    if (!tr.samples.empty()) t = std::min(t, tr.firstTime());
  return std::isfinite(t) ? t : 0.0;
}

double TrackSet::lastTime() const {
  double t = -std::numeric_limits<double>::infinity();
  for (const auto& tr : tracks)
    if (!tr.samples.empty()) t = std::max(t, tr.lastTime());
  return std::isfinite(t) ? t : 0.0;
}

void TrackSetBuilder::add(int64_t id, const TrackSample& s) { rows_.push_back({id, rows_.size(), s}); }

TrackSet TrackSetBuilder::build(SkipCounter* skips) {
  std::stable_sort(rows_.begin(), rows_.end(), [](const Row& a, const Row& b) {
    if (a.id != b.id) return a.id < b.id;
    return a.s.t_s < b.s.t_s;
  });
  TrackSet out;
  for (const Row& r : rows_) {
    if (out.tracks.empty() || out.tracks.back().id != r.id) {
      out.tracks.emplace_back();
      out.tracks.back().id = r.id;
    }
    auto& samples = out.tracks.back().samples;
    if (!samples.empty() && samples.back().t_s == r.s.t_s) {
      if (skips) skips->skip("duplicate time", "id " + std::to_string(r.id) + " t " + std::to_string(r.s.t_s));
      continue;
    }
    samples.push_back(r.s);
  }
  rows_.clear();
  return out;
}

TrackSet parseTracksCsv(std::istream& in, const std::string& where, SkipCounter* skips) {
  SkipCounter local(where);
  SkipCounter& sk = skips ? *skips : local;
  std::string line;
  int col_t = 0, col_id = 1, col_x = 2, col_y = 3, col_vx = 4, col_vy = 5, col_state = -1;
  std::string id_name = "track_id";
  bool have_v = true;
  bool header_checked = false;
  int64_t line_no = 0;
  TrackSetBuilder builder;
  bool any_v = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const auto f = csv::splitLine(line);
    if (!header_checked) {
      header_checked = true;
      double probe = 0;
      if (!parseDouble(f[0], probe)) {
        col_t = col_id = col_x = col_y = col_vx = col_vy = -1;
        for (int i = 0; i < static_cast<int>(f.size()); ++i) {
          const std::string n = lower(f[static_cast<std::size_t>(i)]);
          if (n == "t" || n == "t_s" || n == "time") col_t = i;
          else if (n == "track_id" || n == "person_id" || n == "id") { col_id = i; id_name = n; }
          else if (n == "x" || n == "x_m") col_x = i;
          else if (n == "y" || n == "y_m") col_y = i;
          else if (n == "vx") col_vx = i;
          else if (n == "vy") col_vy = i;
          else if (n == "state") col_state = i;
        }
        std::string missing;
        if (col_t < 0) missing += " t";
        if (col_id < 0) missing += " track_id/person_id";
        if (col_x < 0) missing += " x";
        if (col_y < 0) missing += " y";
        if (!missing.empty()) {
          throw InputError(where + ": header lacks column(s)" + missing + " (expected t,track_id,x,y[,vx,vy])");
        }
        have_v = col_vx >= 0 && col_vy >= 0;
        continue;
      }
      have_v = f.size() >= 6;
    }
    const int need = std::max({col_t, col_id, col_x, col_y, have_v ? std::max(col_vx, col_vy) : 0});
    TrackSample s;
    int64_t id = 0;
    bool ok = static_cast<int>(f.size()) > need && parseDouble(f[col_t], s.t_s) &&
              parseInt(f[col_id], id) && parseDouble(f[col_x], s.x_m) && parseDouble(f[col_y], s.y_m);
    if (ok && have_v) {
      double vx = 0, vy = 0;
      if (parseDouble(f[col_vx], vx) && parseDouble(f[col_vy], vy)) {
        s.vx_mps = vx;
        s.vy_mps = vy;
        any_v = true;
      }
    }
    if (ok && col_state >= 0 && col_state < static_cast<int>(f.size())) {
      const std::string st = lower(f[static_cast<std::size_t>(col_state)]);
      if (st == "coasting" || st == "tentative" || st == "deleted") continue;  // not shown as a person
      s.occluded = st == "occluded";
    }
    if (!ok) {
      sk.skip("bad row", where + ":" + std::to_string(line_no) + ": '" + line.substr(0, 80) + "'");
      continue;
    }
    builder.add(id, s);
  }
  TrackSet set = builder.build(&sk);
  set.id_column = id_name == "id" ? "track_id" : id_name;
  set.has_velocity = any_v;
  return set;
}

TrackSet loadTracksCsv(const std::string& path, SkipCounter* skips) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open tracks CSV");
  return parseTracksCsv(in, path, skips);
}

}  // namespace laflector::analytics
