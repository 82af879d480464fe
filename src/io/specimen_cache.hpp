#pragma once
/// \file The specimen cache: a case that builds its specimen stores it outside the run directory, keyed
/// by a hash of every genesis input (not of the file, which holds wall times), and later runs that ask
/// for the same specimen load it instead of building it again.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "genesis/genesis.hpp"

namespace crushlab {

/// The genesis inputs as canonical text (every field, doubles to 17 digits): what the key hashes.
std::string genesis_inputs_text(const GenesisSpec& spec);
/// 16 hex digits of the FNV-1a hash of genesis_inputs_text.
std::string genesis_key(const GenesisSpec& spec);

/// The cache folder: override if given, else $CRUSHLAB_CACHE, else $XDG_CACHE_HOME/crushlab, else
/// ~/.cache/crushlab, else .crushlab-cache in the working folder.
std::string cache_directory(const std::string& override_dir = "");

/// Where a spec's specimen is cached: <cache>/specimens/<key>.clb.
std::string cached_specimen_path(const GenesisSpec& spec, const std::string& override_dir = "");

/// How a genesis that builds a specimen file checkpoints itself (docs/genesis.md, "Interrupted genesis").
struct GenesisCheckpoints {
    std::function<bool(std::uint64_t step)> stop;  ///< asked at each boundary of the packing; true: checkpoint and stop
    double every_s = 300.0;                        ///< wall time between checkpoints [s]; 0: only when stopped
};

/// Thrown when GenesisCheckpoints::stop stopped a genesis: its checkpoint is at `path`, and the same
/// genesis asked for again continues from it.
struct GenesisInterrupted : std::runtime_error {
    GenesisInterrupted(std::uint64_t at_step, std::string at_path)
        : std::runtime_error("genesis stopped at step " + std::to_string(at_step) + ", its checkpoint in " + at_path),
          step(at_step), path(std::move(at_path)) {}
    std::uint64_t step;
    std::string path;
};

/// Where a genesis checkpoints itself while it builds a cache entry: <cache>/specimens/<key>.genesis.clc.
std::string genesis_checkpoint_path(const GenesisSpec& spec, const std::string& override_dir = "");

/// run_genesis with its checkpoint at checkpoint_path, and the specimen written to specimen_path: continues
/// from the checkpoint found there when it holds this spec's genesis (one of another spec, or a damaged one,
/// is said through progress and the genesis starts afresh), writes it (rename-atomic) at the boundaries it
/// is due or stopped at, and removes it once the specimen file is written. Throws GenesisInterrupted when
/// c.stop stopped it.
Specimen build_specimen_file(const GenesisSpec& spec, const std::string& specimen_path, const std::string& checkpoint_path,
                             const GenesisProgress& progress, const GenesisCheckpoints& c = {});

/// The specimen for spec: read from the cache when present and intact (a damaged entry is rebuilt),
/// else built by build_specimen_file (its checkpoint at genesis_checkpoint_path) into the cache. from_cache
/// tells which happened.
Specimen obtain_specimen(const GenesisSpec& spec, const std::string& override_dir, const GenesisProgress& progress,
                         bool& from_cache, const GenesisCheckpoints& checkpoints = {});

}  // namespace crushlab
