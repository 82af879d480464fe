#pragma once
/// \file Seeded random ball sets: a non-overlapping cloud in a box, and a dense packing grown in a box.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "model/ball_store.hpp"

namespace crushlab {

/// A seeded cloud of balls with diameters uniform by number in [d_min, d_max].
struct CloudSpec {
    std::size_t count = 0;             ///< number of balls
    double diameter_min_m = 0.0;       ///< smallest diameter [m] > 0
    double diameter_max_m = 0.0;       ///< largest diameter [m] ≥ diameter_min_m
    double density_kg_per_m3 = 2650;   ///< ball density [kg/m³]
    Vec3 box_min_m, box_max_m;         ///< the region the balls lie wholly inside [m]
    std::uint64_t seed = 1;            ///< random seed
    std::uint64_t first_id = 1;        ///< id of the first ball; the others follow
};

/// Places the balls one by one at random points where they overlap nothing (random sequential
/// addition, up to 1,000 tries per ball). Throws InputError when the region is too small.
std::vector<BallSpec> random_cloud(const CloudSpec& spec);

/// Reorders the balls along a Z-order (Morton) curve of their centres and renumbers their ids from
/// first_id in that order, so that balls near in space are near in memory (and contact pairs, which are
/// ordered by id, are visited in space order): the step then reads memory far more locally.
void sort_spatially(std::vector<BallSpec>& balls, std::uint64_t first_id = 1);

/// Side of the cube that holds balls of these diameters at the given porosity.
double cube_side_for_porosity(std::size_t count, double d_min, double d_max, double porosity);

/// A dense random packing in the cube [0, side]³: a cloud at low density is grown to full size in a
/// frictionless box with damping until in equilibrium (largest overlap ≤ 1 % of d_min or the step cap).
/// Deterministic for a given seed. The returned balls are at rest.
std::vector<BallSpec> dense_packing(std::size_t count, double d_min, double d_max, double porosity,
                                    std::uint64_t seed, double& side_m);

}  // namespace crushlab
