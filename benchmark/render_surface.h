// SPDX-License-Identifier: MIT
// Shared by the renderers (internal): an SVG or PNG cairo surface written atomically, the two title lines, and
// the split a demo belongs to.
#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "suites/core/demo.h"

namespace osil::render_detail {

constexpr double kTitleHeight = 40.0;  // [pixels]

/// The split holding demo `id` ("seen" when none does).
std::string split_of(const Dataset& d, int id);

/// Text at (x, y): align 0 starts it there, 0.5 centres it, 1 ends it there.
void text_at(cairo_t* cr, double x, double y, const std::string& s, double align);

/// The success-rate axis of a plot at (ox, oy), w x h pixels: grid lines and labels at 0, 0.2, ..., 1.
void success_axis(cairo_t* cr, double ox, double oy, double w, double h);

/// DDT's attention over demo steps along a rollout (paper Fig. 7) in a side x side square at (x0, y0): rows are
/// rollout steps (top to bottom), columns demo steps, darker = more weight, each row scaled to its maximum.
void attention_map(cairo_t* cr, double x0, double y0, double side, const std::vector<std::vector<float>>& rows,
                   int demo_length);

/// A drawing surface for `out` (.svg or .png; anything else is an InputError). finish() writes `out` through a
/// temporary file and a rename; a surface destroyed unfinished leaves nothing behind.
class Surface {
 public:
  Surface(const std::string& out, double width, double height);
  ~Surface();
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;
  void title(const std::string& line1, const std::string& line2);
  void finish();
  cairo_t* cr = nullptr;

 private:
  std::string out_, ext_;
  cairo_surface_t* surface_ = nullptr;
  bool finished_ = false;
};

}  // namespace osil::render_detail
