#pragma once
/// \file `crushlab bench`: throughput of the step on a dense random packing or a specimen file.
#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace crushlab {

struct BenchOptions {
    std::string model = "linear";  ///< "linear" (unbonded) or "flat_joint" (bonded)
    std::size_t balls = 30000;     ///< packing size (ignored with a specimen)
    std::uint64_t steps = 1000;    ///< timed steps
    int threads = 0;               ///< 0: all cores
    std::uint64_t seed = 1;        ///< packing seed
    std::string specimen;          ///< flat_joint: a specimen file (.clb) instead of a packing
    std::string packing;           ///< a plain "x y z r" file [m] (density 2650 kg/m³) instead of a packing
    double installation_gap_m = 0.2e-3;  ///< flat_joint without a specimen: g_i
    int tile = 1;                  ///< the packing (not a specimen) repeated tile × tile × tile times, side by side
    std::string kernel_isa;        ///< the intact-joint kernel's instruction set ("base", "v3", "v4"); empty: the widest
    double frozen_shell_m = 0.0;   ///< linear with a packing: > 0 freezes the balls this close to its bounding cylinder
    std::string write_packing;     ///< not empty: the balls as built (before any enlargement) go to this "x y z r" file
    std::string lab_case;          ///< not empty: a lab-test case; its run's steps warmup_steps+1 … +steps are timed
    std::uint64_t warmup_steps = 0;  ///< lab: the run's steps before the window (untimed)
    std::string from_run;          ///< lab: start from the checkpoint of this run directory of the same case
    std::string cache_dir;         ///< lab: specimen cache override ("" = default)
};

/// Builds the packing or reads the specimen (untimed), steps it (timed) and returns the measurements. With
/// a lab case: composes its run as `crushlab run` does (from a run's checkpoint with from_run), runs the
/// warm-up steps, then times a window of the test with its walls, breakage and deletions (the stage table,
/// cracks and deletions in the window).
nlohmann::json run_bench(const BenchOptions& options);

}  // namespace crushlab
