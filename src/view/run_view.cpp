#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "analytics/export.h"
#include "common/error.h"
#include "common/progress.h"
#include "view/people_check.h"
#include "view/view.h"
#include "view/view_output.h"

namespace laflector::view {
namespace {

namespace fs = std::filesystem;

/// Interactive window over a recording: space pauses, left/right seek 5 s,
/// ','/'.' step one frame, Home/End jump to the start/end, +/- change the
/// speed, t toggles trails, w way-points, p raw points, q/Esc quits.
int64_t runWindow(Renderer& r, const RenderJob& job, const ViewOptions& vo, double t0, double t1) {
  FrameSink sink(job, vo, "");
  sink.setToggles(r.options());
  double t = t0, speed = vo.speed;
  bool paused = false;
  const double frame_s = 1.0 / vo.fps;
  const int delay_ms = std::max(1, static_cast<int>(std::lround(1000.0 * frame_s)));
  while (true) {
    cv::Mat img = r.render(t);
    if (paused) FrameSink::markPaused(img);
    char help[160];
    std::snprintf(help, sizeof help,
                  "space pause  \xE2\x86\x90/\xE2\x86\x92 seek 5 s  ,/. step  Home/End  +/- speed (%gx)  t trails  "
                  "w way-points  q quit",
                  speed);
    sink.setHelp(help);
    const ViewKey key = sink.show(img, delay_ms);
    if (job.exit_after_frames > 0 && sink.frames() >= job.exit_after_frames) break;
    if (key == ViewKey::kQuit || sink.closed()) break;
    switch (key) {
      case ViewKey::kPause: paused = !paused; break;
      case ViewKey::kFaster: speed = std::min(16.0, speed * 2); break;
      case ViewKey::kSlower: speed = std::max(0.125, speed / 2); break;
      case ViewKey::kSeekBack: t = std::max(t0, t - 5.0); break;
      case ViewKey::kSeekForward: t = std::min(t1, t + 5.0); break;
      case ViewKey::kStepBack: t = std::max(t0, t - speed * frame_s); paused = true; break;
      case ViewKey::kStepForward: t = std::min(t1, t + speed * frame_s); paused = true; break;
      case ViewKey::kHome: t = t0; break;
      case ViewKey::kEnd: t = t1; break;
      default: break;
    }
    if (!paused && key != ViewKey::kStepBack && key != ViewKey::kStepForward) t += speed * frame_s;
    if (t > t1) {
      t = t1;
      paused = true;
    }
  }
  sink.finish();
  return sink.frames();
}

}  // namespace

RenderResult runView(const RenderJob& job) {
  if (job.video_out.empty() && job.snapshots_dir.empty() && job.snapshot.empty() && !job.window &&
      !job.check_people && job.save_tracks.empty())
    throw ConfigError(
        "nothing to do: give --render OUT.mp4, --snapshot OUT.png, --snapshots DIR, --window, --save-tracks or "
        "--check-people");
  if (!job.snapshots_dir.empty() && !(job.snapshot_every_s > 0)) throw ConfigError("--snapshot-every must be > 0");
  if (!(job.view.fps > 0) || !(job.view.speed > 0)) throw ConfigError("--fps and --speed must be > 0");
  if (job.live) return runLiveView(job);
  if (job.input.empty()) throw ConfigError("give --input RECORDING, or --live to listen to LCM");
  const site::Site site = site::loadSite(job.site_path);
  std::unique_ptr<analytics::TrackSet> tracks;
  if (!job.tracks_csv.empty()) tracks = std::make_unique<analytics::TrackSet>(analytics::loadTracksCsv(job.tracks_csv));
  createParentDirectory(job.save_tracks);
  const Recording rec = loadRecording(site, job.input, tracks.get(), job.view);
  if (!job.save_tracks.empty()) analytics::saveTracksCsv(rec.tracks, job.save_tracks);
  RenderResult res;
  res.scans = static_cast<int64_t>(rec.scans.size());
  res.tracks = static_cast<int64_t>(rec.tracks.tracks.size());
  res.tracks_computed = rec.tracks_computed;
  if (job.check_people) {
    const PeopleCheck c = checkPeople(site, rec, job.view);
    res.people_drawn = c.drawn;
    res.people_unexplained = c.unexplained;
    res.people_unexplained_occluded = c.unexplained_occluded;
    res.longest_unexplained_s = c.longest_unexplained_s;
    res.longest_unexplained_track = c.longest_track;
    res.longest_unexplained_from_s = c.longest_from_s - rec.t_begin_s;
  }
  if (job.video_out.empty() && job.snapshots_dir.empty() && job.snapshot.empty() && !job.window) return res;
  ViewOptions vo = job.view;
  vo.width_px += vo.width_px % 2;
  vo.height_px += vo.height_px % 2;
  Renderer r(site, rec, vo);
  const double t0 = rec.t_begin_s + job.start_s;
  const double t1 = job.duration_s > 0 ? std::min(rec.t_end_s, t0 + job.duration_s) : rec.t_end_s;
  if (job.window) {
    res.frames = runWindow(r, job, vo, t0, t1);
    return res;
  }
  FrameSink sink(job, vo, "");
  if (!job.snapshots_dir.empty()) fs::create_directories(job.snapshots_dir);
  const double dt = vo.speed / vo.fps;
  const int64_t n = std::max<int64_t>(1, static_cast<int64_t>(std::floor((t1 - t0) / dt)) + 1);
  Progress progress("rendering", n, vo.progress);
  double next_snapshot = t0;
  for (int64_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) * dt;
    const cv::Mat img = r.render(t);
    sink.show(img);
    if (!job.snapshots_dir.empty() && t + 1e-9 >= next_snapshot) {
      char name[64];
      std::snprintf(name, sizeof name, "/snapshot_%04lld.png", static_cast<long long>(res.snapshots));
      if (!cv::imwrite(job.snapshots_dir + name, img)) throw InputError(job.snapshots_dir + name + ": cannot write");
      ++res.snapshots;
      next_snapshot += job.snapshot_every_s;
    }
    ++res.frames;
    progress.update(k + 1);
  }
  progress.finish();
  sink.finish();
  return res;
}

}  // namespace laflector::view
