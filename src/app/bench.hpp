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
};

/// Builds the packing or reads the specimen (untimed), steps it (timed) and returns the measurements.
nlohmann::json run_bench(const BenchOptions& options);

}  // namespace crushlab
