#pragma once
/// @file Where laflector-view's frames go, for log and live mode alike: an
/// OpenCV window (keys), a video file, a screenshot of the first frame shown
/// and a snapshot of the last one.

#include <string>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "view/view.h"

namespace laflector::view {

/// A key of the window, by meaning.
enum class ViewKey { kNone, kQuit, kPause, kSeekBack, kSeekForward, kStepBack, kStepForward, kHome, kEnd,
                     kFaster, kSlower, kOther };
/// Maps a cv::waitKeyEx() code (GTK/Qt on X11, and Windows arrow codes):
/// space pause, q/Esc quit, left/right seek, ','/'.' step, Home/End, +/- speed.
ViewKey viewKey(int code);

/// Creates the folder `file` goes into (nothing for an empty name or one
/// without a folder).
void createParentDirectory(const std::string& file);

/// Opens the video writer (.mp4 mp4v, .avi MJPG); throws ConfigError/InputError.
cv::VideoWriter openVideo(const std::string& path, const ViewOptions& o);

class FrameSink {
 public:
  /// Opens job.video_out when given and the window when job.window; `help`
  /// is the key line drawn into window frames.
  FrameSink(const RenderJob& job, const ViewOptions& o, std::string help);
  ~FrameSink();
  /// Replaces the key line drawn into window frames.
  void setHelp(std::string help) { help_ = std::move(help); }
  /// The options the window's toggles (t trails, w way-points, p raw points)
  /// switch: the renderer's (which must outlive this sink).
  void setToggles(ViewOptions& o) { toggles_ = &o; }
  /// Writes `img` to the video, shows it (window), keeps it for the snapshot;
  /// applies the toggles and returns the key pressed. `wait_ms` is how long
  /// the window waits for a key (>= 1).
  ViewKey show(const cv::Mat& img, int wait_ms = 1);
  /// Draws the "paused" label into a frame.
  static void markPaused(cv::Mat& img);
  /// The window was closed by its user.
  bool closed() const { return closed_; }
  int64_t frames() const { return frames_; }
  /// Writes the snapshot, closes video and window (idempotent).
  void finish();

 private:
  const RenderJob& job_;
  ViewOptions* toggles_ = nullptr;
  std::string help_;
  cv::VideoWriter video_;
  cv::Mat last_;
  bool closed_ = false, finished_ = false;
  int64_t frames_ = 0;
};

}  // namespace laflector::view
