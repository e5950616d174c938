// SPDX-License-Identifier: MIT
#include "metrics/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace osil::metrics {
namespace {

size_t width(const std::string& s) {
  size_t n = 0;  // code points, not bytes
  for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
  return n;
}

}  // namespace

std::string format_table(const std::vector<std::vector<std::string>>& t, bool md) {
  if (t.empty()) return "";
  std::vector<size_t> w(t[0].size(), 0);
  for (const auto& r : t)
    for (size_t i = 0; i < r.size() && i < w.size(); ++i) w[i] = std::max(w[i], width(r[i]));
  std::ostringstream out;
  for (size_t ri = 0; ri < t.size(); ++ri) {
    const auto& r = t[ri];
    if (md) out << "|";
    for (size_t i = 0; i < r.size(); ++i)
      out << (md ? " " : (i ? "  " : "")) << r[i] << std::string(w[i] - width(r[i]), ' ') << (md ? " |" : "");
    out << "\n";
    if (ri == 0) {
      if (md) {
        out << "|";
        for (size_t i = 0; i < r.size(); ++i) out << std::string(w[i] + 2, '-') << "|";
      } else {
        size_t total = 0;
        for (size_t i = 0; i < w.size(); ++i) total += w[i] + (i ? 2 : 0);
        out << std::string(total, '-');
      }
      out << "\n";
    }
  }
  return out.str();
}

std::string fixed(double x, int digits, bool sign) {
  char buf[32];
  std::snprintf(buf, sizeof buf, sign ? "%+.*f" : "%.*f", digits, x);
  return buf;
}

std::string compact_count(double x) {
  const double a = std::fabs(x);
  // One decimal below 10 units of k or M, unless whole: 2.5k, 1.6M, 2M, 200k.
  if (a >= 1e6) return fixed(x / 1e6, a >= 1e7 || std::fmod(a, 1e6) == 0 ? 0 : 1) + "M";
  if (a >= 1e3) return fixed(x / 1e3, a >= 1e4 || std::fmod(a, 1e3) == 0 ? 0 : 1) + "k";
  return fixed(x, 0);
}

}  // namespace osil::metrics
