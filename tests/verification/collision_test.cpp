// Two balls colliding head-on, undamped: the linear spring gives a contact duration of half its period,
// t_c = π·√(m*/k_n) with m* = m1·m2/(m1 + m2), and a restitution of exactly 1.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/simulation.hpp"

namespace crushlab {
namespace {

struct CollisionCase {
    double r1, r2;        // radii [m]
    double modulus;       // E* [Pa]
    double speed;         // approach speed [m/s]
};

void PrintTo(const CollisionCase& c, std::ostream* os) {
    *os << "R " << c.r1 << "/" << c.r2 << " m, E* " << c.modulus << " Pa, v " << c.speed << " m/s";
}

class HeadOnCollision : public ::testing::TestWithParam<CollisionCase> {};

TEST_P(HeadOnCollision, ContactDurationAndRestitutionMatchTheSpring) {
    const CollisionCase c = GetParam();
    const double density = 2650.0;
    const double m1 = density * 4.0 / 3.0 * std::numbers::pi * std::pow(c.r1, 3);
    const double m2 = density * 4.0 / 3.0 * std::numbers::pi * std::pow(c.r2, 3);
    const double reduced = m1 * m2 / (m1 + m2);
    const double kn = std::numbers::pi * std::pow(std::min(c.r1, c.r2), 2) * c.modulus / (c.r1 + c.r2);
    const double duration = std::numbers::pi * std::sqrt(reduced / kn);

    SimulationSettings s;
    s.linear = {c.modulus, 1.0, 0.0};
    s.fixed_time_step_s = duration / 2000.0;
    Simulation sim(s);
    BallSpec a, b;
    a.id = 1;
    a.radius_m = c.r1;
    a.density_kg_per_m3 = density;
    a.velocity_m_per_s = {c.speed / 2, 0, 0};
    b = a;
    b.id = 2;
    b.radius_m = c.r2;
    const double start_gap = 0.1 * duration * c.speed;  // contact after ~10 % of t_c
    b.position_m = {c.r1 + c.r2 + start_gap, 0, 0};
    b.velocity_m_per_s = {-c.speed / 2, 0, 0};
    sim.balls().add(a);
    sim.balls().add(b);

    auto overlap = [&] { return c.r1 + c.r2 - (sim.balls().position[1].x - sim.balls().position[0].x); };
    double t_in = -1, t_out = -1;
    double prev = overlap(), prev_t = 0.0;
    const double v_before = sim.balls().velocity[1].x - sim.balls().velocity[0].x;
    while (sim.time_s() < 3 * duration && t_out < 0) {
        sim.step();
        const double now = overlap();
        // Interpolated zero crossings of the overlap between step times.
        if (prev <= 0 && now > 0) t_in = prev_t + (sim.time_s() - prev_t) * (-prev) / (now - prev);
        if (prev > 0 && now <= 0) t_out = prev_t + (sim.time_s() - prev_t) * prev / (prev - now);
        prev = now;
        prev_t = sim.time_s();
    }
    ASSERT_GT(t_in, 0);
    ASSERT_GT(t_out, t_in);
    sim.run(10);  // the velocities of the step after separation are the free-flight ones
    const double v_after = sim.balls().velocity[1].x - sim.balls().velocity[0].x;
    EXPECT_NEAR((t_out - t_in) / duration, 1.0, 1e-3);
    EXPECT_NEAR(-v_after / v_before, 1.0, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Spring, HeadOnCollision,
                         ::testing::Values(CollisionCase{1e-3, 1e-3, 1e8, 0.1},
                                           CollisionCase{1e-3, 2.5e-3, 5e9, 1.0},
                                           CollisionCase{0.5e-3, 0.8e-3, 2e10, 0.01}));

}  // namespace
}  // namespace crushlab
