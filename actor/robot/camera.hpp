// The lab's cameras through OpenCV's VideoCapture: a device index ("0"), a stream URL
// (rtsp://, http://) or a video file (played in a loop, for tests and rehearsals). A thread per
// camera keeps the newest frame, so a decision never waits on a device, and a camera that stops
// delivering is an error naming it within `stale_s`, never a hang.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

namespace cv {
class VideoCapture;
}

namespace lfh::robot {

// A square picture of what one camera sees: an OpenCV camera (below) or a simulated one
// (sim_robot.hpp). Frames are BGR, size x size.
class View {
 public:
  virtual ~View() = default;
  virtual std::string name() const = 0;
  // Throws lfh::Error naming the camera when it has no current frame.
  virtual cv::Mat square(int size) = 0;
};

struct CameraSpec {
  std::string name;      // "wrist", "third_person"
  std::string source;    // device index, URL or file path
  double stale_s = 2.0;  // no new frame for this long: lfh::Error
  double open_timeout_s = 5.0;
};

class Camera : public View {
 public:
  // Opens the source and waits for its first frame; throws lfh::Error naming the camera and
  // source when it cannot be opened or gives no frame within open_timeout_s.
  explicit Camera(CameraSpec spec);
  ~Camera();
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;

  // The newest frame (BGR), copied; throws lfh::Error when it is older than stale_s (unplugged,
  // stream down) or the device reported an end.
  cv::Mat latest() const;
  // latest(), centre-cropped to a square and resized.
  cv::Mat square(int size) override;
  std::string name() const override { return spec_.name; }
  const CameraSpec& spec() const { return spec_; }
  uint64_t frames() const;

 private:
  void run();
  CameraSpec spec_;
  std::unique_ptr<cv::VideoCapture> capture_;
  bool is_file_ = false;
  double file_fps_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable first_;
  cv::Mat frame_;
  std::chrono::steady_clock::time_point frame_time_;
  uint64_t frames_ = 0;
  std::string failure_;
  bool stopping_ = false;
  std::thread thread_;
};

// `frame` (BGR, any size) centre-cropped to a square and resized to size x size.
cv::Mat crop_square(const cv::Mat& frame, int size);
// A BGR frame as RGB bytes, top row first (a policy frame), and as JPEG bytes (a relabeler frame).
std::vector<uint8_t> rgb_bytes(const cv::Mat& bgr);
std::vector<uint8_t> jpeg_bytes(const cv::Mat& bgr, int quality);

}  // namespace lfh::robot
