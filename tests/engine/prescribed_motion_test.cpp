#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/simulation.hpp"

namespace crushlab {
namespace {

SimulationSettings settings() {
    SimulationSettings s;
    s.linear = {1e8, 1.5, 0.5};
    s.fixed_time_step_s = 1e-5;
    return s;
}

BallSpec ball(std::uint64_t id, Vec3 x) {
    BallSpec b;
    b.id = id;
    b.position_m = x;
    b.radius_m = 1e-3;
    b.density_kg_per_m3 = 2650;
    return b;
}

TEST(PrescribedMotion, RigidRotationIsExactAfterAQuarterTurn) {
    Simulation sim(settings());
    const Vec3 p{0.01, 0.0, 0.0};
    const Vec3 x0{0.01, 0.02, 0.005};
    BallSpec b = ball(1, x0);
    const double rate = std::numbers::pi / 2 / (1000 * 1e-5);  // 90° in 1,000 steps
    b.rotation = RigidRotation{{0, 0, 1}, p, rate, x0, 0.0};
    sim.balls().add(b);
    sim.run(1000);
    // Quarter turn about z through p: (x0 − p) = (0, 0.02, 0.005) → (−0.02, 0, 0.005).
    const Vec3 expected = p + Vec3{-0.02, 0.0, 0.005};
    EXPECT_NEAR(norm(sim.balls().position[0] - expected), 0.0, 1e-15);
    EXPECT_EQ(sim.balls().spin[0], (Vec3{0, 0, rate}));
    // Mid-step velocity: tangent, of magnitude Ω·|arm in plane|.
    EXPECT_NEAR(norm(sim.balls().velocity[0]), rate * 0.02, 1e-12 * rate * 0.02);
}

TEST(PrescribedMotion, FixedComponentsHoldTheirValueAndFreeOnesFollowTheForce) {
    Simulation sim(settings());
    BallSpec b = ball(1, {});
    b.velocity_m_per_s = {0.3, 0.0, 0.0};
    b.fixed = kFixVelocityX | kFixSpinZ;
    b.spin_rad_per_s = {0, 0, 2.0};
    b.applied_force_n = {5.0, 0.0, -1e-3};
    b.applied_moment_n_m = {0.0, 0.0, 1.0};
    sim.balls().add(b);
    sim.run(100);
    const double m = sim.balls().mass[0];
    EXPECT_EQ(sim.balls().velocity[0].x, 0.3);
    EXPECT_EQ(sim.balls().spin[0].z, 2.0);
    // Free z: v = F/m·t exactly up to rounding (constant force, leap-frog).
    EXPECT_NEAR(sim.balls().velocity[0].z, -1e-3 / m * 100 * 1e-5, 1e-12);
    EXPECT_NEAR(sim.balls().position[0].x, 0.3 * 100 * 1e-5, 1e-15);
}

}  // namespace
}  // namespace crushlab
