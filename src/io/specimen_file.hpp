#pragma once
/// \file The .clb specimen file: one versioned binary format (magic, version, sizes, FNV-1a checksum) with
/// every ball, every joint with its full state, the material, the vessel and the genesis report.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "genesis/genesis.hpp"

namespace crushlab {

/// The current format version; files of a newer or unknown version are refused.
/// Version 2 stores the joints' in-plane state (θ_b, δ_s, element shear) on each joint's frame (t1, t2);
/// version 1 stored it as global vectors and is still read (converted on reading).
inline constexpr std::uint32_t kSpecimenFormatVersion = 5;  // 3: no element moments, no moment on ball1;
                                                            // 4: no element normal forces;
                                                            // 5: the bonded model, and parallel bonds

/// 64-bit FNV-1a hash of bytes (the file checksum and the specimen cache key).
std::uint64_t fnv1a(const char* data, std::size_t n);  // defined in core/binary_archive.cpp

/// Serialises the specimen (bit-exact doubles) to the file's bytes.
std::string specimen_bytes(const Specimen& s);
/// Writes it to path through a temporary file renamed on success.
void write_specimen(const std::string& path, const Specimen& s);
/// Reads and verifies a specimen file: the whole-file checksum first, then the structure. Throws
/// InputError (naming the file and what is wrong) for a bad magic, version, size or checksum. The file's
/// format version goes to *version when given.
Specimen read_specimen(const std::string& path, std::uint32_t* version = nullptr);
/// The same from bytes already in memory (path only names the source in messages).
Specimen parse_specimen(const std::string& bytes, const std::string& path, std::uint32_t* version = nullptr);

/// The genesis report as JSON (the top level of `crushlab info --json` and genesis.json).
nlohmann::json report_json(const Specimen& s);

}  // namespace crushlab
