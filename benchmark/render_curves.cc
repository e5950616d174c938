// SPDX-License-Identifier: MIT
// Learning-curve figures (metrics/curves.h): one panel per metric, per configuration the seeds' mean on the common
// grid (thick), each seed's own curve (thin) and the band between the lowest and highest seed.
#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "benchmark/render.h"
#include "benchmark/render_surface.h"
#include "metrics/table.h"
#include "suites/core/error.h"

namespace osil {
namespace {

constexpr double kPlotW = 420, kPlotH = 280;                        // [pixels] one panel's axes
constexpr double kLeft = 52, kRight = 22, kTop = 28, kBottom = 44;  // [pixels] around the axes
constexpr double kLegendRow = 18;                                   // [pixels]

// Tableau's ten colours: distinct for the few configurations a figure compares.
constexpr double kPalette[10][3] = {{0.12, 0.47, 0.71}, {1.00, 0.50, 0.05}, {0.17, 0.63, 0.17}, {0.84, 0.15, 0.16},
                                    {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50},
                                    {0.74, 0.74, 0.13}, {0.09, 0.75, 0.81}};

// A tick step of 1, 2 or 5 times a power of ten giving about `n` intervals over [0, hi].
double tick_step(double hi, int n) {
  const double raw = hi / n, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

}  // namespace

void draw_curves(const json& curves, const std::string& out, const std::string& title) {
  const std::vector<std::string> metric_names = curves["metrics"].get<std::vector<std::string>>();
  const json& groups = curves["groups"];
  if (groups.empty()) throw InputError("no curves to draw");
  double x_max = 0;
  for (const json& g : groups)
    for (const json& r : g["runs"]) x_max = std::max(x_max, r["x"].back().get<double>());
  if (!(x_max > 0)) x_max = 1;
  const double step = tick_step(x_max, 4);

  const double panel_w = kLeft + kPlotW + kRight;
  const double width = std::max(620.0, 10 + panel_w * static_cast<double>(metric_names.size()));
  const double height =
      render_detail::kTitleHeight + kTop + kPlotH + kBottom + kLegendRow * static_cast<double>(groups.size()) + 10;
  render_detail::Surface surface(out, width, height);
  cairo_t* cr = surface.cr;
  const int smooth = curves["smooth"].get<int>();
  surface.title(
      title.empty() ? "Learning curves: held-out success against " + curves["x"].get<std::string>() : title,
      std::string("thick: mean over runs on the range all cover; thin: each run; band: lowest to highest run") +
          (smooth > 1 ? "; smoothed over " + std::to_string(smooth) + " points" : ""));

  for (size_t p = 0; p < metric_names.size(); ++p) {
    const std::string& m = metric_names[p];
    const double ox = 10 + panel_w * static_cast<double>(p) + kLeft, oy = render_detail::kTitleHeight + kTop;
    const auto px = [&](double x) { return ox + kPlotW * x / x_max; };
    const auto py = [&](double y) { return oy + kPlotH * (1.0 - y); };
    // Grid and axes.
    render_detail::success_axis(cr, ox, oy, kPlotW, kPlotH);
    for (double x = 0; x <= x_max + 1e-9 * x_max; x += step) {
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_move_to(cr, px(x), oy), cairo_line_to(cr, px(x), oy + kPlotH), cairo_stroke(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      render_detail::text_at(cr, px(x), oy + kPlotH + 15, metrics::compact_count(x), 0.5);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_rectangle(cr, ox, oy, kPlotW, kPlotH), cairo_stroke(cr);
    cairo_set_font_size(cr, 12);
    render_detail::text_at(cr, ox + kPlotW / 2, oy - 9, m, 0.5);
    render_detail::text_at(cr, ox + kPlotW / 2, oy + kPlotH + 34, curves["x"].get<std::string>(), 0.5);

    for (size_t gi = 0; gi < groups.size(); ++gi) {
      const json& g = groups[gi];
      const double* rgb = kPalette[gi % 10];
      const std::vector<double> grid = g["grid"].get<std::vector<double>>();
      const std::vector<double> mean = g["mean"][m].get<std::vector<double>>();
      cairo_new_path(cr);  // the text above leaves a current point a line would start from
      if (g["runs"].size() > 1 && grid.size() > 1) {
        const std::vector<double> lo = g["min"][m].get<std::vector<double>>(),
                                  hi = g["max"][m].get<std::vector<double>>();
        for (size_t i = 0; i < grid.size(); ++i) cairo_line_to(cr, px(grid[i]), py(hi[i]));
        for (size_t i = grid.size(); i-- > 0;) cairo_line_to(cr, px(grid[i]), py(lo[i]));
        cairo_close_path(cr);
        cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], 0.15);
        cairo_fill(cr);
      }
      cairo_set_line_width(cr, 1);
      cairo_set_source_rgba(cr, rgb[0], rgb[1], rgb[2], 0.4);
      for (const json& r : g["runs"]) {
        const std::vector<double> x = r["x"].get<std::vector<double>>(), y = r[m].get<std::vector<double>>();
        cairo_new_path(cr);
        for (size_t i = 0; i < x.size(); ++i) cairo_line_to(cr, px(x[i]), py(y[i]));
        cairo_stroke(cr);
      }
      cairo_set_line_width(cr, 2.2);
      cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
      for (size_t i = 0; i < grid.size(); ++i) cairo_line_to(cr, px(grid[i]), py(mean[i]));
      cairo_stroke(cr);
    }
  }
  // Legend.
  cairo_set_font_size(cr, 12);
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const double y = render_detail::kTitleHeight + kTop + kPlotH + kBottom + kLegendRow * (gi + 0.7);
    const double* rgb = kPalette[gi % 10];
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_set_line_width(cr, 2.2);
    cairo_move_to(cr, 10 + kLeft, y - 4), cairo_line_to(cr, 10 + kLeft + 24, y - 4), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    const size_t n = groups[gi]["runs"].size();
    render_detail::text_at(
        cr, 10 + kLeft + 32, y,
        groups[gi]["label"].get<std::string>() + "  (" + std::to_string(n) + (n == 1 ? " run)" : " runs)"), 0.0);
  }
  surface.finish();
}

}  // namespace osil
