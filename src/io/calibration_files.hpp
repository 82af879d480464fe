#pragma once
/// \file The calibration's files: the runs table runs.csv (docs/calibration.md §3) and the outputs of
/// `crushlab anova` (CSV, Markdown, JSON for the plots).
#include <string>

#include "calibration/runs_anova.hpp"
#include "calibration/runs_table.hpp"

namespace crushlab {

/// Reads a runs table; the factors are the columns that have a `<key>_level` partner, the responses every
/// other column but run, seed, status and wall_seconds. Throws InputError naming file, line and column.
RunsTable read_runs_csv(const std::string& path);
RunsTable parse_runs_csv(const std::string& text, const std::string& path);

/// The table as CSV text (header and rows in the order held; doubles to 17 significant digits).
std::string runs_csv_text(const RunsTable& t);

/// Writes anova_<response>.csv and .md per response, anova.md (all of them and the seed scatter) and
/// anova.json (the tables, level means and values, critical F; read by tools/plot_calibration.py) into dir.
void write_anova_outputs(const RunsAnova& a, const RunsTable& t, const std::string& dir);

}  // namespace crushlab
