#include "calibration/runs_table.hpp"

#include <algorithm>

namespace crushlab {

const std::vector<std::string>& calibration_responses() {
    static const std::vector<std::string> r{"ucs_pa", "young_modulus_pa", "poisson_ratio", "tensile_strength_pa"};
    return r;
}

void RunsTable::sort_and_deduplicate() {
    std::stable_sort(rows.begin(), rows.end(), [](const RunsRow& a, const RunsRow& b) {
        return a.run != b.run ? a.run < b.run : a.seed < b.seed;
    });
    std::vector<RunsRow> kept;
    for (auto& r : rows) {
        if (!kept.empty() && kept.back().run == r.run && kept.back().seed == r.seed) kept.back() = std::move(r);
        else kept.push_back(std::move(r));
    }
    rows = std::move(kept);
}

const RunsRow* RunsTable::find(int run, std::uint64_t seed) const {
    for (const auto& r : rows)
        if (r.run == run && r.seed == seed) return &r;
    return nullptr;
}

}  // namespace crushlab
