#pragma once
/// \file `crushlab bench`: throughput of the step on a dense random packing.
#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace crushlab {

struct BenchOptions {
    std::string model = "linear";  ///< contact model; only "linear" so far
    std::size_t balls = 30000;     ///< packing size
    std::uint64_t steps = 1000;    ///< timed steps
    int threads = 0;               ///< 0: all cores
    std::uint64_t seed = 1;        ///< packing seed
};

/// Builds the packing (untimed), steps it (timed) and returns the measurements.
nlohmann::json run_bench(const BenchOptions& options);

}  // namespace crushlab
