#include "actor/robot/camera.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cctype>
#include <filesystem>

#include "common/error.hpp"

namespace lfh::robot {
namespace {

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 4 && std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(c); });
}

std::string where(const CameraSpec& s) { return "camera '" + s.name + "' (" + s.source + ")"; }

}  // namespace

Camera::Camera(CameraSpec spec) : spec_(std::move(spec)) {
  if (spec_.source.empty()) throw Error(where(spec_) + ": no source given (a device index, a URL or a file)");
  auto cap = std::make_unique<cv::VideoCapture>();
  const std::vector<int> params = {cv::CAP_PROP_OPEN_TIMEOUT_MSEC, static_cast<int>(spec_.open_timeout_s * 1000),
                                   cv::CAP_PROP_READ_TIMEOUT_MSEC, static_cast<int>(spec_.stale_s * 1000)};
  bool opened = false;
  if (is_index(spec_.source)) {
    const int index = std::stoi(spec_.source);
    if (!std::filesystem::exists("/dev/video" + spec_.source))
      throw Error(where(spec_) + ": no device /dev/video" + spec_.source + " (unplugged, or another index?)");
    opened = cap->open(index, cv::CAP_V4L2, params);
  } else {
    is_file_ = spec_.source.find("://") == std::string::npos;
    if (is_file_ && !std::filesystem::is_regular_file(spec_.source))
      throw Error(where(spec_) + ": no such file (a camera source is a device index, a URL or a video file)");
    opened = cap->open(spec_.source, cv::CAP_FFMPEG, params);
  }
  if (!opened || !cap->isOpened()) throw Error(where(spec_) + ": OpenCV could not open it");
  if (is_file_) file_fps_ = cap->get(cv::CAP_PROP_FPS);
  if (!(file_fps_ > 0 && file_fps_ < 1000)) file_fps_ = 30;
  capture_ = std::move(cap);
  thread_ = std::thread([this] { run(); });
  std::unique_lock lock(mutex_);
  const bool got = first_.wait_for(lock, std::chrono::duration<double>(spec_.open_timeout_s),
                                   [this] { return frames_ > 0 || !failure_.empty(); });
  if (got && frames_ > 0) return;
  const std::string why =
      failure_.empty() ? "no frame within " + std::to_string(spec_.open_timeout_s) + " s" : failure_;
  stopping_ = true;
  lock.unlock();
  thread_.join();
  throw Error(where(spec_) + ": " + why);
}

Camera::~Camera() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

void Camera::run() {
  cv::Mat f;
  auto next = std::chrono::steady_clock::now();
  int rewinds_without_frame = 0;
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
    }
    const bool ok = capture_->read(f) && !f.empty();
    if (!ok && is_file_ && rewinds_without_frame++ < 2) {
      capture_->set(cv::CAP_PROP_POS_FRAMES, 0);  // a file plays in a loop
      continue;
    }
    std::lock_guard lock(mutex_);
    if (!ok) {
      failure_ = "the source stopped delivering frames (unplugged, or the stream ended)";
      first_.notify_all();
      return;
    }
    rewinds_without_frame = 0;
    f.copyTo(frame_);
    frame_time_ = std::chrono::steady_clock::now();
    ++frames_;
    first_.notify_all();
    if (is_file_) {  // a file at its own frame rate, not as fast as it decodes
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(1.0 / file_fps_));
      mutex_.unlock();
      std::this_thread::sleep_until(next);
      mutex_.lock();
    }
  }
}

cv::Mat Camera::latest() const {
  std::lock_guard lock(mutex_);
  if (!failure_.empty()) throw Error(where(spec_) + ": " + failure_);
  const double age = std::chrono::duration<double>(std::chrono::steady_clock::now() - frame_time_).count();
  if (age > spec_.stale_s)
    throw Error(where(spec_) + ": no new frame for " + std::to_string(age) + " s (unplugged, or the stream stalled)");
  return frame_.clone();
}

uint64_t Camera::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}

cv::Mat Camera::square(int size) { return crop_square(latest(), size); }

cv::Mat crop_square(const cv::Mat& frame, int size) {
  const int side = std::min(frame.cols, frame.rows);
  cv::Mat crop = frame(cv::Rect((frame.cols - side) / 2, (frame.rows - side) / 2, side, side));
  if (side == size) return crop.clone();
  cv::Mat out;
  cv::resize(crop, out, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  return out;
}

std::vector<uint8_t> rgb_bytes(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return std::vector<uint8_t>(rgb.data, rgb.data + rgb.total() * 3);
}

std::vector<uint8_t> jpeg_bytes(const cv::Mat& bgr, int quality) {
  std::vector<uint8_t> jpg;
  if (!cv::imencode(".jpg", bgr, jpg, {cv::IMWRITE_JPEG_QUALITY, quality})) throw Error("JPEG encoding failed");
  return jpg;
}

}  // namespace lfh::robot
