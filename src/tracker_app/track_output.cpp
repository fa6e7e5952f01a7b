#include "tracker_app/track_output.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/tracks_t.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/fixed_format.h"
#include "common/time.h"
#include "mrpt_module/client.h"

namespace laflector::tracker_app {

namespace {

std::string sensorList(uint64_t mask, const site::Site& site, const char* sep) {
  std::string out;
  for (std::size_t s = 0; s < site.sensors.size() && s < 64; ++s)
    if (mask & (uint64_t{1} << s)) out += (out.empty() ? "" : sep) + site.sensors[s].name;
  return out;
}

}  // namespace

TracksCsvWriter::TracksCsvWriter(const std::string& path, bool include_coasting, std::size_t buffer_bytes)
    : path_(path), out_(path), include_coasting_(include_coasting), buffer_bytes_(buffer_bytes) {
  if (!out_) throw InputError(path + ": cannot create the tracks CSV");
  out_ << "t,track_id,x,y,vx,vy,state,sigma_x_m,sigma_y_m,age_s,since_seen_s,sensors\n";
  pending_.reserve(buffer_bytes_ + 1024);
}

TracksCsvWriter::~TracksCsvWriter() {
  if (out_.is_open() && !pending_.empty()) out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
}

namespace {

// printf("%.Nf") of v, without printf: the same digits (exact value,
// round-half-even, "nan"/"inf" as glibc) at a fraction of the cost (the CSV
// was a quarter of an offline run's CPU with printf, a tenth with
// std::to_chars; common/fixed_format.h).
char* putFixed(char* p, char* end, double v, int precision) { return formatFixed(p, end, v, precision); }

}  // namespace

const std::string& TracksCsvWriter::sensorsOf(uint64_t mask, const site::Site& site) {
  auto it = sensor_lists_.find(mask);
  if (it != sensor_lists_.end()) return it->second;
  if (sensor_lists_.size() >= 4096) sensor_lists_.clear();  // a bounded cache
  return sensor_lists_.emplace(mask, sensorList(mask, site, "|")).first->second;
}

void TracksCsvWriter::write(int64_t stamp_ns, const std::vector<tracking::TrackView>& tracks, const site::Site& site) {
  // Columns as "%.6f,%lld,%.4f,%.4f,%.4f,%.4f,%s,%.4f,%.4f,%.3f,%.3f,<sensors>".
  char buf[512];
  char* const end = buf + sizeof buf - 1;
  char t_text[64];
  const char* const t_end = putFixed(t_text, t_text + sizeof t_text, nsToSeconds(stamp_ns), 6);
  for (const auto& t : tracks) {
    if (!tracking::isPublished(t.state) && !(include_coasting_ && t.state == tracking::TrackState::kCoasting)) continue;
    char* p = std::copy(static_cast<const char*>(t_text), t_end, buf);
    *p++ = ',';
    p = std::to_chars(p, end, static_cast<long long>(t.id)).ptr;
    for (int k = 0; k < 4; ++k) {
      *p++ = ',';
      p = putFixed(p, end, t.x(k), 4);
    }
    *p++ = ',';
    for (const char* n = tracking::trackStateName(t.state); *n && p < end; ++n) *p++ = *n;
    *p++ = ',';
    p = putFixed(p, end, std::sqrt(std::max(0.0, t.P(0, 0))), 4);
    *p++ = ',';
    p = putFixed(p, end, std::sqrt(std::max(0.0, t.P(1, 1))), 4);
    *p++ = ',';
    p = putFixed(p, end, nsToSeconds(stamp_ns - t.born_ns), 3);
    *p++ = ',';
    p = putFixed(p, end, nsToSeconds(stamp_ns - t.last_seen_ns), 3);
    *p++ = ',';
    pending_.append(buf, static_cast<std::size_t>(p - buf));
    pending_ += sensorsOf(t.sensors_recent, site);
    pending_ += '\n';
    ++rows_;
  }
  if (pending_.size() >= buffer_bytes_) {
    out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    pending_.clear();
  }
}

void TracksCsvWriter::close() {
  if (!pending_.empty()) {
    out_.write(pending_.data(), static_cast<std::streamsize>(pending_.size()));
    pending_.clear();
  }
  out_.flush();
  if (!out_) throw InputError(path_ + ": write failed");
  out_.close();
}

std::vector<TrackRow> readTracksCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the tracks CSV");
  std::string line;
  if (!std::getline(in, line) || line.rfind("t,track_id,x,y,vx,vy", 0) != 0)
    throw InputError(path + ": expected header t,track_id,x,y,vx,vy");
  std::vector<TrackRow> rows;
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    TrackRow r;
    long long id = 0;
    if (std::sscanf(line.c_str(), "%lf,%lld,%lf,%lf,%lf,%lf", &r.t, &id, &r.x, &r.y, &r.vx, &r.vy) != 6)
      throw InputError(path + ": line " + std::to_string(n) + " is not t,track_id,x,y,vx,vy");
    r.id = id;
    rows.push_back(r);
  }
  return rows;
}

