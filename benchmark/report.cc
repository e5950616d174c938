// SPDX-License-Identifier: MIT
#include "benchmark/report.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "benchmark/render.h"
#include "benchmark/render_surface.h"
#include "metrics/curves.h"
#include "metrics/leaderboard.h"
#include "metrics/table.h"
#include "suites/core/demo.h"
#include "suites/core/error.h"

namespace osil {
namespace {

namespace fs = std::filesystem;

// The paper's learners first, in its order, then the parameter-free ones; a variant sits after its learner.
int learner_rank(const std::string& label) {
  static const std::vector<std::string> order = {"ddt", "dcrl", "cbmrl", "trans4osil", "replay", "match"};
  const std::string base = label.substr(0, label.find('+'));
  const auto it = std::find(order.begin(), order.end(), base);
  return it == order.end() ? static_cast<int>(order.size()) : static_cast<int>(it - order.begin());
}

bool learner_before(const std::string& a, const std::string& b) {
  const int ra = learner_rank(a), rb = learner_rank(b);
  return ra != rb ? ra < rb : a < b;
}

// (setting, learner, split) -> the leaderboard entry over all episodes.
using EntryMap = std::map<std::tuple<std::string, std::string, std::string>, const json*>;

EntryMap vpam_entries(const json& board) {
  EntryMap m;
  for (const json& e : board["entries"])
    if (e.value("suite", "") == "vpam" && e.value("condition", "") == "all")
      m[{e["setting"].get<std::string>(), e["learner"].get<std::string>(), e["split"].get<std::string>()}] = &e;
  return m;
}

struct Bar {
  double mean = NAN, se = 0;
};

Bar bar_of(const EntryMap& m, const std::string& setting, const std::string& learner, const std::string& split) {
  const auto it = m.find({setting, learner, split});
  if (it == m.end()) return {};
  return {(*it->second)["success"]["mean"].get<double>(), (*it->second)["success"]["se"].get<double>()};
}

constexpr double kBarColours[4][3] = {
    {0.62, 0.79, 0.88}, {0.12, 0.47, 0.71}, {1.00, 0.73, 0.47}, {0.85, 0.37, 0.01}};  // light/dark blue, orange

// Fig. 5 for one map-and-coords pair: per learner, seen and the test split without obstacles, then with them; the
// drop is the test split's relative change from the obstacle-free setting to the obstacle setting.
ReportFigure draw_pair_bars(const EntryMap& m, const std::string& map, const std::string& coords,
                            const std::vector<std::string>& learners, const std::string& out) {
  const std::string free_setting = map + "/no-obstacles/" + coords, obstacle_setting = map + "/obstacles/" + coords;
  const std::string test = map == "multi-map" ? "new_map" : "new_demo";
  constexpr double kBarW = 15, kGroupGap = 26, kLeft = 52, kRight = 16, kTop = 34, kPlotH = 240, kBottom = 128;
  const double group_w = 4 * kBarW + kGroupGap;
  const double plot_w = group_w * static_cast<double>(learners.size());
  const double width = std::max(760.0, kLeft + plot_w + kRight),
               height = render_detail::kTitleHeight + kTop + kPlotH + kBottom;
  render_detail::Surface surface(out, width, height);
  cairo_t* cr = surface.cr;
  const std::string title = map + ", " + (coords == "coords" ? "with" : "without") + " coordinates";
  surface.title(title + ": success per learner without and with unforeseen obstacles",
                "bars: mean over seeds, whiskers: standard error; %: " + test + " with obstacles against without");
  const double oy = render_detail::kTitleHeight + kTop, ox = kLeft;
  const auto py = [&](double y) { return oy + kPlotH * (1.0 - y); };
  render_detail::success_axis(cr, ox, oy, plot_w, kPlotH);
  for (size_t li = 0; li < learners.size(); ++li) {
    const std::string& l = learners[li];
    const Bar bars[4] = {bar_of(m, free_setting, l, "seen"), bar_of(m, free_setting, l, test),
                         bar_of(m, obstacle_setting, l, "seen"), bar_of(m, obstacle_setting, l, test)};
    const double gx = ox + group_w * static_cast<double>(li) + kGroupGap / 2;
    for (int b = 0; b < 4; ++b) {
      if (std::isnan(bars[b].mean)) continue;
      const double x = gx + kBarW * b;
      cairo_set_source_rgb(cr, kBarColours[b][0], kBarColours[b][1], kBarColours[b][2]);
      cairo_rectangle(cr, x + 1, py(bars[b].mean), kBarW - 2, kPlotH * bars[b].mean);
      cairo_fill(cr);
      if (bars[b].se > 0) {
        cairo_set_source_rgb(cr, 0, 0, 0);
        const double cx = x + kBarW / 2, lo = std::max(0.0, bars[b].mean - bars[b].se),
                     hi = std::min(1.0, bars[b].mean + bars[b].se);
        cairo_move_to(cr, cx, py(lo)), cairo_line_to(cr, cx, py(hi));
        cairo_move_to(cr, cx - 3, py(lo)), cairo_line_to(cr, cx + 3, py(lo));
        cairo_move_to(cr, cx - 3, py(hi)), cairo_line_to(cr, cx + 3, py(hi));
        cairo_stroke(cr);
      }
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_font_size(cr, 11);
    if (!std::isnan(bars[1].mean) && !std::isnan(bars[3].mean) && bars[1].mean > 0) {
      const double drop = 100.0 * (bars[3].mean - bars[1].mean) / bars[1].mean;
      double top = 0;
      for (const Bar& b : bars)
        if (!std::isnan(b.mean)) top = std::max(top, b.mean + b.se);
      render_detail::text_at(cr, gx + 2 * kBarW, py(std::min(top, 1.0)) - 6,
                             (drop >= 0 ? "+" : "") + metrics::fixed(drop, 0) + "%", 0.5);
    }
    // The label under its group, turned so that long ones (a variant, a budget) do not run into the next.
    cairo_set_font_size(cr, 12);
    cairo_save(cr);
    cairo_move_to(cr, gx + 2 * kBarW + 4, oy + kPlotH + 14);
    cairo_rotate(cr, -M_PI / 6);
    cairo_text_extents_t e;
    cairo_text_extents(cr, l.c_str(), &e);
    cairo_rel_move_to(cr, -e.x_advance, 0);
    cairo_show_text(cr, l.c_str());
    cairo_restore(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, ox, oy, plot_w, kPlotH), cairo_stroke(cr);
  // Legend.
  const std::string names[4] = {"seen, no obstacles", test + ", no obstacles", "seen, obstacles", test + ", obstacles"};
  cairo_set_font_size(cr, 11);
  double lx = ox;
  const double ly = oy + kPlotH + kBottom - 14;
  for (int b = 0; b < 4; ++b) {
    cairo_set_source_rgb(cr, kBarColours[b][0], kBarColours[b][1], kBarColours[b][2]);
    cairo_rectangle(cr, lx, ly - 9, 12, 10), cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_text_extents_t e;
    cairo_text_extents(cr, names[b].c_str(), &e);
    render_detail::text_at(cr, lx + 16, ly, names[b], 0.0);
    lx += 16 + e.x_advance + 18;
  }
  surface.finish();
  return {title + ": without and with obstacles",
          "Success per learner on " + free_setting + " and " + obstacle_setting +
              " (the paper's Fig. 5): seen demos and the test split (" + test +
              "), mean over seeds with the standard error; the percentage is the test split's change from the "
              "obstacle-free setting to the obstacle setting.",
          out};
}

// The setting and learner label of a run file's path (<out>/vpam/<setting path>/<label>/seed_<k>.json).
bool vpam_cell_of(const std::string& run_path, std::string* setting, std::string* label, fs::path* folder) {
  const fs::path p(run_path);
  std::vector<std::string> parts;
  for (const auto& c : p) parts.push_back(c.string());
  const auto it = std::find(parts.begin(), parts.end(), "vpam");
  if (it == parts.end() || parts.end() - it < 4) return false;
  *label = parts[parts.size() - 2];
  std::string s;
  for (auto c = it + 1; c < parts.end() - 2; ++c) s += (s.empty() ? "" : "/") + *c;
  *setting = s;
  *folder = p.parent_path();
  return true;
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

std::string success_cell(const json* e) {
  if (!e) return "–";
  const json& s = (*e)["success"];
  std::string out = metrics::fixed(s["mean"].get<double>()) + " ± " + metrics::fixed(s["se"].get<double>());
  if (s.contains("seed_demo_ci_low"))
    out += " [" + metrics::fixed(s["seed_demo_ci_low"].get<double>()) + ", " +
           metrics::fixed(s["seed_demo_ci_high"].get<double>()) + "]";
  return out + " (n=" + std::to_string((*e)["n_seeds"].get<int>()) + ")";
}

}  // namespace

std::vector<ReportFigure> draw_leaderboard_figures(const json& board, const std::string& dir) {
  std::vector<ReportFigure> figures;
  const EntryMap m = vpam_entries(board);
  if (m.empty()) return figures;
  make_dirs(dir);
  for (const std::string map : {"single-map", "multi-map"})
    for (const std::string coords : {"coords", "no-coords"}) {
      std::set<std::string> present;
      for (const auto& [key, e] : m) {
        const std::string& s = std::get<0>(key);
        if (s == map + "/no-obstacles/" + coords || s == map + "/obstacles/" + coords) present.insert(std::get<1>(key));
      }
      if (present.empty()) continue;
      std::vector<std::string> learners(present.begin(), present.end());
      std::sort(learners.begin(), learners.end(), learner_before);
      figures.push_back(draw_pair_bars(m, map, coords, learners,
                                       (fs::path(dir) / ("vpam-" + map + "-" + coords + "-bars.svg")).string()));
    }
  // Fig. 6: per setting, each trainable learner's val success while it trained (finished runs' curves).
  // One figure per setting and budget: a longer budget's curves would squeeze the others into its first quarter.
  std::map<std::pair<std::string, std::string>, std::map<std::string, fs::path>> folders;  // -> label -> folder
  for (const json& p : board["runs"]) {
    std::string setting, label;
    fs::path folder;
    if (!vpam_cell_of(p.get<std::string>(), &setting, &label, &folder)) continue;
    const size_t at = label.find('@');
    folders[{setting, at == std::string::npos ? std::string(metrics::kDefaultBudget) : label.substr(at + 1)}][label] =
        folder;
  }
  for (const auto& [key, by_label] : folders) {
    const auto& [setting, budget] = key;
    std::vector<std::string> labels;
    for (const auto& [label, folder] : by_label) labels.push_back(label);
    std::sort(labels.begin(), labels.end(), learner_before);
    metrics::CurveDef def;
    def.x = "updates";
    def.metrics = {"val_success"};
    def.finished_only = true;
    std::vector<metrics::CurveInput> inputs;
    for (const std::string& label : labels) {
      const metrics::CurveInput in{label, by_label.at(label).string()};
      try {
        metrics::build_curves({in}, def);  // a learner without curves (replay, match), or older curves without val
      } catch (const InputError&) {
        continue;
      }
      inputs.push_back(in);
    }
    if (inputs.empty()) continue;
    std::string name = setting;
    std::replace(name.begin(), name.end(), '/', '-');
    if (budget != metrics::kDefaultBudget) name += "-" + budget;
    const std::string out = (fs::path(dir) / ("vpam-" + name + "-curves.svg")).string();
    const std::string title = setting + ", " + budget + " budget: val success while training";
    draw_curves(metrics::build_curves(inputs, def), out, title);
    figures.push_back({title,
                       "Success on 20 val demos while training (the paper's Fig. 6), against gradient updates: the "
                       "RL learners take one update per 4 env steps at the quick and standard budgets, Trans4OSIL "
                       "takes no env step. Thick: mean over seeds; thin: each seed; band: lowest to highest seed.",
                       out});
  }
  return figures;
}

std::string leaderboard_html(const json& board, const std::vector<ReportFigure>& figures) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>osil-bench leaderboard</title>\n<style>\n"
    << "body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1200px;padding:0 1em;color:#222}\n"
    << "table{border-collapse:collapse;margin:1em 0;font-size:14px}th,td{border:1px solid #ccc;padding:3px 8px;"
       "text-align:left;white-space:nowrap}th{background:#f3f3f3}td.num{font-variant-numeric:tabular-nums}\n"
    << "figure{margin:1.5em 0}figure img{max-width:100%;border:1px solid #eee}figcaption{font-size:14px;"
       "color:#444;max-width:900px}\n</style>\n</head>\n<body>\n";
  h << "<h1>osil-bench leaderboard</h1>\n<p>Protocol version " << board.value("protocol_version", 0) << "; "
    << board["runs"].size()
    << " run files. Success rate: mean ± standard error over seeds, in brackets the 95% range resampling seeds and "
       "demos, n = seeds. Configurations are chosen on the validation splits; test splits are scored once a "
       "configuration is fixed.</p>\n";
  // Rows (suite, setting, learner), columns the splits of each role.
  std::map<std::tuple<std::string, std::string, std::string>, std::map<std::string, const json*>> rows;
  std::set<std::string> used;
  for (const json& e : board["entries"])
    if (e.value("condition", "") == "all") {
      rows[{e["suite"], e["setting"], e["learner"]}][e["split"].get<std::string>()] = &e;
      used.insert(e["split"].get<std::string>());
    }
  std::vector<std::tuple<std::string, std::string, std::string>> keys;
  for (const auto& [k, v] : rows) keys.push_back(k);
  std::stable_sort(keys.begin(), keys.end(), [](const auto& a, const auto& b) {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) < std::get<0>(b);
    if (std::get<1>(a) != std::get<1>(b)) return std::get<1>(a) < std::get<1>(b);
    return learner_before(std::get<2>(a), std::get<2>(b));
  });
  for (const bool test : {false, true}) {
    std::vector<std::string> cols;
    for (const std::string& s : split_names())
      if (used.count(s) && is_test_split(s) == test) cols.push_back(s);
    if (cols.empty()) continue;
    h << "<h2>"
      << (test ? "Test splits (scored once a configuration is fixed)"
               : "Training and validation splits (where a configuration is chosen)")
      << "</h2>\n<table>\n<tr><th>suite</th><th>setting</th><th>learner</th>";
    for (const std::string& c : cols) h << "<th>" << escape(c) << "</th>";
    h << "</tr>\n";
    for (const auto& k : keys) {
      const auto& by = rows.at(k);
      bool any = false;
      for (const std::string& c : cols) any |= by.count(c) > 0;
      if (!any) continue;
      h << "<tr><td>" << escape(std::get<0>(k)) << "</td><td>" << escape(std::get<1>(k)) << "</td><td>"
        << escape(std::get<2>(k)) << "</td>";
      for (const std::string& c : cols)
        h << "<td class=\"num\">" << escape(success_cell(by.count(c) ? by.at(c) : nullptr)) << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n";
  }
  if (!figures.empty()) h << "<h2>Figures</h2>\n";
  for (const ReportFigure& f : figures) {
    const std::string svg = read_file(f.path);
    h << "<figure>\n<img alt=\"" << escape(f.title) << "\" src=\"data:image/svg+xml;base64," << base64(svg)
      << "\">\n<figcaption><b>" << escape(f.title) << ".</b> " << escape(f.caption) << "</figcaption>\n</figure>\n";
  }
  if (!board["missing"].empty()) {
    h << "<h2>Missing cells</h2>\n<p>" << board["missing"].size()
      << " planned cells have no result yet.</p>\n<table>\n<tr><th>suite</th><th>setting</th><th>learner</th>"
         "<th>seed</th></tr>\n";
    for (const json& c : board["missing"])
      h << "<tr><td>" << escape(c.value("suite", "")) << "</td><td>" << escape(c.value("setting", "")) << "</td><td>"
        << escape(metrics::learner_label(c.value("learner", ""), c.value("variant", ""), c.value("budget", "")))
        << "</td><td>" << c.value("seed", 0) << "</td></tr>\n";
    h << "</table>\n";
  }
  if (!board["failed"].empty()) {
    h << "<h2>Failed runs</h2>\n<ul>\n";
    for (const json& f : board["failed"])
      h << "<li>" << escape(f.value("path", "")) << ": " << escape(f.value("error", "")) << "</li>\n";
    h << "</ul>\n";
  }
  // Says in the page whether every figure decoded (a browser check reads it; a reader's console shows a failure).
  h << "<script>\nwindow.addEventListener('load', () => {\n  let ok = 0;\n"
       "  for (const img of document.images) {\n"
       "    if (img.complete && img.naturalWidth > 0) ok++;\n"
       "    else console.error('figure did not decode: ' + img.alt);\n  }\n"
       "  document.body.setAttribute('data-figures-decoded', ok + '/' + document.images.length);\n});\n"
       "</script>\n</body>\n</html>\n";
  return h.str();
}

}  // namespace osil
