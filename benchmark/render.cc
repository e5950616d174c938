// SPDX-License-Identifier: MIT
#include "benchmark/render.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "benchmark/render_surface.h"
#include "benchmark/runner.h"
#include "metrics/table.h"
#include "suites/core/error.h"
#include "suites/core/io.h"
#include "suites/core/rollout.h"
#include "suites/mujoco/mj_suite.h"
#include "suites/vpam/vpam_env.h"

namespace osil {
namespace {

constexpr double kPixelsPerUnit = 24.0;
constexpr double kMargin = 1.0;  // [world units]
constexpr double kTitle = render_detail::kTitleHeight;

struct Canvas {
  double size = (2 * vpam::Maze::kHalf + 2 * kMargin) * kPixelsPerUnit;
  double px(double x) const { return (x + vpam::Maze::kHalf + kMargin) * kPixelsPerUnit; }
  double py(double y) const { return kTitle + (vpam::Maze::kHalf + kMargin - y) * kPixelsPerUnit; }
};

void polyline(cairo_t* cr, const Canvas& cv, const std::vector<std::pair<double, double>>& pts) {
  for (size_t i = 0; i < pts.size(); ++i) {
    if (i == 0)
      cairo_move_to(cr, cv.px(pts[i].first), cv.py(pts[i].second));
    else
      cairo_line_to(cr, cv.px(pts[i].first), cv.py(pts[i].second));
  }
  cairo_stroke(cr);
}

}  // namespace

namespace render_detail {

std::string split_of(const Dataset& d, int id) {
  for (const auto& [name, ids] : d.splits)
    for (int i : ids)
      if (i == id) return name;
  return "seen";
}

Surface::Surface(const std::string& out, double width, double height)
    : out_(out), ext_(std::filesystem::path(out).extension().string()) {
  if (ext_ != ".svg" && ext_ != ".png") throw InputError("--out '" + out + "' must end in .svg or .png");
  surface_ = ext_ == ".svg"
                 ? cairo_svg_surface_create((out + ".tmp").c_str(), width, height)
                 : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, static_cast<int>(width), static_cast<int>(height));
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    std::filesystem::remove(out + ".tmp");
    throw InputError("cannot create '" + out + "': " + why);
  }
  cr = cairo_create(surface_);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Surface::~Surface() {
  if (finished_) return;
  if (cr) cairo_destroy(cr);
  cairo_surface_finish(surface_);
  cairo_surface_destroy(surface_);
  std::error_code ignored;
  std::filesystem::remove(out_ + ".tmp", ignored);
}

void text_at(cairo_t* cr, double x, double y, const std::string& s, double align) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align * e.x_advance, y);
  cairo_show_text(cr, s.c_str());
}

void success_axis(cairo_t* cr, double ox, double oy, double w, double h) {
  cairo_set_line_width(cr, 1);
  cairo_set_font_size(cr, 11);
  for (int i = 0; i <= 5; ++i) {
    const double y = oy + h * (1.0 - i / 5.0);
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, ox, y), cairo_line_to(cr, ox + w, y), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text_at(cr, ox - 6, y + 4, metrics::fixed(i / 5.0, 1), 1.0);
  }
}

void Surface::title(const std::string& line1, const std::string& line2) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 13);
  cairo_move_to(cr, 10, 16);
  cairo_show_text(cr, line1.c_str());
  cairo_move_to(cr, 10, 32);
  cairo_show_text(cr, line2.c_str());
}

void Surface::finish() {
  cairo_destroy(cr);
  cr = nullptr;
  cairo_status_t status = CAIRO_STATUS_SUCCESS;
  if (ext_ == ".png") status = cairo_surface_write_to_png(surface_, (out_ + ".tmp").c_str());
  cairo_surface_finish(surface_);
  if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_status(surface_);
  cairo_surface_destroy(surface_);
  finished_ = true;
  if (status != CAIRO_STATUS_SUCCESS) {
    std::filesystem::remove(out_ + ".tmp");
    throw InputError("cannot write '" + out_ + "': " + cairo_status_to_string(status));
  }
  std::filesystem::rename(out_ + ".tmp", out_);  // atomic, like every other write
}

