#pragma once
/// \file The ANOVA of a runs table: one table per response over every (run, seed) row, the seed-to-seed
/// coefficient of variation (its files: io/calibration_files.hpp).
#include <string>
#include <vector>

#include "calibration/anova.hpp"
#include "calibration/runs_table.hpp"

namespace crushlab {

struct RunsAnova {
    std::vector<AnovaTable> tables;        ///< per analysed response
    std::vector<std::string> skipped;      ///< responses with no measured value (e.g. a test not run)
    std::vector<double> seed_cov_mean;     ///< per analysed response: mean over runs of std/|mean| across seeds (NaN: one seed)
    std::vector<double> seed_cov_max;
    std::size_t runs = 0, seeds = 0;
};

/// The balanced ANOVA of every response. Throws InputError (naming path and the missing runs) when a
/// (run, seed) of the design is absent or not complete, or a run's levels differ between seeds.
RunsAnova analyse_runs(const RunsTable& t, double alpha, const std::string& path);

}  // namespace crushlab
