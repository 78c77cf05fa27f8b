#include "common/video.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <atomic>
#include <cstdio>

#include "common/error.hpp"
#include "common/file_io.hpp"

namespace lfh::video {
namespace {

// H.264 (libx264 through OpenCV's FFmpeg backend, yuv420p): what every browser's <video> plays,
// unlike MPEG-4 Part 2 ('mp4v'), which Chromium and Firefox refuse.
void open_h264(cv::VideoWriter& out, const std::string& path, int fps, cv::Size size) {
  if (size.width % 2 || size.height % 2)
    throw Error("video: H.264 needs even dimensions, not " + std::to_string(size.width) + "x" +
                std::to_string(size.height) + " (" + path + ")");
  if (!out.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, size))
    throw Error("video: cannot open '" + path + "' for H.264 writing (OpenCV's FFmpeg backend with libx264)");
}

}  // namespace

void write_video(const std::string& path, const Trajectory& t, const std::vector<std::string>& captions, int fps,
                 int size) {
  cv::VideoWriter out;
  open_h264(out, path, fps, cv::Size(size, size));
  for (const auto& s : t.steps) {
    const Image& f = s.frame;
    if (f.encoding != ImageEncoding::RawRgb8 || f.data.size() != size_t{f.width} * f.height * 3u)
      throw Error("video: step frames must be raw RGB");
    cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<uint8_t*>(f.data.data()));
    cv::Mat big, bgr;
    cv::resize(rgb, big, cv::Size(size, size), 0, 0, cv::INTER_NEAREST);
    cv::cvtColor(big, bgr, cv::COLOR_RGB2BGR);
    int y = 14;
    for (const auto& c : captions) {
      cv::putText(bgr, c, {4, y}, cv::FONT_HERSHEY_SIMPLEX, 0.38, {0, 0, 0}, 3, cv::LINE_AA);
      cv::putText(bgr, c, {4, y}, cv::FONT_HERSHEY_SIMPLEX, 0.38, {255, 255, 255}, 1, cv::LINE_AA);
      y += 14;
    }
    out.write(bgr);
  }
}

std::vector<uint8_t> encode_mp4(const std::vector<Image>& frames, int fps, const std::string& scratch_dir) {
  if (frames.empty()) throw Error("video: no frames to encode");
  static std::atomic<uint64_t> counter{0};
  const std::string path =
      scratch_dir + "/lfh-frames-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".mp4";
  // The scratch file goes on every way out, a frame that fails to decode halfway included.
  struct Remove {
    const std::string& path;
    ~Remove() { std::remove(path.c_str()); }
  } remove_scratch{path};
  {
    cv::VideoWriter out;
    for (size_t i = 0; i < frames.size(); ++i) {
      const cv::Mat bgr = cv::imdecode(frames[i].data, cv::IMREAD_COLOR);
      if (bgr.empty()) throw Error("video: frame " + std::to_string(i) + " does not decode as an image");
      if (!out.isOpened()) open_h264(out, path, fps, bgr.size());
      out.write(bgr);
    }
  }
  const std::string written = read_file(path, "video");
  std::vector<uint8_t> bytes(written.begin(), written.end());
  if (bytes.empty()) throw Error("video: OpenCV wrote an empty mp4 to " + path);
  return bytes;
}

}  // namespace lfh::video
