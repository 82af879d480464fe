#pragma once
/// \file Running a lab-test case: obtain the specimen (file, cache or genesis), compose the Simulation and
/// the LabTest, stream history.csv and cracks.csv, write the VTK snapshots and summary.json.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/simulation.hpp"
#include "io/lab_case.hpp"
#include "lab/lab_procedure.hpp"
#include "io/run_directory.hpp"
#include "session/run_session.hpp"

namespace crushlab {

struct LabRunOptions {
    std::string out_dir;                 ///< run directory
    int threads = 0;                     ///< 0: all cores
    bool progress = true;
    std::string cache_dir;               ///< specimen cache override ("" = default)
    ExistingRun existing = ExistingRun::Refuse;
    std::uint64_t stop_at_step = 0;      ///< checkpoint and stop after this step, resumable (0: run to the end)
};

/// Runs the case; returns the summary (also written to out_dir/summary.json). With ExistingRun::Resume
/// and a complete summary already there, returns that summary without running.
nlohmann::json run_lab(const LabCase& c, const LabRunOptions& o);

/// A stored material value the case's [flat_joint] replaced.
struct MaterialChange {
    std::string key;
    double stored = 0, used = 0;
};

/// A lab case composed and ready to step: its specimen (with the case's material and the run's joint
/// choices), the engine holding it and the test set up on it. The run and the lab benchmark start here.
struct LabRig {
    LabRig(const LabCase& c, const std::string& cache_dir, bool progress);
    std::string source;                          ///< where the specimen came from
    std::vector<MaterialChange> material_changes;
    Specimen specimen;
    Simulation sim;
    LabTest test;
};

/// Sets rig's engine and test to the state of the checkpoint that `crushlab run` of the same case wrote in
/// run_dir (the run's own streams and snapshots in it are read past). InputError (key --from-run) if there
/// is none, it is damaged, or it belongs to another case text.
void restore_lab_checkpoint(const LabCase& c, const std::string& run_dir, LabRig& rig);

/// The specimen a lab case asks for (loaded, or built and cached), with where it came from.
Specimen lab_specimen(const LabCase& c, const std::string& cache_dir, bool progress, std::string& source);

}  // namespace crushlab
