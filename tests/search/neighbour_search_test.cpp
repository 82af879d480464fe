#include "search/neighbour_search.hpp"

#include <gtest/gtest.h>

#include "core/parallel.hpp"
#include "core/rng.hpp"
#include "engine/simulation.hpp"
#include "model/ball_store.hpp"

namespace crushlab {
namespace {

struct SearchCase {
    std::uint64_t seed;
    std::size_t count;
    double box;      // side of the cube the centres are drawn in [m]
    double r_min, r_max;
    double skin;
};

void PrintTo(const SearchCase& c, std::ostream* os) { *os << "seed " << c.seed << ", " << c.count << " balls"; }

class NeighbourSearch : public ::testing::TestWithParam<SearchCase> {};

TEST_P(NeighbourSearch, ReturnsExactlyTheBruteForcePairs) {
    const SearchCase c = GetParam();
    Rng rng(c.seed);
    BallStore balls;
    for (std::size_t k = 0; k < c.count; ++k) {
        BallSpec b;
        b.id = 1000 + rng.below(1u << 30) * 4 + k % 4;  // ids unrelated to insertion order
        if (balls.index_of(b.id)) continue;
        b.position_m = {rng.uniform(0, c.box), rng.uniform(0, c.box), rng.uniform(0, c.box)};
        b.radius_m = rng.uniform(c.r_min, c.r_max);
        b.density_kg_per_m3 = 1000;
        balls.add(b);
    }
    for (int threads : {1, 2}) {
        set_thread_count(threads);
        const auto found = find_ball_pairs(balls, c.skin);
        const auto expected = brute_force_ball_pairs(balls, c.skin);
        ASSERT_GT(expected.size(), 0u);
        EXPECT_EQ(found, expected) << "threads " << threads;
    }
}

INSTANTIATE_TEST_SUITE_P(
    RandomPolydisperse, NeighbourSearch,
    ::testing::Values(SearchCase{1, 2000, 0.05, 0.5e-3, 0.8e-3, 0.1e-3},
                      SearchCase{2, 1500, 0.02, 0.2e-3, 2.0e-3, 0.0},
                      SearchCase{3, 500, 1.0, 1e-3, 0.05, 0.01},      // one huge range of sizes
                      SearchCase{4, 3000, 0.03, 0.5e-3, 0.5e-3, 0.3e-3}));

TEST(ContactTable, ShearHistorySurvivesANeighbourRebuild) {
    // Two balls pressed together and sheared; one run rebuilds the neighbour list every step.
    auto make = [] {
        SimulationSettings s;
        s.linear = {1e8, 1.5, 0.5};
        s.fixed_time_step_s = 1e-7;
        Simulation sim(s);
        BallSpec a, b;
        a.id = 7;
        a.radius_m = 1e-3;
        a.density_kg_per_m3 = 2650;
        a.fixed = kFixVelocityX | kFixVelocityY | kFixVelocityZ;
        b = a;
        b.id = 3;
        b.position_m = {0, 0, 1.999e-3};
        b.velocity_m_per_s = {0.01, 0, -0.001};
        b.fixed = 0;
        b.applied_force_n = {0, 0, -1.0};
        sim.balls().add(a);
        sim.balls().add(b);
        return sim;
    };
    Simulation plain = make(), rebuilt = make();
    for (int k = 0; k < 500; ++k) {
        plain.step();
        rebuilt.invalidate_neighbours();
        rebuilt.step();
    }
    // Had a rebuild dropped the stored shear force, the two runs would differ.
    EXPECT_GT(norm(plain.ball_contacts().shear_force[0]), 1e-3);
    EXPECT_EQ(plain.ball_contacts().shear_force[0], rebuilt.ball_contacts().shear_force[0]);
    EXPECT_GE(rebuilt.neighbour_rebuilds(), 500u);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(plain.balls().position[i], rebuilt.balls().position[i]);
}

}  // namespace
}  // namespace crushlab