std::vector<uint8_t> encodeTracks(int64_t stamp_ns, int64_t update_seq, const std::vector<tracking::TrackView>& tracks,
                                  const site::Site& site) {
  laflector_lcm::tracks_t m{};
  m.utime = nsToUtime(stamp_ns);
  m.update_seq = update_seq;
  m.ntracks = static_cast<int32_t>(tracks.size());
  m.tracks.resize(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const auto& t = tracks[i];
    laflector_lcm::track_t& o = m.tracks[i];
    o.id = t.id;
    o.state = static_cast<int8_t>(t.state);
    o.x = t.x(0);
    o.y = t.x(1);
    o.vx = t.x(2);
    o.vy = t.x(3);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) o.cov[r * 4 + c] = t.P(r, c);
    o.age_s = nsToSeconds(stamp_ns - t.born_ns);
    o.since_seen_s = nsToSeconds(stamp_ns - t.last_seen_ns);
    o.sensors.clear();
    for (std::size_t s = 0; s < site.sensors.size() && s < 64; ++s)
      if (t.sensors_recent & (uint64_t{1} << s)) o.sensors.push_back(site.sensors[s].name);
    o.nsensors = static_cast<int32_t>(o.sensors.size());
  }
  std::vector<uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

struct TracksLogWriter::Impl {
  std::unique_ptr<lcm::LogFile> log;
  std::string path;
};

TracksLogWriter::TracksLogWriter(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->log = std::make_unique<lcm::LogFile>(path, "w");
  if (!impl_->log->good()) throw InputError(path + ": cannot create the LCM log");
}

TracksLogWriter::~TracksLogWriter() = default;

void TracksLogWriter::write(int64_t stamp_ns, int64_t update_seq, const std::vector<tracking::TrackView>& tracks,
                            const site::Site& site) {
  std::vector<uint8_t> buf = encodeTracks(stamp_ns, update_seq, tracks, site);
  lcm::LogEvent ev;
  ev.eventnum = events_++;
  ev.timestamp = nsToUtime(stamp_ns);
  ev.channel = "TRACKS";
  ev.datalen = static_cast<int32_t>(buf.size());
  ev.data = buf.data();
  if (impl_->log->writeEvent(&ev) != 0) throw InputError(impl_->path + ": LCM log write failed");
}

void renderTracksPng(const std::string& path, const std::vector<TrackRow>& rows, const site::Site& site,
                     const std::vector<Eigen::Vector2d>& static_points, const std::string& title,
                     RenderOptions o) {
  renderTracksPng(
      path, [&](const std::function<void(const TrackRow&)>& fn) { for (const auto& r : rows) fn(r); }, site,
      static_points, title, o);
}

