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

TEST_P(Settling, OverlapIsWeightOverStiffness) {
    const double radius = 1e-3, density = 2650, modulus = 1e6, g = 9.81;
    SimulationSettings s;
    s.linear = {modulus, 1.5, 0.5};
    s.damping = 0.7;
    s.gravity_m_per_s2 = {0, 0, -g};
    Simulation sim(s);
    BallSpec b;
    b.id = 1;
    b.radius_m = radius;
    b.density_kg_per_m3 = density;
    b.position_m = {0.2e-3, -0.1e-3, radius * 1.01};  // dropped from just above the wall
    sim.balls().add(b);
    Wall w;
    w.name = "floor";
    w.shape = GetParam();
    w.normal = {0, 0, 1};
    w.axis_u = {1, 0, 0};
    w.half_extent_u_m = w.half_extent_v_m = w.radius_m = 5e-3;
    sim.add_wall(w);
    sim.run(20000);

    const double m = sim.balls().mass[0];
    const double kn = std::numbers::pi * radius * modulus;
    const double expected = m * g / kn;
    const double overlap = radius - sim.balls().position[0].z;
    EXPECT_NEAR(overlap / expected, 1.0, 1e-6);
    EXPECT_NEAR(sim.walls()[0].normal_force_n() / (m * g), 1.0, 1e-6);
}

TEST(SettlingOnAWallOfItsOwnModulus, OverlapIsWeightOverTheWallsStiffness) {
    // A wall with its own E* (a lab test's platen_modulus_pa): k_n = π·R·E*_wall, whatever the balls' E*.
    const double radius = 1e-3, density = 2650, wall_modulus = 3e6, g = 9.81;
    SimulationSettings s;
    s.linear = {1e6, 1.5, 0.5};
    s.damping = 0.7;
    s.gravity_m_per_s2 = {0, 0, -g};
    Simulation sim(s);
    BallSpec b;
    b.id = 1;
    b.radius_m = radius;
    b.density_kg_per_m3 = density;
    b.position_m = {0, 0, radius * 1.01};
    sim.balls().add(b);
    Wall w;
    w.name = "floor";
    w.normal = {0, 0, 1};
    w.effective_modulus_pa = wall_modulus;
    sim.add_wall(w);
    sim.run(20000);
    const double m = sim.balls().mass[0];
    const double overlap = radius - sim.balls().position[0].z;
    EXPECT_NEAR(overlap / (m * g / (std::numbers::pi * radius * wall_modulus)), 1.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Walls, Settling,
                         ::testing::Values(WallShape::Plane, WallShape::Rectangle, WallShape::Disk),
                         [](const auto& param_info) { return std::string(shape_name(param_info.param)); });

}  // namespace
}  // namespace crushlab
