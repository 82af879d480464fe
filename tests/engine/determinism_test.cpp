#include <gtest/gtest.h>

#include "core/parallel.hpp"
#include "core/rng.hpp"
#include "engine/simulation.hpp"
#include "genesis/random_packing.hpp"

namespace crushlab {
namespace {

/// A frictional, damped cloud falling into a box: contacts form, slide and break all the time.
Simulation falling_cloud() {
    SimulationSettings s;
    s.linear = {1e6, 1.5, 0.4};
    s.damping = 0.3;
    s.gravity_m_per_s2 = {0, 0, -9.81};
    Simulation sim(s);
    CloudSpec cloud{1200, 1.0e-3, 1.6e-3, 2650, {0, 0, 0}, {0.02, 0.02, 0.04}, 5, 1};
    Rng rng(17);
    for (BallSpec b : random_cloud(cloud)) {
        b.velocity_m_per_s = {rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)};
        b.spin_rad_per_s = {rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)};
        sim.balls().add(b);
    }
    for (const Wall& w : box_walls({}, {0.02, 0.02, 0.05})) sim.add_wall(w);
    return sim;
}

TEST(Determinism, OneAndTwoThreadsGiveBitwiseIdenticalPositions) {
    set_thread_count(1);
    Simulation one = falling_cloud();
    one.run(10000);
    set_thread_count(2);
    Simulation two = falling_cloud();
    two.run(10000);
    ASSERT_GT(one.touching_contacts(), 1000u);  // the test must exercise contacts
    ASSERT_EQ(one.balls().size(), two.balls().size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < one.balls().size(); ++i) {
        differing += !(one.balls().position[i] == two.balls().position[i]);
        differing += !(one.balls().spin[i] == two.balls().spin[i]);
    }
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(one.time_s(), two.time_s());
    EXPECT_EQ(one.walls()[4].force_n, two.walls()[4].force_n);
}

}  // namespace
}  // namespace crushlab
