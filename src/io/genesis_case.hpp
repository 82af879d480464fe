#pragma once
/// \file Genesis case files ([genesis] + [flat_joint]) and imported ball lists.
#include <array>
#include <string>
#include <vector>

#include "genesis/genesis.hpp"

namespace crushlab {

/// Reads and validates a genesis case. Throws InputError naming file, line and key.
GenesisSpec load_genesis_case(const std::string& path);
GenesisSpec parse_genesis_case(const std::string& text, const std::string& path);

/// Reads a ball list: CSV with the header x_m,y_m,z_m,radius_m, or plain "x y z r" lines (as Yade and other
/// codes export; '#' starts a comment). Throws InputError naming the file and line of a bad row.
std::vector<std::array<double, 4>> read_ball_list(const std::string& path);

}  // namespace crushlab
