// SPDX-License-Identifier: MIT
#include "benchmark/render_scene.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <cairo.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

extern char** environ;

namespace osil::render_scene {
namespace {

// One EGL display and context per process: MuJoCo's renderer needs a current GL context on the rendering thread, and
// Mesa's surfaceless platform gives one without a display server (llvmpipe renders on the CPU).
struct EglContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string error;
  EglContext() {
    const auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) {
      error = "EGL has no eglGetPlatformDisplayEXT (install Mesa's EGL: libegl-mesa0)";
      return;
    }
    display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
      error = "no surfaceless EGL display (Mesa's EGL: libegl-mesa0, libgl1-mesa-dri)";
      return;
    }
    const EGLint attributes[] = {EGL_RED_SIZE,
                                 8,
                                 EGL_GREEN_SIZE,
                                 8,
                                 EGL_BLUE_SIZE,
                                 8,
                                 EGL_ALPHA_SIZE,
                                 8,
                                 EGL_DEPTH_SIZE,
                                 24,
                                 EGL_STENCIL_SIZE,
                                 8,
                                 EGL_SURFACE_TYPE,
                                 EGL_PBUFFER_BIT,
                                 EGL_RENDERABLE_TYPE,
                                 EGL_OPENGL_BIT,
                                 EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    eglChooseConfig(display, attributes, &config, 1, &configs);
    if (!eglBindAPI(EGL_OPENGL_API)) {
      error = "EGL cannot bind desktop OpenGL";
      return;
    }
    context = eglCreateContext(display, configs > 0 ? config : nullptr, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) {
      error = "no EGL OpenGL context";
      return;
    }
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) error = "EGL context cannot be made current";
  }
  static const EglContext& instance() {
    static EglContext egl;
    return egl;
  }
};

}  // namespace

struct SceneRenderer::Gl {
  mjModel* model = nullptr;
  mjvScene scene;
  mjvOption option;
  mjrContext context;
  ~Gl() {
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
    if (model) mj_deleteModel(model);
  }
};

CameraDef frame_points(const std::vector<const double*>& points) {
  CameraDef c;
  if (points.empty()) return c;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const double* p : points)
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], p[i]), hi[i] = std::max(hi[i], p[i]);
  double extent = 0;
  for (int i = 0; i < 3; ++i) {
    c.lookat[i] = 0.5 * (lo[i] + hi[i]);
    extent = std::max(extent, hi[i] - lo[i]);
  }
  c.distance = std::max(0.5, 2.2 * extent);
  return c;
}

SceneRenderer::SceneRenderer(const mjModel& model, int width, int height)
    : gl_(std::make_unique<Gl>()), width_(width), height_(height) {
  const EglContext& egl = EglContext::instance();
  if (!egl.error.empty()) throw std::runtime_error("offscreen rendering: " + egl.error);
  Gl& g = *gl_;
  mjv_defaultScene(&g.scene);
  mjv_defaultOption(&g.option);
  mjr_defaultContext(&g.context);
  g.model = mj_copyModel(nullptr, &model);
  g.model->vis.global.offwidth = width;
  g.model->vis.global.offheight = height;
  // The task models carry no lights: a brighter headlight than MuJoCo's default shows their primitive geoms.
  for (int i = 0; i < 3; ++i) {
    g.model->vis.headlight.ambient[i] = 0.45f;
    g.model->vis.headlight.diffuse[i] = 0.6f;
    g.model->vis.headlight.specular[i] = 0.2f;
  }
  mjv_makeScene(g.model, &g.scene, 4000);
  mjr_makeContext(g.model, &g.context, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &g.context);
  if (g.context.currentBuffer != mjFB_OFFSCREEN || g.context.offWidth < width || g.context.offHeight < height)
    throw std::runtime_error("offscreen rendering: MuJoCo has no offscreen buffer of " + std::to_string(width) + " x " +
                             std::to_string(height));
}

SceneRenderer::~SceneRenderer() = default;

