#include "view/view_output.h"

#include <filesystem>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "plot/plot.h"

namespace laflector::view {
namespace {
const char* kWindow = "laflector-view";
}

ViewKey viewKey(int code) {
  switch (code) {
    case -1: return ViewKey::kNone;
    case 'q': case 27: return ViewKey::kQuit;
    case ' ': return ViewKey::kPause;
    case 65361: case 2424832: return ViewKey::kSeekBack;      // left
    case 65363: case 2555904: return ViewKey::kSeekForward;   // right
    case ',': return ViewKey::kStepBack;
    case '.': return ViewKey::kStepForward;
    case 65360: case 2359296: return ViewKey::kHome;
    case 65367: case 2293760: return ViewKey::kEnd;
    case '+': case '=': return ViewKey::kFaster;
    case '-': return ViewKey::kSlower;
    default: return ViewKey::kOther;
  }
}

void createParentDirectory(const std::string& file) {
  const auto parent = std::filesystem::path(file).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

cv::VideoWriter openVideo(const std::string& path, const ViewOptions& o) {
  const std::string ext = std::filesystem::path(path).extension().string();
  int fourcc = 0;
  if (ext == ".mp4") fourcc = cv::VideoWriter::fourcc('m', 'p', '4', 'v');
  else if (ext == ".avi") fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  else throw ConfigError("--render " + path + ": use a .mp4 or .avi file name");
  cv::VideoWriter w(path, fourcc, o.fps, cv::Size(o.width_px, o.height_px));
  if (!w.isOpened()) throw InputError(path + ": cannot open the video writer");
  return w;
}

FrameSink::FrameSink(const RenderJob& job, const ViewOptions& o, std::string help)
    : job_(job), help_(std::move(help)) {
  for (const auto& f : {job.video_out, job.screenshot, job.snapshot}) createParentDirectory(f);
  if (!job.video_out.empty()) video_ = openVideo(job.video_out, o);
  if (job.window) {
    // WINDOW_NORMAL + an explicit size: without a window manager (Xvfb) Qt
    // otherwise opens a 4:3 window and squeezes the frame into it.
    cv::namedWindow(kWindow, cv::WINDOW_NORMAL | cv::WINDOW_KEEPRATIO | cv::WINDOW_GUI_NORMAL);
    cv::resizeWindow(kWindow, o.width_px, o.height_px);
  }
}

FrameSink::~FrameSink() {
  try {
    finish();
  } catch (...) {  // a destructor must not throw; finish() is called explicitly on the normal path
  }
}

void FrameSink::markPaused(cv::Mat& img) {
  plot::putLabel(img, "paused", {20, 40}, 20, cv::Scalar(0, 0, 200), plot::kPaper);
}

ViewKey FrameSink::show(const cv::Mat& frame, int wait_ms) {
  cv::Mat img = frame;
  if (job_.window && !help_.empty()) {
    img = frame.clone();
    plot::putText(img, help_, {60, img.rows - 22}, 12, plot::kMuted);
  }
  if (video_.isOpened()) video_.write(img);
  last_ = img;
  ++frames_;
  if (!job_.window) return ViewKey::kNone;
  cv::imshow(kWindow, img);
  if (frames_ == 1 && !job_.screenshot.empty() && !cv::imwrite(job_.screenshot, img))
    throw InputError(job_.screenshot + ": cannot write");
  const int code = cv::waitKeyEx(std::max(1, wait_ms));
  if (cv::getWindowProperty(kWindow, cv::WND_PROP_VISIBLE) < 1) closed_ = true;
  if (toggles_) {
    if (code == 't') toggles_->trails = !toggles_->trails;
    if (code == 'w') toggles_->waypoints = !toggles_->waypoints;
    if (code == 'p') toggles_->raw_points = !toggles_->raw_points;
  }
  return viewKey(code);
}

void FrameSink::finish() {
  if (finished_) return;
  finished_ = true;
  if (video_.isOpened()) video_.release();
  if (job_.window) cv::destroyAllWindows();
  if (!job_.snapshot.empty() && !last_.empty() && !cv::imwrite(job_.snapshot, last_))
    throw InputError(job_.snapshot + ": cannot write");
}

}  // namespace laflector::view
