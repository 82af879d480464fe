#pragma once
/// \file Genesis case files ([genesis] + [flat_joint]) and imported ball lists.
#include <array>
#include <string>
#include <vector>

#include "genesis/genesis.hpp"

namespace crushlab {

/// Reads and validates a genesis case. Throws InputError naming file, line and key.
GenesisSpec load_genesis_case(const std::string& path);
/// Genesis needs about this many bytes per ball at its peak (measured: 370 MB for the 35,112-ball sphere,
/// 1.07 GB for the 105,337-ball cylinder; docs/performance.md).
inline constexpr double kGenesisBytesPerBall = 12e3;
/// About how many balls genesis puts in the vessel (solid fraction 0.64).
double estimated_ball_count(const VesselSpec& v, double d_min, double d_max);
/// MemAvailable of /proc/meminfo [bytes]; 0 when unknown.
std::uint64_t available_memory_bytes();

GenesisSpec parse_genesis_case(const std::string& text, const std::string& path);

/// Reads a ball list: CSV with the header x_m,y_m,z_m,radius_m, or plain "x y z r" lines (as Yade and other
/// codes export; '#' starts a comment). Throws InputError naming the file and line of a bad row.
std::vector<std::array<double, 4>> read_ball_list(const std::string& path);

}  // namespace crushlab
