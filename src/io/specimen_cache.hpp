#pragma once
/// \file The specimen cache: a case that builds its specimen stores it outside the run directory, keyed
/// by a hash of every genesis input (not of the file, which holds wall times), and later runs that ask
/// for the same specimen load it instead of building it again.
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

/// The specimen for spec: read from the cache when present and intact (a damaged entry is rebuilt),
/// else built by run_genesis and written to the cache (rename-atomic). from_cache tells which happened.
Specimen obtain_specimen(const GenesisSpec& spec, const std::string& override_dir, const GenesisProgress& progress,
                         bool& from_cache);

}  // namespace crushlab