void attention_map(cairo_t* cr, double x0, double y0, double side, const std::vector<std::vector<float>>& rows,
                   int demo_length) {
  if (rows.empty()) return;
  const double cw = side / demo_length, ch = side / static_cast<double>(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    float mx = 1e-9f;
    for (float v : rows[r]) mx = std::max(mx, v);
    for (size_t c = 0; c < rows[r].size(); ++c) {
      const double v = rows[r][c] / mx;
      cairo_set_source_rgb(cr, 1 - 0.85 * v, 1 - 0.85 * v, 1 - 0.4 * v);
      cairo_rectangle(cr, x0 + c * cw, y0 + r * ch, cw + 0.5, ch + 0.5);
      cairo_fill(cr);
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, y0, side, side);
  cairo_stroke(cr);
  cairo_set_font_size(cr, 12);
  cairo_move_to(cr, x0, y0 + side + 18);
  cairo_show_text(cr, "demo step ->   (rows: rollout steps; each row scaled to its maximum)");
}

}  // namespace render_detail

std::string render(const Suite& suite, const RenderRequest& req) {
  const Dataset& d = *req.dataset;
  if (req.demo < 0 || req.demo >= static_cast<int>(d.demos.size()))
    throw InputError("--demo " + std::to_string(req.demo) + " is outside the dataset's 0.." +
                     std::to_string(d.demos.size() - 1));
  const bool mujoco = dynamic_cast<const mujoco::MjSuite*>(&suite) != nullptr;
  if (!mujoco && (!req.scene_steps.empty() || !req.video.empty()))
    throw InputError(
        "--scene-frames and --video render MuJoCo scenes: the gymnasium, metaworld and manipulation "
        "suites only");
  if (suite.name() == "vpam") return render_vpam(suite, req);
  if (!req.q_probe.empty()) throw InputError("--q-probe is written for the vpam suite only");
  if (mujoco) return render_mujoco(suite, req);
  throw InputError("render does not know how to draw suite '" + suite.name() + "'");
}

