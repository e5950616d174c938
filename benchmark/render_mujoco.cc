// SPDX-License-Identifier: MIT
// Pictures of MuJoCo episodes. With cairo, the paths that matter, drawn from the simulator: the end effector and the
// object, demo (solid) and rollout (dashed), in a top view (x, y) and a side view (x, z). On request, MuJoCo's own
// view of the demo and the rollout side by side, rendered offscreen (render_scene.h), as PNG frames and an MP4.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "benchmark/render.h"
#include "benchmark/render_scene.h"
#include "benchmark/render_surface.h"
#include "benchmark/runner.h"
#include "suites/core/error.h"
#include "suites/core/rollout.h"
#include "suites/mujoco/mj_env.h"
#include "suites/mujoco/mj_suite.h"

namespace osil {
namespace {

using Track = std::vector<mujoco::TrackedPoints>;
using render_detail::Surface;

// The episode's full simulator states, one per step from the start (for the rendered view), and with `attention`
// the imitator's attention over demo steps at each step.
Track rollout(mujoco::MjEnv& env, const EpisodeSpec& spec, const Learner* learner, const Demo& demo,
              std::string& outcome, std::vector<int>& disturbed_steps, std::vector<std::vector<double>>* states,
              std::vector<std::vector<float>>* attention = nullptr) {
  Track track;
  const auto keep_state = [&] {
    if (!states) return;
    states->emplace_back(env.full_state_dim());
    env.full_state(states->back().data());
  };
  std::unique_ptr<Imitator> im;
  if (learner) {
    im = learner->imitator(demo);
    im->reset();
  }
  int steps = 0, disturbances = 0;
  const auto act = [&](const float* obs, float* action) {
    if (steps == 0) track.push_back(env.tracked()), keep_state();  // the start, after reset
    if (im) {
      im->act(obs, action);
      if (attention) {
        attention->emplace_back();
        if (!im->attention(&attention->back()))
          throw InputError("--attention: this learner's imitator has no attention to draw");
      }
    } else {  // the demo itself, replayed from its first state
      std::copy_n(demo.action(std::min(steps, demo.length - 1), env.action_space().dim()), env.action_space().dim(),
                  action);
    }
  };
  const auto after_step = [&](const float*, const float*, const StepResult& r) {
    ++steps;
    track.push_back(env.tracked());
    keep_state();
    if (r.info.disturbances > disturbances) disturbed_steps.push_back(steps);
    disturbances = r.info.disturbances;
    return im || steps < demo.length;
  };
  const EpisodeOutcome out = run_episode(env, spec, act, after_step);
  outcome = std::string(out.success    ? "success"
                        : out.unstable ? "simulator blew up"
                        : out.death    ? "failure"
                        : out.stopped  ? "end of the demo"
                                       : "time-out") +
            " after " + std::to_string(out.steps) + " steps";
  return track;
}

struct View {
  double x0, y0, w, h;  // panel in pixels
  double lo[2], hi[2];  // world bounds shown
  int ax, ay;           // world axes drawn (0 x, 1 y, 2 z)
  double px(double v) const { return x0 + (v - lo[0]) / (hi[0] - lo[0]) * w; }
  double py(double v) const { return y0 + h - (v - lo[1]) / (hi[1] - lo[1]) * h; }
};

View fit(double x0, double y0, double w, double h, int ax, int ay, const std::vector<const Track*>& tracks) {
  View v{x0, y0, w, h, {1e9, 1e9}, {-1e9, -1e9}, ax, ay};
  for (const Track* t : tracks)
    for (const auto& p : *t)
      for (const double* q : {p.effector, p.object, p.goal}) {
        v.lo[0] = std::min(v.lo[0], q[ax]), v.hi[0] = std::max(v.hi[0], q[ax]);
        v.lo[1] = std::min(v.lo[1], q[ay]), v.hi[1] = std::max(v.hi[1], q[ay]);
      }
  // Equal scale on both axes, with a 10% margin.
  const double span = std::max({v.hi[0] - v.lo[0], v.hi[1] - v.lo[1], 0.05}) * 1.2;
  const double scale = std::min(w, h) / span;
  for (int i = 0; i < 2; ++i) {
    const double c = 0.5 * (v.lo[i] + v.hi[i]), half = 0.5 * (i == 0 ? w : h) / scale;
    v.lo[i] = c - half, v.hi[i] = c + half;
  }
  return v;
}

void path(cairo_t* cr, const View& v, const Track& t, int which, bool dashed) {
  const double dash[] = {6, 4};
  cairo_set_dash(cr, dash, dashed ? 2 : 0, 0);
  for (size_t i = 0; i < t.size(); ++i) {
    const double* p = which == 0 ? t[i].effector : t[i].object;
    if (i == 0)
      cairo_move_to(cr, v.px(p[v.ax]), v.py(p[v.ay]));
    else
      cairo_line_to(cr, v.px(p[v.ax]), v.py(p[v.ay]));
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, dash, 0, 0);
}

void panel(cairo_t* cr, const View& v, const Track& demo, const Track* roll, const std::vector<int>& disturbed,
           const char* label) {
  cairo_set_source_rgb(cr, 0.97, 0.97, 0.97);
  cairo_rectangle(cr, v.x0, v.y0, v.w, v.h);
  cairo_fill(cr);
  cairo_set_line_width(cr, 2.5);
  for (int which : {0, 1}) {
    if (which == 0) cairo_set_source_rgba(cr, 0.15, 0.35, 0.9, 0.85);  // effector: blue
    if (which == 1) cairo_set_source_rgba(cr, 0.1, 0.6, 0.2, 0.85);    // object: green
    path(cr, v, demo, which, false);
    if (roll) path(cr, v, *roll, which, true);
  }
  // Goal (gold), start (black ring), disturbance events on the rollout (red crosses).
  const double* g = demo.front().goal;
  cairo_set_source_rgba(cr, 0.95, 0.7, 0.0, 0.9);
  cairo_arc(cr, v.px(g[v.ax]), v.py(g[v.ay]), 6, 0, 2 * M_PI);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_arc(cr, v.px(demo.front().effector[v.ax]), v.py(demo.front().effector[v.ay]), 5, 0, 2 * M_PI);
  cairo_stroke(cr);
  if (roll) {
    cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
    for (int s : disturbed) {
      const double* p = (*roll)[static_cast<size_t>(s)].effector;
      const double x = v.px(p[v.ax]), y = v.py(p[v.ay]);
      cairo_move_to(cr, x - 5, y - 5), cairo_line_to(cr, x + 5, y + 5);
      cairo_move_to(cr, x - 5, y + 5), cairo_line_to(cr, x + 5, y - 5);
      cairo_stroke(cr);
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 12);
  cairo_move_to(cr, v.x0 + 6, v.y0 + 16);
  cairo_show_text(cr, label);
  // A 10 cm scale bar.
  const double bar = v.px(v.lo[0] + 0.1) - v.px(v.lo[0]);
  cairo_move_to(cr, v.x0 + 10, v.y0 + v.h - 10);
  cairo_line_to(cr, v.x0 + 10 + bar, v.y0 + v.h - 10);
  cairo_stroke(cr);
  cairo_move_to(cr, v.x0 + 12 + bar, v.y0 + v.h - 6);
  cairo_show_text(cr, "10 cm");
}

void check_scene_request(const RenderRequest& req) {
  if (!req.video.empty() && std::filesystem::path(req.video).extension() != ".mp4")
    throw InputError("--video must name an .mp4 file (got '" + req.video + "')");
  if (req.scene_width < 16 || req.scene_height < 16 || req.scene_width > 4096 || req.scene_height > 4096)
    throw InputError("scene views must be 16 to 4096 pixels a side");
  for (int step : req.scene_steps)
    if (step < 0) throw InputError("--scene-frames steps must be >= 0");
}

// MuJoCo's view of the demo (left) and the rollout (right) at the requested steps and as a video; an episode that
// ended earlier holds its last frame.
void render_scenes(const mujoco::MjEnv& env, const RenderRequest& req, const std::vector<const Track*>& tracks,
                   const std::vector<std::vector<double>>& demo_states,
                   const std::vector<std::vector<double>>& roll_states) {
  const int w = req.scene_width, h = req.scene_height;
  render_scene::SceneRenderer renderer(env.model(), w, h);
  std::vector<const double*> points;
  for (const Track* t : tracks)
    for (const auto& p : *t) points.insert(points.end(), {p.effector, p.object, p.goal});
  const render_scene::CameraDef camera = render_scene::frame_points(points);
  std::unique_ptr<mjData, void (*)(mjData*)> scratch(mj_makeData(&env.model()), mj_deleteData);
  const auto view = [&](const std::vector<std::vector<double>>& states, int step, const std::string& who) {
    const size_t k = std::min(static_cast<size_t>(step), states.size() - 1);
    mujoco::set_full_state(env.model(), states[k].data(), *scratch);
    mj_forward(&env.model(), scratch.get());
    return renderer.frame(*scratch, camera, who + " step " + std::to_string(k));
  };
  const bool both = !roll_states.empty();
  const auto frame = [&](int step) {
    std::vector<uint8_t> demo_view = view(demo_states, step, "demo");
    return both ? render_scene::side_by_side(demo_view, view(roll_states, step, "rollout"), w, h) : demo_view;
  };
  const int width = both ? 2 * w : w;
  const std::filesystem::path out(req.out);
  for (int step : req.scene_steps) {
    const std::string path =
        (out.parent_path() / (out.stem().string() + "-scene-" + std::to_string(step) + ".png")).string();
    render_scene::write_png(frame(step), width, h, path);
  }
  if (!req.video.empty()) {
    const size_t steps = std::max(demo_states.size(), roll_states.size());
    const double step_s = env.model().opt.timestep * env.task().def().frame_skip;  // [s] per env step: real time
    render_scene::VideoWriter video(req.video, width, h, 1.0 / step_s);
    for (size_t t = 0; t < steps; ++t) video.add(frame(static_cast<int>(t)));
    video.finish();
  }
}

}  // namespace

std::string render_mujoco(const Suite& suite, const RenderRequest& req) {
  const Dataset& d = *req.dataset;
  const Demo& demo = d.demos[static_cast<size_t>(req.demo)];
  const std::string split = render_detail::split_of(d, demo.id);
  if (req.attention && !req.learner) throw InputError("--attention needs --learner");
  check_scene_request(req);
  std::unique_ptr<Env> env_base = suite.make_env(req.setting, d);
  auto* env = dynamic_cast<mujoco::MjEnv*>(env_base.get());
  if (auto* multi = dynamic_cast<mujoco::MultiTaskEnv*>(env_base.get())) env = &multi->task_env(demo.variant.world);
  if (!env) throw InputError("suite '" + suite.name() + "' has no MuJoCo env to draw");
  // The demo: its own first state, no start noise, no disturbance.
  EpisodeSpec demo_spec;
  demo_spec.demo = &demo;
  demo_spec.start_noise = 0;
  demo_spec.disturb = false;
  std::string demo_outcome, roll_outcome = "demo only";
  std::vector<int> none, disturbed;
  const bool scene = !req.scene_steps.empty() || !req.video.empty();
  std::vector<std::vector<double>> demo_states, roll_states;
  const Track demo_track = rollout(*env, demo_spec, nullptr, demo, demo_outcome, none, scene ? &demo_states : nullptr);
  Track roll_track;
  std::vector<std::vector<float>> attention_rows;  // rollout step x demo step
  if (req.learner) {
    EpisodeSpec spec;
    spec.demo = &demo;
    spec.seed = episode_seed(req.run_seed, req.setting, split, demo.id, req.episode);
    roll_track = rollout(*env, spec, req.learner, demo, roll_outcome, disturbed, scene ? &roll_states : nullptr,
                         req.attention ? &attention_rows : nullptr);
    roll_outcome = "rollout: " + roll_outcome + ", " + std::to_string(disturbed.size()) + " disturbance events";
  }
  const Track* roll = req.learner ? &roll_track : nullptr;
  std::vector<const Track*> all = {&demo_track};
  if (roll) all.push_back(roll);

  const double side = 460, gap = 20, top = render_detail::kTitleHeight;
  const int panels = req.attention ? 3 : 2;  // the attention map sits right of the two views
  Surface s(req.out, panels * side + (panels + 1) * gap, side + top + gap + (req.attention ? 20 : 0));
  cairo_t* cr = s.cr;
  panel(cr, fit(gap, top, side, side, 0, 1, all), demo_track, roll, disturbed, "top view (x right, y up)");
  // The side view looks along the axis the paths move least in.
  double span[2] = {0, 0};
  for (int a = 0; a < 2; ++a) {
    double lo = 1e9, hi = -1e9;
    for (const Track* t : all)
      for (const auto& p : *t)
        for (const double* q : {p.effector, p.object}) lo = std::min(lo, q[a]), hi = std::max(hi, q[a]);
    span[a] = hi - lo;
  }
  const int horizontal = span[1] > span[0] ? 1 : 0;
  panel(cr, fit(2 * gap + side, top, side, side, horizontal, 2, all), demo_track, roll, disturbed,
        horizontal ? "side view (y right, z up)" : "side view (x right, z up)");
  if (req.attention) render_detail::attention_map(cr, 3 * gap + 2 * side, top, side, attention_rows, demo.length);
  const std::string line1 = req.setting + "   demo " + std::to_string(demo.id) + " (" + split + ", " +
                            std::to_string(demo.length) + " steps)   effector blue, object green, goal gold";
  const std::string line2 = roll_outcome + "   (demo solid, rollout dashed, disturbances red x)";
  s.title(line1, line2);
  s.finish();
  if (scene) render_scenes(*env, req, all, demo_states, roll_states);
  return line1 + "  " + line2;
}

}  // namespace osil