void renderTracksPng(const std::string& path, const TrackRowVisitor& rows, const site::Site& site,
                     const std::vector<Eigen::Vector2d>& static_points, const std::string& title,
                     RenderOptions o) {
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x); y0 = std::min(y0, y); x1 = std::max(x1, x); y1 = std::max(y1, y);
  };
  rows([&](const TrackRow& r) { grow(r.x, r.y); });
  for (const auto& p : static_points) grow(p.x(), p.y());
  for (const auto& p : o.platform_path) grow(p.x(), p.y());
  auto sensorPose = [&](const site::SensorConfig& s) {
    return o.platform_last ? *o.platform_last * s.poseOrIdentity() : s.poseOrIdentity();
  };
  for (const auto& s : site.sensors) grow(sensorPose(s).x, sensorPose(s).y);
  if (x0 > x1) { x0 = y0 = -1; x1 = y1 = 1; }
  x0 -= o.margin_m; y0 -= o.margin_m; x1 += o.margin_m; y1 += o.margin_m;
  double ppm = o.pixels_per_m;
  const double span = std::max(x1 - x0, y1 - y0);
  if (span * ppm > o.max_size_px) ppm = o.max_size_px / span;
  const int w = std::max(200, static_cast<int>((x1 - x0) * ppm)), h = std::max(200, static_cast<int>((y1 - y0) * ppm)) + 30;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x, double y) { return cv::Point(static_cast<int>((x - x0) * ppm), 30 + static_cast<int>((y1 - y) * ppm)); };
  // 1 m grid.
  for (double gx = std::ceil(x0); gx <= x1; gx += 1.0) cv::line(img, px(gx, y0), px(gx, y1), cv::Scalar(235, 235, 235), 1);
  for (double gy = std::ceil(y0); gy <= y1; gy += 1.0) cv::line(img, px(x0, gy), px(x1, gy), cv::Scalar(235, 235, 235), 1);
  for (const auto& p : static_points) cv::circle(img, px(p.x(), p.y()), 1, cv::Scalar(90, 90, 90), cv::FILLED);
  if (o.platform_path.size() >= 2) {
    std::vector<cv::Point> path;
    path.reserve(o.platform_path.size());
    for (const auto& p : o.platform_path) path.push_back(px(p.x(), p.y()));
    cv::polylines(img, path, false, cv::Scalar(40, 40, 40), 3, cv::LINE_AA);
    cv::putText(img, "platform", path.back() + cv::Point(8, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(40, 40, 40), 1);
  }
  // Each track's path is drawn in pieces of at most kPiece points (a piece
  // starts where the last ended), so a track holds a bounded buffer; a
  // track's buffer is drawn and freed once it has been quiet for kQuietS.
  constexpr std::size_t kPiece = 2048;
  constexpr double kQuietS = 5.0;
  struct Path {
    cv::Scalar colour;
    cv::Point first, last;
    std::vector<cv::Point> pts;
    double last_t = 0;
  };
  std::map<int64_t, Path> paths;
  auto colourOf = [](int64_t id) {
    const double hue = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 180.0;
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 220, 200)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    return cv::Scalar(c[0], c[1], c[2]);
  };
  auto drawPiece = [&](Path& p) {
    if (p.pts.size() >= 2) cv::polylines(img, p.pts, false, p.colour, 2, cv::LINE_AA);
    const cv::Point keep = p.pts.empty() ? p.last : p.pts.back();
    p.pts.clear();
    p.pts.shrink_to_fit();
    p.pts.push_back(keep);
  };
  int64_t since_sweep = 0;
  rows([&](const TrackRow& r) {
    auto [it, fresh] = paths.try_emplace(r.id);
    Path& p = it->second;
    const cv::Point q = px(r.x, r.y);
    if (fresh) {
      p.colour = colourOf(r.id);
      p.first = q;
    }
    p.pts.push_back(q);
    p.last = q;
    p.last_t = r.t;
    if (p.pts.size() >= kPiece) drawPiece(p);
    if (++since_sweep >= 65536) {
      since_sweep = 0;
      for (auto& [id, other] : paths)
        if (other.pts.size() > 1 && r.t - other.last_t > kQuietS) drawPiece(other);
    }
  });
  for (auto& [id, p] : paths) drawPiece(p);
  for (const auto& [id, p] : paths) {
    cv::circle(img, p.first, 4, p.colour, cv::FILLED);
    cv::putText(img, std::to_string(id), p.last + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4, p.colour, 1);
  }
  for (const auto& s : site.sensors) {
    const auto T = sensorPose(s);
    const Eigen::Vector2d a = T * Eigen::Vector2d(0.25, 0), b = T * Eigen::Vector2d(-0.12, 0.12),
                          c = T * Eigen::Vector2d(-0.12, -0.12);
    std::vector<cv::Point> tri{px(a.x(), a.y()), px(b.x(), b.y()), px(c.x(), c.y())};
    cv::fillConvexPoly(img, tri, cv::Scalar(0, 0, 200));
    cv::putText(img, s.name, px(T.x, T.y) + cv::Point(6, 12), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 150), 1);
  }
  cv::putText(img, title, cv::Point(6, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1);
  if (!mrpt_module::writeImage(path, img)) throw InputError(path + ": cannot write the PNG");
}

}  // namespace laflector::tracker_app
