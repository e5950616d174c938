// SPDX-License-Identifier: MIT
// Plain-text and Markdown tables for the leaderboard and comparison printouts.
#pragma once

#include <string>
#include <vector>

namespace osil::metrics {

/// rows[0] is the header. Text: columns padded to their widest cell (in code points, so "±" counts once), two spaces
/// apart, a rule of dashes under the header. Markdown: a pipe table.
std::string format_table(const std::vector<std::vector<std::string>>& rows, bool markdown);

/// x with `digits` decimals ("%.*f"); with `sign`, a leading + on non-negative values (differences).
std::string fixed(double x, int digits = 2, bool sign = false);

/// A count for an axis or a range: 20, 2.5k, 200k, 1.6M, 2M (one decimal below 10k and 10M, unless whole).
std::string compact_count(double x);

}  // namespace osil::metrics