std::vector<uint8_t> SceneRenderer::frame(const mjData& data, const CameraDef& c, const std::string& label) {
  Gl& g = *gl_;
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  for (int i = 0; i < 3; ++i) camera.lookat[i] = c.lookat[i];
  camera.distance = c.distance;
  camera.azimuth = c.azimuth;
  camera.elevation = c.elevation;
  mjv_updateScene(g.model, const_cast<mjData*>(&data), &g.option, nullptr, &camera, mjCAT_ALL, &g.scene);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &g.scene, &g.context);
  if (!label.empty()) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label.c_str(), nullptr, &g.context);
  std::vector<uint8_t> bottom_up(static_cast<size_t>(width_) * height_ * 3), rgb(bottom_up.size());
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &g.context);
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y)
    std::copy_n(bottom_up.data() + static_cast<size_t>(height_ - 1 - y) * row, row, rgb.data() + y * row);
  return rgb;
}

std::vector<uint8_t> side_by_side(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, int width, int height) {
  std::vector<uint8_t> out(static_cast<size_t>(2 * width) * height * 3);
  const size_t row = static_cast<size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    std::copy_n(a.data() + y * row, row, out.data() + 2 * y * row);
    std::copy_n(b.data() + y * row, row, out.data() + (2 * y + 1) * row);
  }
  return out;
}

void write_png(const std::vector<uint8_t>& rgb, int width, int height, const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_surface_flush(s);
  unsigned char* px = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint8_t* p = rgb.data() + (static_cast<size_t>(y) * width + x) * 3;
      auto* q = reinterpret_cast<uint32_t*>(px + y * stride) + x;
      *q = (uint32_t{p[0]} << 16) | (uint32_t{p[1]} << 8) | p[2];
    }
  cairo_surface_mark_dirty(s);
  const std::string tmp = path + ".tmp" + std::to_string(getpid()) + ".png";
  const cairo_status_t status = cairo_surface_write_to_png(s, tmp.c_str());
  cairo_surface_destroy(s);
  if (status != CAIRO_STATUS_SUCCESS) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("cannot write " + path + ": " + cairo_status_to_string(status));
  }
  std::filesystem::rename(tmp, path);
}

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps)
    : path_(path),
      tmp_(path + ".tmp" + std::to_string(getpid()) + ".mp4"),
      frame_bytes_(static_cast<size_t>(width) * height * 3) {
  char fps_text[32];
  std::snprintf(fps_text, sizeof fps_text, "%g", fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  // Raw RGB on ffmpeg's stdin; even sizes for yuv420p; -loglevel error keeps it quiet unless it fails.
  std::vector<std::string> args = {
      "ffmpeg",   "-loglevel", "error", "-y",      "-f", "rawvideo", "-pix_fmt", "rgb24",
      "-s",       size,        "-r",    fps_text,  "-i", "-",        "-vf",      "scale=trunc(iw/2)*2:trunc(ih/2)*2",
      "-pix_fmt", "yuv420p",   "-c:v",  "libx264", tmp_};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("cannot open a pipe to ffmpeg for " + path);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (spawned != 0) {
    close(fds[1]);
    throw std::runtime_error("cannot run ffmpeg for " + path + " (install it: scripts/install-deps.sh)");
  }
  fd_ = fds[1];
  pid_ = pid;
}

void VideoWriter::add(const std::vector<uint8_t>& rgb) {
  if (rgb.size() != frame_bytes_) throw std::runtime_error("a video frame of the wrong size for " + path_);
  // A failing ffmpeg closes its end early: ignore SIGPIPE while writing, so that is an error here, not a kill.
  void (*previous)(int) = std::signal(SIGPIPE, SIG_IGN);
  size_t done = 0;
  while (ok_ && done < rgb.size()) {
    const ssize_t n = write(fd_, rgb.data() + done, rgb.size() - done);
    if (n <= 0)
      ok_ = false;
    else
      done += static_cast<size_t>(n);
  }
  std::signal(SIGPIPE, previous);
  if (!ok_) throw std::runtime_error("ffmpeg stopped reading frames for " + path_);
  ++frames_;
}

int VideoWriter::wait_ffmpeg() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  int status = 0;
  if (pid_ > 0) waitpid(static_cast<pid_t>(pid_), &status, 0);
  pid_ = 0;
  return status;
}

void VideoWriter::finish() {
  const int status = wait_ffmpeg();
  if (frames_ == 0 || !ok_ || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(tmp_);
    throw std::runtime_error(frames_ == 0 ? "no frames for " + path_ : "ffmpeg failed writing " + path_);
  }
  std::filesystem::rename(tmp_, path_);
  tmp_.clear();
}

VideoWriter::~VideoWriter() {
  if (pid_ > 0) wait_ffmpeg();
  if (!tmp_.empty()) {
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

}  // namespace osil::render_scene
