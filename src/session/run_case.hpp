#pragma once
/// \file `crushlab run`: steps a case to its stop criterion and writes the run directory.
#include <cstdint>
#include <string>

#include "io/case_file.hpp"
#include "io/run_directory.hpp"

namespace crushlab {

struct RunOptions {
    std::string out_dir;     ///< run directory
    int threads = 0;         ///< 0: all cores
    bool progress = true;    ///< progress lines on stderr
    ExistingRun existing = ExistingRun::Refuse;  ///< what to do with an occupied run directory
    std::uint64_t stop_at_step = 0;  ///< checkpoint and stop after this step, resumable (0: run to the end)
};

/// Runs the case. Writes summary.json, history.csv, vtk/balls_*.vtu and vtk/balls.pvd in out_dir and
/// a one-paragraph summary on stderr. Throws InputError for bad input before anything is written.
void run_case(const CaseConfig& config, const RunOptions& options);

}  // namespace crushlab
