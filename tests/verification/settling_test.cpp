// A ball at rest on a wall under gravity, with local damping: the overlap is m·g/k_n with the ball–wall
// stiffness k_n = π·R²·E*/R (flat-joint.md §6).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "engine/simulation.hpp"

namespace crushlab {
namespace {

const char* shape_name(WallShape s) { return s == WallShape::Plane ? "plane" : s == WallShape::Rectangle ? "rectangle" : "disk"; }

class Settling : public ::testing::TestWithParam<WallShape> {};

constexpr double kRadius = 1e-3, kModulus = 1e6, kG = 9.81;

/// A ball dropped from just above the wall, after 20,000 damped steps.
Simulation settled_on(const Wall& w) {
    SimulationSettings s;
    s.linear = {kModulus, 1.5, 0.5};
    s.damping = 0.7;
    s.gravity_m_per_s2 = {0, 0, -kG};
    Simulation sim(s);
    BallSpec b;
    b.id = 1;
    b.radius_m = kRadius;
    b.density_kg_per_m3 = 2650;
    b.position_m = {0.2e-3, -0.1e-3, kRadius * 1.01};
    sim.balls().add(b);
    sim.add_wall(w);
    sim.run(20000);
    return sim;
}

TEST_P(Settling, OverlapIsWeightOverStiffness) {
    Wall w;
    w.name = "floor";
    w.shape = GetParam();
    w.normal = {0, 0, 1};
    w.axis_u = {1, 0, 0};
    w.half_extent_u_m = w.half_extent_v_m = w.radius_m = 5e-3;
    const Simulation sim = settled_on(w);
    const double m = sim.balls().mass[0];
    const double kn = std::numbers::pi * kRadius * kModulus;
    const double overlap = kRadius - sim.balls().position[0].z;
    EXPECT_NEAR(overlap / (m * kG / kn), 1.0, 1e-6);
    EXPECT_NEAR(sim.walls()[0].normal_force_n() / (m * kG), 1.0, 1e-6);
}

TEST(SettlingOnAWallOfItsOwnModulus, OverlapIsWeightOverTheWallsStiffness) {
    // A wall with its own E* (a lab test's platen_modulus_pa): k_n = π·R·E*_wall, whatever the balls' E*.
    Wall w;
    w.name = "floor";
    w.normal = {0, 0, 1};
    w.effective_modulus_pa = 3 * kModulus;
    const Simulation sim = settled_on(w);
    const double m = sim.balls().mass[0];
    const double overlap = kRadius - sim.balls().position[0].z;
    EXPECT_NEAR(overlap / (m * kG / (std::numbers::pi * kRadius * w.effective_modulus_pa)), 1.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Walls, Settling,
                         ::testing::Values(WallShape::Plane, WallShape::Rectangle, WallShape::Disk),
                         [](const auto& param_info) { return std::string(shape_name(param_info.param)); });

}  // namespace
}  // namespace crushlab
