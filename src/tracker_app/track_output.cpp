#include "tracker_app/track_output.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <lcm/lcm-cpp.hpp>
#include <laflector_lcm/tracks_t.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/time.h"

namespace laflector::tracker_app {

namespace {

std::string sensorList(uint64_t mask, const site::Site& site, const char* sep) {
  std::string out;
  for (std::size_t s = 0; s < site.sensors.size() && s < 64; ++s)
    if (mask & (uint64_t{1} << s)) out += (out.empty() ? "" : sep) + site.sensors[s].name;
  return out;
}

}  // namespace

TracksCsvWriter::TracksCsvWriter(const std::string& path, bool include_coasting)
    : path_(path), out_(path), include_coasting_(include_coasting) {
  if (!out_) throw InputError(path + ": cannot create the tracks CSV");
  out_ << "t,track_id,x,y,vx,vy,state,sigma_x_m,sigma_y_m,age_s,since_seen_s,sensors\n";
}

void TracksCsvWriter::write(int64_t stamp_ns, const std::vector<tracking::TrackView>& tracks, const site::Site& site) {
  char buf[256];
  for (const auto& t : tracks) {
    if (!tracking::isPublished(t.state) && !(include_coasting_ && t.state == tracking::TrackState::kCoasting)) continue;
    std::snprintf(buf, sizeof buf, "%.6f,%lld,%.4f,%.4f,%.4f,%.4f,%s,%.4f,%.4f,%.3f,%.3f,", nsToSeconds(stamp_ns),
                  static_cast<long long>(t.id), t.x(0), t.x(1), t.x(2), t.x(3), tracking::trackStateName(t.state),
                  std::sqrt(std::max(0.0, t.P(0, 0))), std::sqrt(std::max(0.0, t.P(1, 1))),
                  nsToSeconds(stamp_ns - t.born_ns), nsToSeconds(stamp_ns - t.last_seen_ns));
    out_ << buf << sensorList(t.sensors_recent, site, "|") << "\n";
    ++rows_;
  }
}

void TracksCsvWriter::close() {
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
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x); y0 = std::min(y0, y); x1 = std::max(x1, x); y1 = std::max(y1, y);
  };
  for (const auto& r : rows) grow(r.x, r.y);
  for (const auto& p : static_points) grow(p.x(), p.y());
  for (const auto& s : site.sensors) grow(s.poseOrIdentity().x, s.poseOrIdentity().y);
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
  std::map<int64_t, std::vector<cv::Point>> paths;
  for (const auto& r : rows) paths[r.id].push_back(px(r.x, r.y));
  for (const auto& [id, pts] : paths) {
    const double hue = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 180.0;
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 220, 200)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    const cv::Scalar colour(c[0], c[1], c[2]);
    cv::polylines(img, pts, false, colour, 2, cv::LINE_AA);
    cv::circle(img, pts.front(), 4, colour, cv::FILLED);
    cv::putText(img, std::to_string(id), pts.back() + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1);
  }
  for (const auto& s : site.sensors) {
    const auto T = s.poseOrIdentity();
    const Eigen::Vector2d a = T * Eigen::Vector2d(0.25, 0), b = T * Eigen::Vector2d(-0.12, 0.12),
                          c = T * Eigen::Vector2d(-0.12, -0.12);
    std::vector<cv::Point> tri{px(a.x(), a.y()), px(b.x(), b.y()), px(c.x(), c.y())};
    cv::fillConvexPoly(img, tri, cv::Scalar(0, 0, 200));
    cv::putText(img, s.name, px(T.x, T.y) + cv::Point(6, 12), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 150), 1);
  }
  cv::putText(img, title, cv::Point(6, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1);
  if (!cv::imwrite(path, img)) throw InputError(path + ": cannot write the PNG");
}

}  // namespace laflector::tracker_app
