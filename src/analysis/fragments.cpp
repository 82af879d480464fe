#include "analysis/fragments.hpp"

#include <algorithm>
#include <numeric>

namespace crushlab {
namespace {

std::size_t find_root(std::vector<std::size_t>& parent, std::size_t i) {
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];  // path halving
        i = parent[i];
    }
    return i;
}

}  // namespace

std::size_t FragmentAnalysis::count_above(double fraction) const {
    std::size_t n = 0;
    for (const Fragment& f : fragments)
        if (f.mass_kg >= fraction * total_mass_kg) ++n;
    return n;
}

double FragmentAnalysis::mass_fraction(std::size_t k) const {
    return k < fragments.size() && total_mass_kg > 0 ? fragments[k].mass_kg / total_mass_kg : 0.0;
}

FragmentAnalysis find_fragments(const BallStore& balls, const BondedPairs& joints) {
    const std::size_t n = balls.size();
    std::vector<std::size_t> parent(n);
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    for (std::size_t k = 0; k < joints.size(); ++k) {
        if (!joints.active[k] || joints.bonded_elements[k] == 0) continue;
        std::size_t a = find_root(parent, joints.ball1[k]), b = find_root(parent, joints.ball2[k]);
        if (a == b) continue;
        if (b < a) std::swap(a, b);
        parent[b] = a;  // the root is always the smallest index: labels do not depend on joint order
    }
    // Components in order of their smallest ball index, then sorted by mass.
    std::vector<std::int32_t> component(n, -1);
    std::vector<Fragment> parts;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t r = find_root(parent, i);
        if (component[r] < 0) {
            component[r] = static_cast<std::int32_t>(parts.size());
            parts.push_back({});
            parts.back().first_ball = r;
        }
        component[i] = component[r];
    }
    std::vector<Vec3> lo(parts.size(), Vec3{1e300, 1e300, 1e300}), hi(parts.size(), Vec3{-1e300, -1e300, -1e300});
    FragmentAnalysis out;
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = static_cast<std::size_t>(component[i]);
        Fragment& f = parts[c];
        const double m = balls.mass[i];
        ++f.balls;
        f.mass_kg += m;
        f.centre_m += balls.position[i] * m;
        out.total_mass_kg += m;
        for (int d = 0; d < 3; ++d) {
            lo[c][d] = std::min(lo[c][d], balls.position[i][d] - balls.radius[i]);
            hi[c][d] = std::max(hi[c][d], balls.position[i][d] + balls.radius[i]);
        }
    }
    for (std::size_t c = 0; c < parts.size(); ++c) {
        parts[c].centre_m *= 1.0 / parts[c].mass_kg;
        parts[c].extent_m = hi[c] - lo[c];
    }
    std::vector<std::size_t> order(parts.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return parts[x].mass_kg > parts[y].mass_kg || (parts[x].mass_kg == parts[y].mass_kg && x < y);
    });
    std::vector<std::int32_t> rank(parts.size());
    for (std::size_t r = 0; r < order.size(); ++r) {
        rank[order[r]] = static_cast<std::int32_t>(r);
        out.fragments.push_back(parts[order[r]]);
    }
    out.ball_fragment.resize(n);
    for (std::size_t i = 0; i < n; ++i) out.ball_fragment[i] = rank[static_cast<std::size_t>(component[i])];
    return out;
}

}  // namespace crushlab
