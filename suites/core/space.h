// SPDX-License-Identifier: MIT
// Spaces: boxes with bounds and per-dimension names. Observations and actions are flat float arrays.
#pragma once

#include <string>
#include <vector>

namespace osil {

struct Box {
  std::vector<float> low;
  std::vector<float> high;
  std::vector<std::string> names;  ///< One per dimension, with units, e.g. "ray_up [world units]".
  size_t dim() const { return low.size(); }
};

}  // namespace osil
