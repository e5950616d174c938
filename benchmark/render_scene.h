// SPDX-License-Identifier: MIT
// MuJoCo's own view of a scene, rendered offscreen without a display or GPU: an EGL context on Mesa's software
// rasteriser (surfaceless platform) and MuJoCo's mjr_ renderer into its offscreen buffer. Frames are RGB, 8 bits
// per channel, top row first.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace osil::render_scene {

/// Where the camera looks from [m, degrees]: MuJoCo's free camera.
struct CameraDef {
  double lookat[3] = {0, 0, 0};
  double distance = 1.0;
  double azimuth = 120;
  double elevation = -30;
};

/// A camera that frames the points (the effector, object and goal paths) from above and to the side.
CameraDef frame_points(const std::vector<const double*>& points);

class SceneRenderer {
 public:
  /// Renders `model` (copied: the offscreen size and lighting are set on the copy) at width x height pixels. Throws
  /// std::runtime_error naming what failed (no EGL display, no context, no offscreen buffer).
  SceneRenderer(const mjModel& model, int width, int height);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// The scene of `data` (positions must be current: mj_kinematics or a step) seen from `camera`, with `label` drawn
  /// in its top-left corner.
  std::vector<uint8_t> frame(const mjData& data, const CameraDef& camera, const std::string& label = "");
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
};

/// Writes an RGB frame as a PNG (atomically, through a temporary file).
void write_png(const std::vector<uint8_t>& rgb, int width, int height, const std::string& path);

/// Places frames side by side (same height): [a | b].
std::vector<uint8_t> side_by_side(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int width, int height);

/// Encodes RGB frames as an H.264 MP4 with Debian's ffmpeg, streamed as they come (a long side-by-side episode
/// would not fit in memory as a whole). finish() renames the temporary file to `path`; a writer destroyed
/// unfinished removes it. Throws std::runtime_error when ffmpeg is missing or fails.
class VideoWriter {
 public:
  VideoWriter(const std::string& path, int width, int height, double fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void add(const std::vector<uint8_t>& rgb);
  void finish();

 private:
  int wait_ffmpeg();
  std::string path_, tmp_;
  size_t frame_bytes_;
  int fd_ = -1;
  long pid_ = 0;
  int frames_ = 0;
  bool ok_ = true;
};

}  // namespace osil::render_scene
