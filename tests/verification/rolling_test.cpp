// A ball launched without spin on a frictional wall slides until v = R·ω. Rigid-body mechanics:
// t* = 2·v0/(7·μ·g) and v* = 5/7·v0 (the 2/7 rule for a solid sphere).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/simulation.hpp"

namespace crushlab {
namespace {

struct RollingCase {
    double friction, speed;
};

void PrintTo(const RollingCase& c, std::ostream* os) { *os << "mu " << c.friction << ", v0 " << c.speed << " m/s"; }

class SlidingToRolling : public ::testing::TestWithParam<RollingCase> {};

TEST_P(SlidingToRolling, SlidingEndsAtTheRigidBodyTimeAndSpeed) {
    const auto [mu, v0] = GetParam();
    const double radius = 1e-3, density = 2650, modulus = 1e8, g = 9.81;
    SimulationSettings s;
    s.linear = {modulus, 1.0, mu};
    s.gravity_m_per_s2 = {0, 0, -g};
    Simulation sim(s);
    BallSpec b;
    b.id = 1;
    b.radius_m = radius;
    b.density_kg_per_m3 = density;
    const double m = density * 4.0 / 3.0 * std::numbers::pi * std::pow(radius, 3);
    const double kn = std::numbers::pi * radius * modulus;
    b.position_m = {0, 0, radius - m * g / kn};  // resting at its equilibrium overlap
    b.velocity_m_per_s = {v0, 0, 0};
    sim.balls().add(b);
    Wall w;
    w.name = "floor";
    w.normal = {0, 0, 1};
    sim.add_wall(w);

    const double t_star = 2.0 * v0 / (7.0 * mu * g);
    double t_end = -1, v_end = 0;
    while (sim.time_s() < 2 * t_star) {
        sim.step();
        const double slip = sim.balls().velocity[0].x - radius * sim.balls().spin[0].y;
        if (slip < 1e-3 * v0) {
            t_end = sim.time_s();
            v_end = sim.balls().velocity[0].x;
            break;
        }
    }
    ASSERT_GT(t_end, 0);
    EXPECT_NEAR(t_end / t_star, 1.0, 0.01);
    EXPECT_NEAR(v_end / (5.0 / 7.0 * v0), 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Friction, SlidingToRolling,
                         ::testing::Values(RollingCase{0.3, 1.0}, RollingCase{0.1, 0.2}, RollingCase{0.7, 2.0}));

}  // namespace
}  // namespace crushlab
