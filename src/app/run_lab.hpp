#pragma once
/// \file Running a lab-test case: obtain the specimen (file, cache or genesis), compose the Simulation and
/// the LabTest, stream history.csv and cracks.csv, write the VTK snapshots and summary.json.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "io/lab_case.hpp"
#include "io/run_directory.hpp"

namespace crushlab {

struct LabRunOptions {
    std::string out_dir;                 ///< run directory
    int threads = 0;                     ///< 0: all cores
    bool progress = true;
    std::string cache_dir;               ///< specimen cache override ("" = default)
    ExistingRun existing = ExistingRun::Refuse;
};

/// Runs the case; returns the summary (also written to out_dir/summary.json). With ExistingRun::Resume
/// and a complete summary already there, returns that summary without running.
nlohmann::json run_lab(const LabCase& c, const LabRunOptions& o);

/// The specimen a lab case asks for (loaded, or built and cached), with where it came from.
Specimen lab_specimen(const LabCase& c, const std::string& cache_dir, bool progress, std::string& source);

}  // namespace crushlab
