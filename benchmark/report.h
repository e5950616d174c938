// SPDX-License-Identifier: MIT
// The leaderboard as pictures and as one page: the paper's Fig. 5 (success per learner on each VPAM map-and-coords
// pair, without and with obstacles, and the drop between them) and Fig. 6 (learning curves on val per setting) drawn
// from the run files a leaderboard was built from, and a self-contained HTML page with the tables and the figures
// inline (`osil-bench leaderboard ... --format html`).
#pragma once

#include <string>
#include <vector>

#include "suites/core/io.h"

namespace osil {

struct ReportFigure {
  std::string title;    ///< One line.
  std::string caption;  ///< What is drawn, how the numbers are made.
  std::string path;     ///< The .svg written.
};

/// Draws the figures of a leaderboard (metrics::build_leaderboard's document) as SVG files into `dir`: one bar
/// chart per VPAM map-and-coords pair with entries, and one learning-curve chart per setting whose runs logged
/// curves (finished runs only). Returns them in display order; none when the board has no VPAM entries.
std::vector<ReportFigure> draw_leaderboard_figures(const json& board, const std::string& dir);

/// The leaderboard as one HTML page: the val and test tables, the disturbance conditions, the missing cells, and
/// the figures embedded as data URIs (no file or network access when it is opened).
std::string leaderboard_html(const json& board, const std::vector<ReportFigure>& figures);

}  // namespace osil
