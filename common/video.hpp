// Rollout videos: H.264 mp4 through OpenCV's FFmpeg backend (libx264), frames scaled up and
// captioned; browsers play them.
#pragma once

#include <string>
#include <vector>

#include "common/messages.hpp"

namespace lfh::video {

// Writes the policy frames of `t` (RGB, raw) as an mp4 at `fps`, scaled to `size` pixels, with
// each caption line drawn at the top. Throws lfh::Error when the file cannot be written.
void write_video(const std::string& path, const Trajectory& t, const std::vector<std::string>& captions, int fps = 10,
                 int size = 256);

// The bytes of an mp4 of JPEG frames (a trajectory's relabeler frames) at `fps`: what a VLM gets
// as one video part. `scratch_dir` holds the temporary file OpenCV writes. Throws lfh::Error for
// a frame that does not decode.
std::vector<uint8_t> encode_mp4(const std::vector<Image>& jpeg_frames, int fps, const std::string& scratch_dir);

}  // namespace lfh::video
