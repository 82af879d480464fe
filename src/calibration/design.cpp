#include "calibration/design.hpp"

#include <stdexcept>

namespace crushlab {
namespace {

/// 3^k runs (a slowest) with the given columns as coefficient vectors mod 3.
OrthogonalArray modular(const std::string& name, int k, const std::vector<std::vector<int>>& coefficients) {
    OrthogonalArray a;
    a.name = name;
    int runs = 1;
    for (int i = 0; i < k; ++i) runs *= 3;
    for (int r = 0; r < runs; ++r) {
        std::vector<int> digits(static_cast<std::size_t>(k));
        for (int i = k - 1, v = r; i >= 0; --i, v /= 3) digits[static_cast<std::size_t>(i)] = v % 3;
        std::vector<int> row;
        for (const auto& c : coefficients) {
            int s = 0;
            for (int i = 0; i < k; ++i) s += c[static_cast<std::size_t>(i)] * digits[static_cast<std::size_t>(i)];
            row.push_back(s % 3);
        }
        a.level.push_back(row);
    }
    return a;
}

/// The standard L18 (2^1 x 3^7) array, its seven three-level columns 2–8 (levels 1–3 as printed).
constexpr int kL18[18][7] = {
    {1, 1, 1, 1, 1, 1, 1}, {1, 2, 2, 2, 2, 2, 2}, {1, 3, 3, 3, 3, 3, 3}, {2, 1, 1, 2, 2, 3, 3},
    {2, 2, 2, 3, 3, 1, 1}, {2, 3, 3, 1, 1, 2, 2}, {3, 1, 2, 1, 3, 2, 3}, {3, 2, 3, 2, 1, 3, 1},
    {3, 3, 1, 3, 2, 1, 2}, {1, 1, 3, 3, 2, 2, 1}, {1, 2, 1, 1, 3, 3, 2}, {1, 3, 2, 2, 1, 1, 3},
    {2, 1, 2, 3, 1, 3, 2}, {2, 2, 3, 1, 2, 1, 3}, {2, 3, 1, 2, 3, 2, 1}, {3, 1, 3, 2, 3, 1, 2},
    {3, 2, 1, 3, 1, 2, 3}, {3, 3, 2, 1, 2, 3, 1},
};

}  // namespace

const std::vector<std::string>& orthogonal_array_names() {
    static const std::vector<std::string> names{"L9", "L18", "L27"};
    return names;
}

OrthogonalArray orthogonal_array(const std::string& name) {
    if (name == "L9") return modular(name, 2, {{1, 0}, {0, 1}, {1, 1}, {1, 2}});
    // F1 = a, F2 = b, F3 = c, F4 = a+b+c, F5 = a+2b+2c, F6 = a+2b+c (mod 3): docs/calibration.md §1.
    if (name == "L27") return modular(name, 3, {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {1, 2, 2}, {1, 2, 1}});
    if (name == "L18") {
        OrthogonalArray a;
        a.name = name;
        for (const auto& r : kL18) {
            std::vector<int> row;
            for (int v : r) row.push_back(v - 1);
            a.level.push_back(row);
        }
        return a;
    }
    throw std::invalid_argument("unknown orthogonal array " + name);
}

bool is_pairwise_balanced(const std::vector<std::vector<int>>& level, int levels) {
    if (level.empty()) return false;
    const std::size_t columns = level.front().size();
    const std::size_t pairs = static_cast<std::size_t>(levels * levels);
    if (level.size() % pairs != 0 && columns > 1) return false;
    for (std::size_t i = 0; i < columns; ++i) {
        std::vector<std::size_t> single(static_cast<std::size_t>(levels), 0);
        for (const auto& r : level) {
            if (r.size() != columns || r[i] < 0 || r[i] >= levels) return false;
            ++single[static_cast<std::size_t>(r[i])];
        }
        for (std::size_t c : single)
            if (c * static_cast<std::size_t>(levels) != level.size()) return false;
        for (std::size_t j = i + 1; j < columns; ++j) {
            std::vector<std::size_t> count(pairs, 0);
            for (const auto& r : level) ++count[static_cast<std::size_t>(r[i] * levels + r[j])];
            for (std::size_t c : count)
                if (c * pairs != level.size()) return false;
        }
    }
    return true;
}

}  // namespace crushlab
