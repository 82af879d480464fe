// An undamped, frictionless elastic gas in a box of walls conserves its total energy
// (kinetic + elastic) with the leap-frog integrator: no drift over 1e5 steps.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.hpp"
#include "engine/simulation.hpp"
#include "genesis/random_packing.hpp"

namespace crushlab {
namespace {

TEST(ElasticGas, TotalEnergyDoesNotDriftOver1e5Steps) {
    const double modulus = 1e7, density = 2650, d_min = 1.0e-3, d_max = 1.6e-3, box = 0.016;
    // Shortest contact period: the smallest pair, its half-period π·√(m*/k_n) — 50 steps within it.
    const double m_min = density * std::numbers::pi / 6.0 * std::pow(d_min, 3);
    const double kn_min_pair = std::numbers::pi * std::pow(0.5 * d_min, 2) * modulus / d_min;
    const double kn_wall = std::numbers::pi * 0.5 * d_min * modulus;
    const double period = std::numbers::pi * std::sqrt(std::min(0.5 * m_min / kn_min_pair, m_min / kn_wall));

    SimulationSettings s;
    s.linear = {modulus, 1.0, 0.0};
    s.fixed_time_step_s = period / 50.0;
    Simulation sim(s);
    CloudSpec cloud{1000, d_min, d_max, density, {0, 0, 0}, {box, box, box}, 3, 1};
    Rng rng(99);
    for (BallSpec b : random_cloud(cloud)) {
        b.velocity_m_per_s = {rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2)};
        sim.balls().add(b);
    }
    for (const Wall& w : box_walls({}, {box, box, box})) sim.add_wall(w);
    const BallStore& b = sim.balls();
    // Energy at the step's time t: elastic energy from x(t) and kinetic energy from the mean of the
    // half-step velocities v(t − Δt/2) and v(t + Δt/2).
    std::vector<Vec3> v_old;
    auto total_energy = [&]() {
        v_old = b.velocity;
        sim.step();
        double kinetic = 0.0;
        for (std::size_t i = 0; i < b.size(); ++i)
            kinetic += 0.5 * b.mass[i] * norm2((v_old[i] + b.velocity[i]) * 0.5);
        return kinetic + sim.elastic_energy_j();
    };
    const int window = 2000, steps = 100000;
    double first = 0.0, last = 0.0;
    std::size_t contacts_seen = 0;
    for (int k = 0; k < steps; ++k) {
        if (k < window) {
            first += total_energy();
        } else if (k >= steps - window) {
            last += total_energy();
        } else {
            sim.step();
        }
        if (k % 1000 == 0) contacts_seen += sim.touching_contacts();
    }
    ASSERT_GT(contacts_seen, 100u);  // collisions happen all along
    EXPECT_LT(std::abs(last - first) / first, 1e-4);
}

}  // namespace
}  // namespace crushlab
