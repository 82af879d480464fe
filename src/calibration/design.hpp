#pragma once
/// \file Orthogonal arrays for three-level factors (docs/calibration.md §1): L9 (up to 4 factors), L18
/// (up to 7) and L27 (up to 6 in crushlab's layout, the paper's design).
#include <string>
#include <vector>

namespace crushlab {

struct OrthogonalArray {
    std::string name;
    /// level[run][column], 0-based level index (0, 1, 2); runs in the array's standard order.
    std::vector<std::vector<int>> level;
    int levels = 3;

    std::size_t runs() const { return level.size(); }
    std::size_t columns() const { return level.empty() ? 0 : level.front().size(); }
};

/// The names orthogonal_array accepts, for error messages.
const std::vector<std::string>& orthogonal_array_names();

/// "L9", "L18" or "L27". Throws std::invalid_argument for another name.
OrthogonalArray orthogonal_array(const std::string& name);

/// True when every pair of columns holds every pair of levels equally often (strength 2).
bool is_pairwise_balanced(const std::vector<std::vector<int>>& level, int levels);

}  // namespace crushlab
