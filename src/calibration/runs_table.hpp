#pragma once
/// \file The table of calibration runs (its file, runs.csv: io/calibration_files.hpp; docs/calibration.md §3): one row per run and seed,
/// `run, seed, status`, then per factor `<key>` (value) and `<key>_level` (1-based level), then the
/// responses, then `wall_seconds`. Kept sorted by (run, seed).
#include <cstdint>
#include <string>
#include <vector>

namespace crushlab {

/// The responses a calibration measures, in column order.
const std::vector<std::string>& calibration_responses();

struct RunsRow {
    int run = 0;                       ///< 1-based run of the design
    std::uint64_t seed = 0;
    std::string status;                ///< "complete", or why it failed
    std::vector<double> factor_value;  ///< per factor
    std::vector<int> factor_level;     ///< per factor, 1-based
    std::vector<double> response;      ///< per response; NaN when not measured
    double wall_seconds = 0;
};

struct RunsTable {
    std::vector<std::string> factors;    ///< key paths, in column order
    std::vector<std::string> responses;  ///< response columns, in column order
    std::vector<RunsRow> rows;

    /// Sorts the rows by (run, seed); a row with the same run and seed replaces the earlier one.
    void sort_and_deduplicate();
    /// The row of (run, seed), or nullptr.
    const RunsRow* find(int run, std::uint64_t seed) const;
};

}  // namespace crushlab