std::string render_vpam(const Suite& suite, const RenderRequest& req) {
  const Dataset& d = *req.dataset;
  const std::string ext = std::filesystem::path(req.out).extension().string();
  if (ext != ".svg" && ext != ".png") throw InputError("--out '" + req.out + "' must end in .svg or .png");
  const Demo& demo = d.demos[static_cast<size_t>(req.demo)];
  const std::string split = render_detail::split_of(d, demo.id);

  std::unique_ptr<Env> env_base = suite.make_env(req.setting, d);
  auto* env = dynamic_cast<vpam::VpamEnv*>(env_base.get());
  EpisodeSpec spec;
  spec.demo = &demo;
  spec.seed = episode_seed(req.run_seed, req.setting, split, demo.id, req.episode);
  std::vector<std::pair<double, double>> rollout;
  std::string outcome = "demo only";
  double ray_x = demo.sim_states[0], ray_y = demo.sim_states[1];
  if (!req.learner) {
    const int k = std::clamp(req.ray_step, 0, demo.length - 1);
    ray_x = demo.sim_states[2 * k];
    ray_y = demo.sim_states[2 * k + 1];
  }
  // Rays at the chosen step need the world with this episode's obstacles, so they are cast during the rollout.
  std::vector<std::vector<float>> attention_rows;  // rollout step x demo step
  if (req.attention && !req.learner) throw InputError("--attention needs --learner");
  std::vector<float> rays(8);
  const vpam::VpamConfig& cfg = env->config();
  if (!req.q_probe.empty() && !req.learner) throw InputError("--q-probe needs --learner");
  std::unique_ptr<StepProbe> probe;
  std::string probe_csv;
  if (!req.q_probe.empty()) {
    probe = req.learner->step_probe(demo, env->observation_space());
    if (!probe) throw InputError("--q-probe: this learner has no step diagnostics");
    probe_csv = probe->header() + "\n";
  }
  if (req.learner) {
    std::unique_ptr<Imitator> im = req.learner->imitator(demo);
    im->reset();
    int steps = 0;
    const auto act = [&](const float* obs, float* action) {
      if (steps == 0) {  // the start, after reset
        rollout.push_back({env->x(), env->y()});
        ray_x = env->x();
        ray_y = env->y();
        env->world().rays(ray_x, ray_y, cfg.ray_length, cfg.diagonal_length(), rays.data());
      }
      im->act(obs, action);
      if (probe) {
        double sim[2];
        env->sim_state(sim);
        probe_csv += probe->row(steps, obs, action, sim) + "\n";
      }
      if (req.attention) {
        std::vector<float> w;
        if (!im->attention(&w)) throw InputError("--attention: this learner's imitator has no attention to draw");
        attention_rows.push_back(w);
      }
    };
    const auto after_step = [&](const float*, const float*, const StepResult&) {
      ++steps;
      rollout.push_back({env->x(), env->y()});
      if (steps == req.ray_step) {
        ray_x = env->x();
        ray_y = env->y();
        env->world().rays(ray_x, ray_y, cfg.ray_length, cfg.diagonal_length(), rays.data());
      }
      return true;
    };
    const EpisodeOutcome out = run_episode(*env, spec, act, after_step);
    outcome = std::string(out.success ? "success"
                          : out.death ? "death"
                                      : "timeout") +
              " after " + std::to_string(out.steps) + " steps";
    if (probe) write_file_atomic(req.q_probe, probe_csv);
  } else {
    env->reset(spec);  // the episode's world (obstacles), drawn with the demo
    rollout.push_back({env->x(), env->y()});
    env->world().rays(ray_x, ray_y, cfg.ray_length, cfg.diagonal_length(), rays.data());
  }

  Canvas cv;
  const double panel = req.attention ? cv.size : 0.0;  // the attention map sits right of the maze
  const double w = cv.size + panel, h = cv.size + kTitle;
  render_detail::Surface surface(req.out, w, h);
  cairo_t* cr = surface.cr;
  // Obstacles.
  cairo_set_source_rgba(cr, 0.85, 0.35, 0.1, 0.85);
  for (const vpam::Rect& r : env->world().obstacles()) {
    cairo_rectangle(cr, cv.px(r.cx - r.hx), cv.py(r.cy + r.hy), 2 * r.hx * kPixelsPerUnit, 2 * r.hy * kPixelsPerUnit);
    cairo_fill(cr);
  }
  // Walls.
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 2.5);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  for (const vpam::Segment& s : env->world().walls()) {
    cairo_move_to(cr, cv.px(s.x0), cv.py(s.y0));
    cairo_line_to(cr, cv.px(s.x1), cv.py(s.y1));
    cairo_stroke(cr);
  }
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  // Demo path (blue) with its states as dots.
  std::vector<std::pair<double, double>> demo_pts;
  for (int t = 0; t < demo.length; ++t) demo_pts.push_back({demo.sim_states[2 * t], demo.sim_states[2 * t + 1]});
  demo_pts.push_back({demo.variant.params[0], demo.variant.params[1]});
  cairo_set_source_rgba(cr, 0.15, 0.35, 0.9, 0.8);
  cairo_set_line_width(cr, 3);
  polyline(cr, cv, demo_pts);
  for (const auto& p : demo_pts) {
    cairo_arc(cr, cv.px(p.first), cv.py(p.second), 2.5, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  // Rays (grey) at the chosen step.
  cairo_set_source_rgba(cr, 0.45, 0.45, 0.45, 0.9);
  cairo_set_line_width(cr, 1.2);
  for (int r = 0; r < vpam::kNumRays; ++r) {
    const double dx = vpam::kRayDir[r][0], dy = vpam::kRayDir[r][1];
    const double n = std::hypot(dx, dy);
    cairo_move_to(cr, cv.px(ray_x), cv.py(ray_y));
    cairo_line_to(cr, cv.px(ray_x + dx / n * rays[r]), cv.py(ray_y + dy / n * rays[r]));
    cairo_stroke(cr);
    cairo_arc(cr, cv.px(ray_x + dx / n * rays[r]), cv.py(ray_y + dy / n * rays[r]), 2, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  // Rollout (red).
  if (req.learner) {
    cairo_set_source_rgba(cr, 0.85, 0.1, 0.1, 0.9);
    cairo_set_line_width(cr, 2);
    polyline(cr, cv, rollout);
  }
  // Start (green) and goal (gold disc of the success radius).
  cairo_set_source_rgb(cr, 0.1, 0.65, 0.2);
  cairo_arc(cr, cv.px(demo.sim_states[0]), cv.py(demo.sim_states[1]), 6, 0, 2 * M_PI);
  cairo_fill(cr);
  cairo_set_source_rgba(cr, 0.95, 0.7, 0.0, 0.7);
  cairo_arc(cr, cv.px(demo.variant.params[0]), cv.py(demo.variant.params[1]), cfg.goal_radius * kPixelsPerUnit, 0,
            2 * M_PI);
  cairo_fill(cr);
  if (req.attention && !attention_rows.empty())
    render_detail::attention_map(cr, cv.size + 40, kTitle + 30, cv.size - 80, attention_rows, demo.length);
  // Title.
  const std::string line1 = req.setting + "   demo " + std::to_string(demo.id) + " (" + split + ", " +
                            std::to_string(demo.length) + " steps)";
  const std::string line2 = std::string(req.learner ? "rollout: " + outcome : outcome) + "   obstacles " +
                            std::to_string(env->disturbances()) + "   rays at step " + std::to_string(req.ray_step);
  const std::string title = line1 + "  " + line2;
  surface.title(line1, line2);
  surface.finish();
  return title;
}

}  // namespace osil
