#pragma once
/// \file `crushlab genesis` and `crushlab info`.
#include <cstdint>
#include <optional>
#include <string>

namespace crushlab {

struct GenesisOptions {
    std::string case_path;
    std::string out_path;                 ///< FILE.clb; the report also goes to FILE.genesis.json
    std::optional<std::uint64_t> seed;    ///< overrides the case's seed
    int threads = 0;
    std::string cache_dir;                ///< "": build; else take it from this specimen cache, or build and store it there
    std::uint64_t stop_at_step = 0;       ///< > 0: stop at the packing's first boundary at or after this step, checkpointed
    double checkpoint_every_s = 300.0;    ///< wall time between genesis checkpoints [s]; 0: only when stopped
};

struct GenesisSpec;
/// Gives a genesis case another seed: the packing's and the joints' (their types and strengths).
void set_genesis_seed(GenesisSpec& spec, std::uint64_t seed);

/// Builds the specimen of a genesis case (or of a lab-test case's [genesis]), with a progress line per
/// stage, and writes it. Checkpointed (docs/genesis.md, "Interrupted genesis"): beside FILE.clb as
/// FILE.genesis.clc, or beside the cache entry with a cache; SIGINT and SIGTERM stop it at the packing's
/// next boundary, and the same command continues it. Returns the exit status: 0 (built, or stopped at
/// stop_at_step), 128 + the signal.
int genesis_command(const GenesisOptions& options);

/// Verifies a specimen file (checksum first) and prints its summary on stderr, or its report as JSON
/// on stdout.
void info_command(const std::string& path, bool json);

}  // namespace crushlab
