// SPDX-License-Identifier: MIT
#include "metrics/curves.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "metrics/table.h"
#include "suites/core/error.h"

namespace osil::metrics {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSuffix = ".curve.jsonl";
constexpr const char* kCkptSuffix = ".ckpt.curve.jsonl";  // the live checkpoint's curve, while a run trains

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "seed_3.ckpt.curve.jsonl" -> "seed_3"
std::string run_name(const std::string& file) {
  if (ends_with(file, kCkptSuffix)) return file.substr(0, file.size() - std::string(kCkptSuffix).size());
  return file.substr(0, file.size() - std::string(kSuffix).size());
}

// The seed in "seed_<k>", or -1.
int64_t seed_of(const std::string& name) {
  if (name.rfind("seed_", 0) != 0 || name.size() == 5) return -1;
  int64_t k = 0;
  for (size_t i = 5; i < name.size(); ++i) {
    if (name[i] < '0' || name[i] > '9') return -1;
    k = 10 * k + (name[i] - '0');
  }
  return k;
}

struct RunCurve {
  std::string path;
  int64_t seed = -1;
  std::vector<double> x;
  std::map<std::string, std::vector<double>> y;  // metric -> values, one per point
};

RunCurve read_curve(const std::string& path, const CurveDef& def) {
  RunCurve c;
  c.path = path;
  c.seed = seed_of(run_name(fs::path(path).filename().string()));
  std::istringstream in(read_file(path));
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = "'" + path + "' line " + std::to_string(n);
    json p;
    try {
      p = json::parse(line);
    } catch (const json::exception& e) {
      throw InputError(where + " is not JSON: " + e.what());
    }
    const auto number = [&](const std::string& key) {
      if (!p.is_object() || !p.contains(key) || !p[key].is_number())
        throw InputError(where + " has no number '" + key + "'");
      const double v = p[key].get<double>();
      if (!std::isfinite(v)) throw InputError(where + ": '" + key + "' is not finite");
      return v;
    };
    const double x = number(def.x);
    if (!c.x.empty() && x < c.x.back())
      throw InputError(where + ": '" + def.x + "' decreases (" + fixed(x, 0) + " after " + fixed(c.x.back(), 0) + ")");
    c.x.push_back(x);
    for (const std::string& m : def.metrics) c.y[m].push_back(number(m));
  }
  if (c.x.empty()) throw InputError("'" + path + "' holds no curve points");
  if (def.smooth > 1)
    for (auto& [m, v] : c.y) {
      std::vector<double> s(v.size());
      double sum = 0;
      for (size_t i = 0; i < v.size(); ++i) {
        sum += v[i];
        if (i >= static_cast<size_t>(def.smooth)) sum -= v[i - static_cast<size_t>(def.smooth)];
        s[i] = sum / static_cast<double>(std::min(i + 1, static_cast<size_t>(def.smooth)));
      }
      v = std::move(s);
    }
  return c;
}

// y(at) by linear interpolation between the logged points, constant beyond the ends.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const size_t i = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());  // x[i-1] <= at < x[i]
  const double w = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

// Curve files under one input, by the folder they sit in (relative to the input), run files before live ones.
std::map<std::string, std::vector<std::string>> find_curves(const std::string& input, bool finished_only) {
  std::map<std::string, std::vector<std::string>> by_cell;
  std::error_code ec;
  if (fs::is_directory(input, ec)) {
    std::map<std::string, std::map<std::string, std::string>> found;  // cell -> run name -> file
    for (auto it = fs::recursive_directory_iterator(input, ec); !ec && it != fs::recursive_directory_iterator(); ++it) {
      const std::string name = it->path().filename().string();
      if (!it->is_regular_file() || !ends_with(name, kSuffix)) continue;
      if (finished_only && ends_with(name, kCkptSuffix)) continue;
      std::string cell = fs::relative(it->path().parent_path(), input, ec).generic_string();
      if (cell.empty() || cell == ".") cell = "";
      auto& slot = found[cell][run_name(name)];
      // A finished run keeps <run>.curve.jsonl beside its checkpoint's copy: take the run's.
      if (slot.empty() || ends_with(slot, kCkptSuffix)) slot = it->path().string();
    }
    if (ec) throw InputError("cannot read folder '" + input + "': " + ec.message());
    for (auto& [cell, runs] : found)
      for (auto& [name, file] : runs) by_cell[cell].push_back(file);
  } else if (fs::exists(input, ec)) {
    by_cell[""].push_back(input);
  } else {
    throw InputError("'" + input + "' does not exist (expected a run folder or a .curve.jsonl file)");
  }
  if (by_cell.empty())
    throw InputError("no learning curves (*" + std::string(kSuffix) + ") under '" + input +
                     "': only trainable learners log them (DDT)");
  return by_cell;
}

}  // namespace

