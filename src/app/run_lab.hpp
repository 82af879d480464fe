#pragma once
/// \file Running a lab-test case: obtain the specimen (file, cache or genesis), compose the Simulation and
/// the LabTest, stream history.csv and cracks.csv, write the VTK snapshots and summary.json.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/simulation.hpp"
#include "io/lab_case.hpp"
#include "lab/lab_test.hpp"
#include "io/run_directory.hpp"

namespace crushlab {

struct LabRunOptions {
    std::string out_dir;                 ///< run directory
    int threads = 0;                     ///< 0: all cores
    bool progress = true;
    std::string cache_dir;               ///< specimen cache override ("" = default)
    ExistingRun existing = ExistingRun::Refuse;
};

/// Thrown by run_lab after a SIGINT or SIGTERM, once the checkpoint and an "interrupted" summary.json are
/// written; the command line turns it into exit status 128 + signal.
struct RunInterrupted : std::runtime_error {
    RunInterrupted(int sig, std::uint64_t at_step)
        : std::runtime_error("interrupted at step " + std::to_string(at_step)), signal(sig), step(at_step) {}
    int signal;
    std::uint64_t step;
};

/// Thrown by run_lab when the physics went wrong (LabTest::fault); "failed" summary.json written. The
/// command line turns it into exit status 3.
struct PhysicsFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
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

/// The specimen a lab case asks for (loaded, or built and cached), with where it came from.
Specimen lab_specimen(const LabCase& c, const std::string& cache_dir, bool progress, std::string& source);

}  // namespace crushlab
