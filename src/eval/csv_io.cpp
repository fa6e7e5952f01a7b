#include "eval/csv_io.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>

#include "common/csv.h"
#include "common/error.h"

namespace laflector::eval {
namespace {

using csv::isBlankOrComment;
using csv::splitLine;

std::string where(const std::string& path, int line) { return path + ":" + std::to_string(line); }

/// Parses a number; NaN and inf are accepted (the caller counts them as skips).
double parseNumber(const std::string& field, const std::string& path, int line, const std::string& column) {
  if (const auto v = csv::parseNumber(field)) return *v;
  throw InputError(where(path, line) + ": column '" + column + "': expected a number, got '" + field + "'");
}

std::optional<int64_t> parseInt64(const std::string& field) {
  if (field.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(field.c_str(), &end, 10);
  if (end == field.c_str() || *end != '\0' || errno == ERANGE) return std::nullopt;
  return static_cast<int64_t>(v);
}

std::ifstream openOrThrow(const std::string& path, const std::string& what) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open " + what);
  return f;
}

/// Reads a header-based CSV; `row` gets a name->field lookup per data line.
class HeaderCsv {
 public:
  HeaderCsv(const std::string& path, const std::string& what, const std::vector<std::string>& required)
      : path_(path), file_(openOrThrow(path, what)) {
    std::string line;
    while (std::getline(file_, line)) {
      ++line_no_;
      if (isBlankOrComment(line)) continue;
      const auto names = splitLine(line);
      for (std::size_t i = 0; i < names.size(); ++i) columns_.emplace(names[i], i);
      for (const auto& r : required) {
        if (!columns_.count(r)) {
          std::string req;
          for (const auto& q : required) req += (req.empty() ? "" : ",") + q;
          throw InputError(where(path_, line_no_) + ": " + what + " header lacks column '" + r +
                           "' (expected at least " + req + ", got '" + csv::trimField(line) + "')");
        }
      }
      return;
    }
    throw InputError(path_ + ": empty " + what + " file (expected a header line)");
  }

  bool has(const std::string& name) const { return columns_.count(name) > 0; }

  /// Next data line; false at the end.
  bool next() {
    std::string line;
    while (std::getline(file_, line)) {
      ++line_no_;
      if (isBlankOrComment(line)) continue;
      fields_ = splitLine(line);
      return true;
    }
    return false;
  }

  const std::string& field(const std::string& name) const {
    const std::size_t i = columns_.at(name);
    if (i >= fields_.size())
      throw InputError(where(path_, line_no_) + ": row has " + std::to_string(fields_.size()) +
                       " fields, column '" + name + "' is field " + std::to_string(i + 1));
    return fields_[i];
  }
  double number(const std::string& name) const { return parseNumber(field(name), path_, line_no_, name); }
  std::string text(const std::string& name) const {
    const std::string& f = field(name);
    if (f.empty()) throw InputError(where(path_, line_no_) + ": column '" + name + "' is empty");
    return f;
  }
  std::string at() const { return where(path_, line_no_); }

 private:
  std::string path_;
  std::ifstream file_;
  int line_no_ = 0;
  std::map<std::string, std::size_t> columns_;
  std::vector<std::string> fields_;
};

/// Counts a skip and returns true when t or the position is not finite.
bool skipNonFinite(SkipCounter& skips, const std::string& at, double t, const Point& p) {
  if (!std::isfinite(t)) {
    skips.skip("non-finite time", at);
    return true;
  }
  if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
    skips.skip("non-finite position", at);
    return true;
  }
  return false;
}

}  // namespace

ReadResult<GtSample> readGroundTruthCsv(const std::string& path) {
  HeaderCsv csv(path, "ground truth", {"t", "person_id", "x", "y"});
  ReadResult<GtSample> r{{}, SkipCounter(path)};
  const bool has_sitting = csv.has("sitting"), has_plane = csv.has("visible_plane"), has_seen = csv.has("visible");
  while (csv.next()) {
    GtSample s;
    if (has_sitting && csv.number("sitting") != 0.0) s.in_scan_plane = false;
    if (has_plane && csv.number("visible_plane") == 0.0) s.in_scan_plane = false;
    if (has_seen && csv.number("visible") == 0.0) s.seen = false;
    s.t_s = csv.number("t");
    s.person_id = csv.text("person_id");
    s.p = {csv.number("x"), csv.number("y")};
    if (skipNonFinite(r.skips, csv.at(), s.t_s, s.p)) continue;
    r.samples.push_back(std::move(s));
  }
  return r;
}

