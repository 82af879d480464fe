#include "search/neighbour_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/parallel.hpp"
#include "model/ball_store.hpp"

namespace crushlab {
namespace {

/// A uniform grid over the balls' bounding box; cells hold ball indices (counting sort).
struct CellGrid {
    Vec3 origin;
    double cell = 1.0;
    int nx = 1, ny = 1, nz = 1;
    std::vector<std::uint32_t> start;  // size cells + 1
    std::vector<std::uint32_t> items;  // ball indices, grouped by cell, each cell in id order

    int coord(double v, double o, int n) const {
        const int c = static_cast<int>(std::floor((v - o) / cell));
        return std::clamp(c, 0, n - 1);
    }
    std::size_t cell_of(const Vec3& p) const {
        const int cx = coord(p.x, origin.x, nx), cy = coord(p.y, origin.y, ny), cz = coord(p.z, origin.z, nz);
        return (static_cast<std::size_t>(cz) * ny + cy) * nx + cx;
    }
};

CellGrid build_grid(const BallStore& balls, double skin_m) {
    CellGrid g;
    const std::size_t n = balls.size();
    Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
            std::numeric_limits<double>::max()};
    Vec3 hi = -lo;
    double rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& p = balls.position[i];
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
        rmax = std::max(rmax, balls.radius[i]);
    }
    g.origin = lo;
    g.cell = 2.0 * rmax + skin_m;
    // Cap the cell count (sparse sets spread far apart): at most ~8 cells per ball along the total.
    const double max_cells = std::max<double>(64.0, 8.0 * static_cast<double>(n));
    auto count = [&](double extent) { return std::max(1, static_cast<int>(extent / g.cell) + 1); };
    while (static_cast<double>(count(hi.x - lo.x)) * count(hi.y - lo.y) * count(hi.z - lo.z) > max_cells)
        g.cell *= 1.5;
    g.nx = count(hi.x - lo.x);
    g.ny = count(hi.y - lo.y);
    g.nz = count(hi.z - lo.z);
    const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny * g.nz;
    std::vector<std::uint32_t> cell_index(n);
    g.start.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        cell_index[i] = static_cast<std::uint32_t>(g.cell_of(balls.position[i]));
        ++g.start[cell_index[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) g.start[c + 1] += g.start[c];
    g.items.resize(n);
    std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
    for (std::uint32_t k : balls.by_id()) g.items[fill[cell_index[k]]++] = k;  // id order per cell
    return g;
}

}  // namespace

std::vector<BallPair> find_ball_pairs(const BallStore& balls, double skin_m) {
    const std::size_t n = balls.size();
    if (n < 2) return {};
    const CellGrid g = build_grid(balls, skin_m);
    const auto& order = balls.by_id();
    // Each ball (in id order) collects its partners of larger id; the chunks are joined in order.
    const std::size_t chunk = 1024;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    std::vector<std::vector<BallPair>> parts(chunks);
#pragma omp parallel for schedule(dynamic, 1) if (n >= kParallelMin)
    for (std::size_t c = 0; c < chunks; ++c) {
        std::vector<BallPair>& out = parts[c];
        std::vector<std::uint32_t> partners;
        const std::size_t end = std::min(n, (c + 1) * chunk);
        for (std::size_t k = c * chunk; k < end; ++k) {
            const std::uint32_t i = order[k];
            const Vec3& xi = balls.position[i];
            const double ri = balls.radius[i];
            const std::uint64_t idi = balls.id[i];
            const int cx = g.coord(xi.x, g.origin.x, g.nx), cy = g.coord(xi.y, g.origin.y, g.ny),
                      cz = g.coord(xi.z, g.origin.z, g.nz);
            partners.clear();
            for (int z = std::max(0, cz - 1); z <= std::min(g.nz - 1, cz + 1); ++z)
                for (int y = std::max(0, cy - 1); y <= std::min(g.ny - 1, cy + 1); ++y)
                    for (int x = std::max(0, cx - 1); x <= std::min(g.nx - 1, cx + 1); ++x) {
                        const std::size_t cell = (static_cast<std::size_t>(z) * g.ny + y) * g.nx + x;
                        for (std::uint32_t s = g.start[cell]; s < g.start[cell + 1]; ++s) {
                            const std::uint32_t j = g.items[s];
                            if (balls.id[j] <= idi) continue;
                            const double reach = ri + balls.radius[j] + skin_m;
                            if (norm2(balls.position[j] - xi) < reach * reach) partners.push_back(j);
                        }
                    }
            std::sort(partners.begin(), partners.end(),
                      [&](std::uint32_t a, std::uint32_t b) { return balls.id[a] < balls.id[b]; });
            for (std::uint32_t j : partners) out.emplace_back(i, j);
        }
    }
    std::size_t total = 0;
    for (const auto& p : parts) total += p.size();
    std::vector<BallPair> pairs;
    pairs.reserve(total);
    for (const auto& p : parts) pairs.insert(pairs.end(), p.begin(), p.end());
    return pairs;
}

std::vector<BallPair> brute_force_ball_pairs(const BallStore& balls, double skin_m) {
    std::vector<BallPair> pairs;
    const auto& order = balls.by_id();
    for (std::size_t a = 0; a < order.size(); ++a)
        for (std::size_t b = a + 1; b < order.size(); ++b) {
            const std::uint32_t i = order[a], j = order[b];
            const double reach = balls.radius[i] + balls.radius[j] + skin_m;
            if (norm2(balls.position[j] - balls.position[i]) < reach * reach) pairs.emplace_back(i, j);
        }
    return pairs;
}

bool ball_wall_gap(const Wall& w, const Vec3& centre, double radius, double& gap, Vec3& normal) {
    if (w.shape == WallShape::Cylinder || w.shape == WallShape::Sphere) {
        // Held inside: the gap is the wall radius minus the distance from the axis (or centre).
        Vec3 d = centre - w.point_m;
        if (w.shape == WallShape::Cylinder) d -= w.normal * dot(d, w.normal);
        const double dist = norm(d);
        normal = dist > 0.0 ? -d / dist : -w.normal;
        gap = w.radius_m - dist - radius;
        return true;
    }
    if (w.shape == WallShape::Plane) {
        normal = w.normal;
        gap = dot(centre - w.point_m, w.normal) - radius;
        return true;
    }
    Vec3 closest;
    if (!closest_point_on_wall(w, centre, closest)) return false;
    const Vec3 d = centre - closest;
    const double dist = norm(d);
    normal = dist > 0.0 ? d / dist : w.normal;
    gap = dist - radius;
    return true;
}

std::vector<WallPair> find_wall_pairs(const BallStore& balls, const std::vector<Wall>& walls,
                                      double skin_m) {
    std::vector<WallPair> pairs;
    if (walls.empty()) return pairs;
    for (std::uint32_t i : balls.by_id())
        for (std::uint32_t w = 0; w < walls.size(); ++w) {
            double gap;
            Vec3 n;
            if (ball_wall_gap(walls[w], balls.position[i], balls.radius[i], gap, n) && gap < skin_m)
                pairs.emplace_back(i, w);
        }
    return pairs;
}

}  // namespace crushlab
