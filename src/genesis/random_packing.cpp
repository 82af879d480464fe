#include "genesis/random_packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "engine/simulation.hpp"

namespace crushlab {

std::vector<BallSpec> random_cloud(const CloudSpec& spec) {
    Rng rng(spec.seed);
    std::vector<double> radii(spec.count);
    for (double& r : radii) r = 0.5 * rng.uniform(spec.diameter_min_m, spec.diameter_max_m);
    // Largest first: they are hardest to place.
    std::vector<double> order = radii;
    std::sort(order.begin(), order.end(), std::greater<>());
    const double cell = spec.diameter_max_m;
    auto cell_key = [&](const Vec3& p) {
        const auto c = [&](double v, double o) { return static_cast<std::int64_t>(std::floor((v - o) / cell)); };
        return std::make_tuple(c(p.x, spec.box_min_m.x), c(p.y, spec.box_min_m.y), c(p.z, spec.box_min_m.z));
    };
    auto hash = [](const std::tuple<std::int64_t, std::int64_t, std::int64_t>& k) {
        return static_cast<std::size_t>((std::get<0>(k) * 73856093) ^ (std::get<1>(k) * 19349663) ^
                                        (std::get<2>(k) * 83492791));
    };
    std::unordered_map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, std::vector<std::size_t>,
                       decltype(hash)>
        grid(16, hash);
    std::vector<BallSpec> balls;
    balls.reserve(spec.count);
    for (double r : order) {
        const Vec3 lo = spec.box_min_m + Vec3{r, r, r}, hi = spec.box_max_m - Vec3{r, r, r};
        if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z)
            throw InputError("", 0, "", "the packing region is smaller than a ball");
        bool placed = false;
        for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
            const Vec3 p{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y), rng.uniform(lo.z, hi.z)};
            const auto [cx, cy, cz] = cell_key(p);
            bool free = true;
            for (std::int64_t dz = -1; dz <= 1 && free; ++dz)
                for (std::int64_t dy = -1; dy <= 1 && free; ++dy)
                    for (std::int64_t dx = -1; dx <= 1 && free; ++dx) {
                        const auto it = grid.find({cx + dx, cy + dy, cz + dz});
                        if (it == grid.end()) continue;
                        for (std::size_t k : it->second) {
                            const double reach = r + balls[k].radius_m;
                            if (norm2(balls[k].position_m - p) < reach * reach) { free = false; break; }
                        }
                    }
            if (!free) continue;
            BallSpec b;
            b.id = spec.first_id + balls.size();
            b.position_m = p;
            b.radius_m = r;
            b.density_kg_per_m3 = spec.density_kg_per_m3;
            grid[cell_key(p)].push_back(balls.size());
            balls.push_back(b);
            placed = true;
        }
        if (!placed)
            throw InputError("", 0, "",
                             "could not place " + std::to_string(spec.count) +
                                 " non-overlapping balls in the packing region (placed " +
                                 std::to_string(balls.size()) + "); enlarge the region or use fewer balls");
    }
    return balls;
}

void sort_spatially(std::vector<BallSpec>& balls, std::uint64_t first_id) {
    if (balls.empty()) return;
    Vec3 lo = balls[0].position_m, hi = lo;
    for (const BallSpec& b : balls)
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], b.position_m[k]);
            hi[k] = std::max(hi[k], b.position_m[k]);
        }
    auto spread = [](std::uint64_t v) {  // 21 bits → every third bit
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
    };
    std::vector<std::pair<std::uint64_t, std::size_t>> keys(balls.size());
    for (std::size_t i = 0; i < balls.size(); ++i) {
        std::uint64_t code = 0;
        for (int k = 0; k < 3; ++k) {
            const double extent = hi[k] - lo[k];
            const double f = extent > 0.0 ? (balls[i].position_m[k] - lo[k]) / extent : 0.0;
            code |= spread(static_cast<std::uint64_t>(f * 2097151.0)) << k;
        }
        keys[i] = {code, i};
    }
    std::sort(keys.begin(), keys.end());
    std::vector<BallSpec> sorted;
    sorted.reserve(balls.size());
    for (const auto& [code, i] : keys) {
        sorted.push_back(balls[i]);
        sorted.back().id = first_id + sorted.size() - 1;
    }
    balls = std::move(sorted);
}

double cube_side_for_porosity(std::size_t count, double d_min, double d_max, double porosity) {
    // Mean of d³ for d uniform in [a, b]: (b⁴ − a⁴) / (4 (b − a)), or a³ when a = b.
    const double mean_d3 = d_max > d_min ? (std::pow(d_max, 4) - std::pow(d_min, 4)) / (4.0 * (d_max - d_min))
                                         : d_min * d_min * d_min;
    const double solid = static_cast<double>(count) * std::numbers::pi / 6.0 * mean_d3;
    return std::cbrt(solid / (1.0 - porosity));
}

std::vector<BallSpec> dense_packing(std::size_t count, double d_min, double d_max, double porosity,
                                    std::uint64_t seed, double& side_m) {
    side_m = cube_side_for_porosity(count, d_min, d_max, porosity);
    // Start from a cloud at a solid fraction of about 0.2, then grow the radii in stages.
    const double solid_fraction = 1.0 - porosity;
    const double start_scale = std::cbrt(0.2 / solid_fraction);
    CloudSpec cloud{count, d_min * start_scale, d_max * start_scale, 2650.0, {}, {side_m, side_m, side_m}, seed, 1};
    std::vector<BallSpec> start = random_cloud(cloud);
    sort_spatially(start);

    SimulationSettings settings;
    settings.linear = {1e8, 1.0, 0.0};
    settings.damping = 0.7;
    settings.skin_m = 0.1 * d_min;
    Simulation sim(settings);
    for (const BallSpec& b : start) sim.balls().add(b);
    for (const Wall& w : box_walls({}, {side_m, side_m, side_m})) sim.add_wall(w);
    std::vector<double> target(start.size());
    for (std::size_t i = 0; i < start.size(); ++i) target[i] = start[i].radius_m / start_scale;
    const int stages = 20;
    for (int s = 1; s <= stages; ++s) {
        const double scale = start_scale + (1.0 - start_scale) * s / stages;
        for (std::size_t i = 0; i < target.size(); ++i) sim.balls().set_radius(i, target[i] * scale);
        for (std::size_t i = 0; i < target.size(); ++i) sim.balls().velocity[i] = {};
        sim.invalidate_neighbours();
        sim.run(100);
    }
    for (int k = 0; k < 40 && sim.max_overlap_m() > 0.01 * d_min; ++k) sim.run(100);
    std::vector<BallSpec> out = start;
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i].position_m = sim.balls().position[i];
        out[i].radius_m = target[i];
    }
    return out;
}

}  // namespace crushlab