json build_curves(const std::vector<CurveInput>& inputs, const CurveDef& def) {
  if (def.x != "env_steps" && def.x != "updates") throw InputError("--x '" + def.x + "' must be env_steps or updates");
  if (def.grid < 2) throw InputError("--grid must be at least 2");
  if (def.smooth < 1) throw InputError("--smooth must be at least 1");
  if (def.metrics.empty()) throw InputError("no metric to plot");
  if (inputs.empty()) throw InputError("no input: give run folders or .curve.jsonl files");
  struct Group {
    const CurveInput* input;
    std::string cell;
    bool named_cell;  // the input holds several cells: the label names this one
    std::vector<RunCurve> runs;
  };
  std::vector<Group> read;
  for (const CurveInput& in : inputs) {
    const auto cells = find_curves(in.path, def.finished_only);
    for (const auto& [cell, files] : cells) {
      Group g{&in, cell, cells.size() > 1 && !cell.empty(), {}};
      for (const std::string& f : files) g.runs.push_back(read_curve(f, def));
      read.push_back(std::move(g));
    }
  }
  // The x range a group's runs all cover (def.shared_range: that all runs of all groups cover).
  const auto covered = [](const std::vector<const RunCurve*>& runs) {
    double lo = -HUGE_VAL, hi = HUGE_VAL;
    for (const RunCurve* r : runs) lo = std::max(lo, r->x.front()), hi = std::min(hi, r->x.back());
    return std::make_pair(lo, hi);
  };
  std::vector<const RunCurve*> all;
  for (const Group& g : read)
    for (const RunCurve& r : g.runs) all.push_back(&r);
  const auto shared = covered(all);
  json groups = json::array();
  for (const Group& grp : read) {
    const CurveInput& in = *grp.input;
    const std::vector<RunCurve>& runs = grp.runs;
    std::vector<const RunCurve*> mine;
    for (const RunCurve& r : runs) mine.push_back(&r);
    const auto [lo, hi] = def.shared_range ? shared : covered(mine);
    std::vector<double> grid;
    if (hi > lo)
      for (int i = 0; i < def.grid; ++i) grid.push_back(lo + (hi - lo) * i / (def.grid - 1));
    else
      grid.push_back(lo);  // the runs' ranges do not overlap: one point, each run's nearest end
    json g;
    std::string label = in.label.empty() ? in.path : in.label;
    if (grp.named_cell) label += " " + grp.cell;
    g["label"] = label;
    g["input"] = in.path;
    g["cell"] = grp.cell;
    g["grid"] = grid;
    json jruns = json::array();
    for (const RunCurve& r : runs) {
      json jr = {{"path", r.path}, {"points", r.x.size()}, {"x", r.x}};
      jr["seed"] = r.seed >= 0 ? json(r.seed) : json(nullptr);
      for (const std::string& m : def.metrics) jr[m] = r.y.at(m);
      jruns.push_back(jr);
    }
    g["runs"] = jruns;
    for (const std::string& m : def.metrics) {
      std::vector<double> mean(grid.size(), 0.0), mn(grid.size(), HUGE_VAL), mx(grid.size(), -HUGE_VAL);
      for (const RunCurve& r : runs)
        for (size_t i = 0; i < grid.size(); ++i) {
          const double v = interpolate(r.x, r.y.at(m), grid[i]);
          mean[i] += v / static_cast<double>(runs.size());
          mn[i] = std::min(mn[i], v);
          mx[i] = std::max(mx[i], v);
        }
      double last = 0;
      std::vector<double> per_run;
      for (const RunCurve& r : runs) {
        per_run.push_back(r.y.at(m).back());
        last += r.y.at(m).back() / static_cast<double>(runs.size());
      }
      g["mean"][m] = mean;
      g["min"][m] = mn;
      g["max"][m] = mx;
      g["last"][m] = {{"mean", last}, {"per_run", per_run}};
    }
    groups.push_back(g);
  }
  return {{"schema_version", kCurvesSchemaVersion},
          {"kind", "osil-bench-curves"},
          {"x", def.x},
          {"metrics", def.metrics},
          {"smooth", def.smooth},
          {"shared_range", def.shared_range},
          {"groups", groups}};
}

std::string format_curves(const json& c, const std::string& format) {
  if (format == "json") return c.dump(1) + "\n";
  if (format != "text" && format != "md") throw InputError("--format '" + format + "' must be text, md or json");
  const std::string x = c["x"].get<std::string>();
  std::vector<std::vector<std::string>> rows = {
      {"configuration", "metric", "runs", x + " range", "25%", "50%", "75%", "100%", "last points"}};
  for (const json& g : c["groups"]) {
    const std::vector<double> grid = g["grid"].get<std::vector<double>>();
    for (const json& m : c["metrics"]) {
      const std::vector<double> mean = g["mean"][m.get<std::string>()].get<std::vector<double>>();
      std::vector<std::string> row = {g["label"].get<std::string>(), m.get<std::string>(),
                                      std::to_string(g["runs"].size()),
                                      compact_count(grid.front()) + "–" + compact_count(grid.back())};
      for (double f : {0.25, 0.5, 0.75, 1.0})
        row.push_back(fixed(mean[static_cast<size_t>(std::lround(f * static_cast<double>(mean.size() - 1)))]));
      row.push_back(fixed(g["last"][m.get<std::string>()]["mean"].get<double>()));
      rows.push_back(row);
    }
  }
  std::string out = format_table(rows, format == "md");
  const int smooth = c["smooth"].get<int>();
  out += "(held-out success, mean over runs at a share of the " + x + " range all runs cover" +
         (smooth > 1 ? ", each run smoothed over its last " + std::to_string(smooth) + " points" : std::string()) +
         "; last points: the mean of each run's last logged value)\n";
  return out;
}

}  // namespace osil::metrics