ReadResult<TrackSample> readTracksCsv(const std::string& path) {
  HeaderCsv csv(path, "tracks", {"t", "track_id", "x", "y"});
  ReadResult<TrackSample> r{{}, SkipCounter(path)};
  const bool has_v = csv.has("vx") && csv.has("vy");
  while (csv.next()) {
    TrackSample s;
    s.t_s = csv.number("t");
    s.track_id = csv.text("track_id");
    s.p = {csv.number("x"), csv.number("y")};
    if (has_v) {
      s.vx_mps = csv.number("vx");
      s.vy_mps = csv.number("vy");
    }
    if (skipNonFinite(r.skips, csv.at(), s.t_s, s.p)) continue;
    r.samples.push_back(std::move(s));
  }
  return r;
}

ReadResult<DetectionSample> readDetectionsCsv(const std::string& path) {
  HeaderCsv csv(path, "detections", {"t", "x", "y"});
  ReadResult<DetectionSample> r{{}, SkipCounter(path)};
  const bool has_sensor = csv.has("sensor");
  const bool has_score = csv.has("score");
  while (csv.next()) {
    DetectionSample s;
    s.t_s = csv.number("t");
    if (has_sensor) s.sensor = csv.field("sensor");
    s.p = {csv.number("x"), csv.number("y")};
    if (has_score) s.score = csv.number("score");
    if (skipNonFinite(r.skips, csv.at(), s.t_s, s.p)) continue;
    r.samples.push_back(std::move(s));
  }
  return r;
}

ReadResult<PoseSample> readPlatformPosesCsv(const std::string& path) {
  HeaderCsv csv(path, "platform poses", {"t", "x", "y", "yaw_rad"});
  ReadResult<PoseSample> r{{}, SkipCounter(path)};
  while (csv.next()) {
    PoseSample s;
    s.t_s = csv.number("t");
    s.p = {csv.number("x"), csv.number("y")};
    s.yaw_rad = csv.number("yaw_rad");
    if (skipNonFinite(r.skips, csv.at(), s.t_s, s.p)) continue;
    if (!std::isfinite(s.yaw_rad)) {
      r.skips.skip("non-finite yaw", csv.at());
      continue;
    }
    r.samples.push_back(std::move(s));
  }
  return r;
}

ReadResult<LabelSample> readLabelsCsv(const std::string& path) {
  std::ifstream f = openOrThrow(path, "labels");
  ReadResult<LabelSample> r{{}, SkipCounter(path)};
  std::string line;
  int line_no = 0;
  bool first = true;
  while (std::getline(f, line)) {
    ++line_no;
    if (isBlankOrComment(line)) continue;
    const auto fields = splitLine(line);
    const auto stamp = parseInt64(fields[0]);
    if (!stamp) {
      if (first) {  // a header row
        first = false;
        continue;
      }
      throw InputError(where(path, line_no) + ": column 1 (scan_stamp_ns): expected an integer, got '" +
                       fields[0] + "'");
    }
    first = false;
    if (fields.size() < 4)
      throw InputError(where(path, line_no) + ": expected at least 4 fields (scan_stamp_ns, id, x, y), got " +
                       std::to_string(fields.size()));
    LabelSample s;
    s.stamp_ns = *stamp;
    s.tag = fields[1];
    s.p = {parseNumber(fields[2], path, line_no, "x"), parseNumber(fields[3], path, line_no, "y")};
    if (skipNonFinite(r.skips, where(path, line_no), 0.0, s.p)) continue;
    r.samples.push_back(std::move(s));
  }
  return r;
}

}  // namespace laflector::eval
