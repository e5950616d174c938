// SPDX-License-Identifier: MIT
// MuJoCo's offscreen view (EGL on Mesa's software rasteriser): frames show the scene, are deterministic, follow the
// simulator state, and come out as PNG and MP4 files.
#include "benchmark/render_scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "suites/mujoco/mj_env.h"
#include "suites/mujoco/mj_tasks.h"

namespace osil::render_scene {
namespace {

namespace fs = std::filesystem;

double mean_abs_difference(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += std::abs(static_cast<int>(a[i]) - static_cast<int>(b[i]));
  return s / static_cast<double>(a.size());
}

TEST(SceneRenderer, FramesShowTheSceneAndFollowTheState) {
  mujoco::MjEnv env(mujoco::make_task("shelf-place"), false);
  Rng rng(1);
  env.reset_variant(env.task().sample_variant(rng), 1, false);
  SceneRenderer r(env.model(), 96, 72);
  CameraDef camera;
  camera.lookat[1] = 0.7;
  camera.lookat[2] = 0.1;
  camera.distance = 1.2;
  const std::vector<uint8_t> a = r.frame(env.data(), camera);
  ASSERT_EQ(a.size(), 96u * 72u * 3u);
  // Not a blank frame: the table, the shelf and the gripper give many distinct colours.
  std::vector<bool> seen(1 << 12, false);
  int colours = 0;
  for (size_t i = 0; i < a.size(); i += 3) {
    const int key = (a[i] >> 4) << 8 | (a[i + 1] >> 4) << 4 | (a[i + 2] >> 4);
    colours += !seen[key];
    seen[key] = true;
  }
  EXPECT_GT(colours, 10);
  EXPECT_EQ(r.frame(env.data(), camera), a);  // deterministic
  // Moving the hand 10 cm changes the picture; another camera too.
  std::vector<float> act = {1, 0, 0, -1};
  for (int t = 0; t < 10; ++t) env.step(act.data());
  EXPECT_GT(mean_abs_difference(r.frame(env.data(), camera), a), 0.05);
  CameraDef above = camera;
  above.elevation = -80;
  EXPECT_GT(mean_abs_difference(r.frame(env.data(), above), a), 1.0);

  const fs::path dir = fs::temp_directory_path() / "osil_render_scene_test";
  fs::create_directories(dir);
  const std::string png = (dir / "frame.png").string();
  write_png(side_by_side(a, a, 96, 72), 192, 72, png);
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  const std::string mp4 = (dir / "episode.mp4").string();
  {
    VideoWriter video(mp4, 96, 72, 25);
    for (int i = 0; i < 3; ++i) video.add(a);
    EXPECT_THROW(video.add(std::vector<uint8_t>(10)), std::runtime_error);  // a frame of another size
    video.finish();
  }
  EXPECT_GT(fs::file_size(mp4), 100u);
  {
    VideoWriter unfinished((dir / "unfinished.mp4").string(), 96, 72, 25);
    unfinished.add(a);
  }  // destroyed unfinished: nothing is left behind
  EXPECT_FALSE(fs::exists(dir / "unfinished.mp4"));
  for (const auto& e : fs::directory_iterator(dir))  // atomic writes leave no temporary files
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  VideoWriter empty((dir / "empty.mp4").string(), 96, 72, 25);
  EXPECT_THROW(empty.finish(), std::runtime_error);  // no frames
}

TEST(SceneRenderer, FramingCoversThePoints) {
  const double a[3] = {0, 0, 0}, b[3] = {0.4, 0.2, 0.1};
  const CameraDef c = frame_points({a, b});
  EXPECT_DOUBLE_EQ(c.lookat[0], 0.2);
  EXPECT_DOUBLE_EQ(c.lookat[1], 0.1);
  EXPECT_DOUBLE_EQ(c.distance, std::max(0.5, 2.2 * 0.4));
}

}  // namespace
}  // namespace osil::render_scene
