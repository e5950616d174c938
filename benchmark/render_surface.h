// SPDX-License-Identifier: MIT
// Shared by the renderers (internal): an SVG or PNG cairo surface written atomically, the two title lines, and
// the split a demo belongs to.
#pragma once

#include <cairo.h>

#include <string>

#include "suites/core/demo.h"

namespace osil::render_detail {

constexpr double kTitleHeight = 40.0;  // [pixels]

/// The split holding demo `id` ("seen" when none does).
std::string split_of(const Dataset& d, int id);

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
