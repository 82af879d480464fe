// Flat-joint breakage against closed form (flat-joint.md §4, §9): tension, shear under a held normal
// force, bending that breaks the outer element first, sliding of a broken joint, deletion, energy.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "contact/joint_pair.hpp"

namespace crushlab {
namespace {

using testing::joint_pair;
using testing::strong_joint;

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1e-3, kDt = 1e-8;

double kn_per_area(const FlatJointParams& p) { return p.effective_modulus_pa / (2 * kR); }

/// Collects every crack event of a run.
std::vector<CrackEvent> run_collecting(Simulation& sim, std::uint64_t steps, std::vector<CrackEvent> log = {}) {
    for (std::uint64_t s = 0; s < steps; ++s) {
        sim.step();
        log.insert(log.end(), sim.step_cracks().begin(), sim.step_cracks().end());
    }
    return log;
}

TEST(FlatJointBreakage, PullingApartBreaksEveryElementInTensionAtSigmaCTimesArea) {
    FlatJointParams p = strong_joint();
    p.bond_tensile_strength_pa = 1e6;
    p.rings = 2;
    p.sectors = 4;
    Simulation sim = joint_pair(p, kR, kR, kDt);
    const double strength_force = p.bond_tensile_strength_pa * kPi * kR * kR;
    const double breaking_opening = p.bond_tensile_strength_pa / kn_per_area(p);
    // Fast to 99.9 % of the breaking opening, then 1e-12 m a step (1e-6 of it).
    const double fast = 1e-3;
    const auto fast_steps = static_cast<std::uint64_t>(0.999 * breaking_opening / (fast * kDt));
    sim.balls().velocity[1] = {fast, 0, 0};
    std::vector<CrackEvent> log = run_collecting(sim, fast_steps);
    ASSERT_TRUE(log.empty());
    sim.balls().velocity[1] = {1e-12 / kDt, 0, 0};
    double peak = 0.0;
    for (int s = 0; s < 10000 && log.empty(); ++s) {
        peak = std::max(peak, -sim.contact_force(1).x);
        log = run_collecting(sim, 1);
    }
    ASSERT_EQ(log.size(), static_cast<std::size_t>(p.rings * p.sectors));
    for (const CrackEvent& e : log) {
        EXPECT_EQ(e.mode, CrackMode::Tension);
        EXPECT_GE(e.sigma_pa, p.bond_tensile_strength_pa);
        EXPECT_LE(e.sigma_pa / p.bond_tensile_strength_pa - 1.0, 1e-6);
        // A pure opening: no part of the stress comes from bending.
        EXPECT_LE(std::abs(e.sigma_bending_pa), 1e-9 * p.bond_tensile_strength_pa);
    }
    EXPECT_NEAR(peak / strength_force, 1.0, 1e-6);
    EXPECT_EQ(sim.joint_counts().cracks_tension, log.size());
    sim.run(10);
    EXPECT_EQ(sim.contact_force(1).x, 0.0);  // broken and open: no force
}

TEST(FlatJointBreakage, ShearUnderHeldCompressionBreaksAtCohesionPlusFrictionTimesStress) {
    FlatJointParams p = strong_joint();
    p.effective_modulus_pa = 1e11;  // stiff: the pair's frame tilts by only ~2e-5 rad before breaking
    p.bond_cohesion_pa = 1e6;
    p.bond_friction_angle_deg = 30;
    Simulation sim = joint_pair(p, kR, kR, kDt);
    sim.settings().damping = 0.7;
    BallStore& b = sim.balls();
    const double normal_force = 1.0;  // [N], compressive, held by an applied force on ball 2
    b.fixed[1] = testing::kAllFixed & ~kFixVelocityX;
    b.applied_force[1] = {-normal_force, 0, 0};
    sim.run(30000);  // the compression settles under damping
    const double shear_speed = 1e-3;  // 1e-11 m a step
    b.velocity[1].y = shear_speed;
    std::vector<CrackEvent> log;
    for (int s = 0; s < 200000 && log.size() < 3; ++s) log = run_collecting(sim, 1, log);
    ASSERT_EQ(log.size(), 3u);
    const double applied_stress = -normal_force / (kPi * kR * kR);
    const double tan_phi = std::tan(p.bond_friction_angle_deg * kPi / 180.0);
    const double ks = kn_per_area(p) / p.stiffness_ratio;
    for (const CrackEvent& e : log) {
        EXPECT_EQ(e.mode, CrackMode::Shear);
        EXPECT_NEAR(e.sigma_pa / applied_stress, 1.0, 1e-3);
        const double strength = p.bond_cohesion_pa - e.sigma_pa * tan_phi;
        EXPECT_GT(e.tau_pa, strength);
        EXPECT_LE(e.tau_pa, strength + ks * shear_speed * kDt * (1 + 1e-6));  // one step's increment
    }
}

TEST(FlatJointBreakage, BrokenJointUnderCompressionSlidesAtMuTimesNormalForce) {
    FlatJointParams p = strong_joint();
    p.bond_tensile_strength_pa = 0.0;  // every element breaks at the first tension
    Simulation sim = joint_pair(p, kR, kR, kDt);
    BallStore& b = sim.balls();
    b.velocity[1] = {1e-3, 0, 0};
    sim.run(10);
    ASSERT_EQ(sim.joint_counts().bonded_elements, 0u);
    b.velocity[1] = {-1e-3, 0, 0};
    sim.run(1010);  // now closed by 1e-8 m
    b.velocity[1] = {0, 1e-2, 0};
    sim.run(5000);
    // In the joint's own frame: |S| = μ·N, and N = k_n·A times the geometric closure.
    const Vec3 f = sim.contact_force(1);
    const Vec3 n = sim.joints().normal[0];
    const double normal = dot(f, n);  // compression pushes ball 2 along n
    const double shear = norm(f - n * normal);
    EXPECT_NEAR(shear / (p.friction * normal), 1.0, 1e-9);
    const double closure = 2 * kR - norm(b.position[1] - b.position[0]);
    EXPECT_NEAR(normal / (kn_per_area(p) * kPi * kR * kR * closure), 1.0, 1e-3);
}

TEST(FlatJointBreakage, FullyBrokenJointOpenedBeyondTheDeletionGapIsDeleted) {
    FlatJointParams p = strong_joint();
    p.bond_tensile_strength_pa = 0.0;
    p.installation_gap_m = 1e-6;
    Simulation sim = joint_pair(p, kR, kR, kDt);
    sim.balls().velocity[1] = {1.0, 0, 0};  // 1e-8 m a step: deleted after 100 steps past g_i
    sim.run(99);
    EXPECT_EQ(sim.joint_counts().deleted, 0u);
    EXPECT_EQ(sim.ball_contacts().size(), 0u);  // the joined pair takes the joint's law, not the contact table's
    const std::uint64_t rebuilds = sim.neighbour_rebuilds();
    sim.run(3);
    EXPECT_EQ(sim.joint_counts().deleted, 1u);
    // The freed pair is apart, so it waits outside the contact table, without a neighbour search.
    EXPECT_EQ(sim.neighbour_rebuilds(), rebuilds);
    EXPECT_EQ(sim.ball_contacts().size(), 0u);
    EXPECT_EQ(sim.parked_pair_count(), 1u);
    // Back into contact: the pair joins the table as it comes to touch, still without a search, and is a
    // linear contact now (compression, no joint).
    sim.balls().velocity[1] = {-1.0, 0, 0};
    sim.run(120);
    EXPECT_EQ(sim.neighbour_rebuilds(), rebuilds);
    EXPECT_EQ(sim.admitted_pairs(), 1u);
    EXPECT_EQ(sim.parked_pair_count(), 0u);
    ASSERT_EQ(sim.ball_contacts().size(), 1u);
    // The last force was computed before the last step's move of 1e-8 m.
    const double overlap = 2 * kR - sim.balls().position[1].x - 1e-8;
    ASSERT_GT(overlap, 0.0);
    const double kn_linear = kPi * kR * kR * p.effective_modulus_pa / (2 * kR);
    EXPECT_NEAR(sim.contact_force(1).x / (kn_linear * overlap), 1.0, 1e-6);
}

/// Generalised normal forces (N, Σ k_n∫g·y, −Σ k_n∫g·x) from the joint's elements.
Vec3 normal_loads(const Simulation& sim) {
    const JointTable& t = sim.joints();
    Vec3 f;
    for (int e = 0; e < t.elements_per_joint; ++e) {
        const Vec2 m = element_moments(t, 0, e);
        f += Vec3{element_normal_force(t, 0, e), m.y, -m.x};
    }
    return f;
}

TEST(FlatJointBreakage, BendingBreaksTheOuterElementFirstAndTheRestKeepsItsExactStiffness) {
    FlatJointParams p = strong_joint();
    p.bond_tensile_strength_pa = 1e6;
    Simulation sim = joint_pair(p, kR, kR, kDt);
    BallStore& b = sim.balls();
    const JointTable& t = sim.joints();
    // n = x; t1 = y (the axis least aligned with n); t2 = z. Bending ball 2 about +z opens the side
    // x_local < 0, where sector 1 (120°–240°) lies.
    ASSERT_NEAR(t.axis1[0].y, 1.0, 1e-15);
    b.spin[1] = {0, 0, 10.0};
    std::vector<CrackEvent> log;
    for (int s = 0; s < 1000000 && log.empty(); ++s) log = run_collecting(sim, 1);
    ASSERT_EQ(log.size(), 1u);
    EXPECT_EQ(log[0].element, 1);
    EXPECT_EQ(log[0].mode, CrackMode::Tension);
    // A pure rotation: the whole stress is the bending part, k_n·θ·ρ at the centroid, to second order in θ.
    EXPECT_NEAR(log[0].sigma_bending_pa / log[0].sigma_pa, 1.0, 1e-3);
    b.spin[1] = {};
    sim.run(1);

    // Probe the (g_s, θ1, θ2) stiffness column by column with small increments.
    const double kn = kn_per_area(p);
    const Vec3 probes_v[3] = {{1e-3, 0, 0}, {}, {}};
    const Vec3 probes_w[3] = {{}, {0, 1e-1, 0}, {0, 0, 1e-1}};
    double measured[3][3];
    for (int col = 0; col < 3; ++col) {
        const Vec3 before = normal_loads(sim);
        b.velocity[1] = probes_v[col];
        b.spin[1] = probes_w[col];
        const int steps = 100;
        sim.run(steps);
        b.velocity[1] = {};
        b.spin[1] = {};
        sim.run(1);
        const double dq = (col == 0 ? probes_v[0].x : norm(probes_w[col])) * steps * kDt;
        const Vec3 df = normal_loads(sim) - before;
        for (int row = 0; row < 3; ++row) measured[row][col] = df[row] / dq;
    }
    // Reference: k_n ∫ φφᵀ dA over the two bonded sectors (0°–120°, 240°–360°), φ = (1, y, −x), by
    // Gauss–Legendre quadrature in radius and angle (exact for these polynomial and trigonometric terms
    // to rounding with 40 points).
    const double gl_x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
    const double gl_w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891, 0.2369268850561891};
    double reference[3][3] = {};
    for (double lo : {0.0, 4.0 * kPi / 3.0}) {
        const double hi = lo + 2.0 * kPi / 3.0;
        const int panels = 8;
        for (int panel = 0; panel < panels; ++panel) {
            const double a0 = lo + (hi - lo) * panel / panels, a1 = lo + (hi - lo) * (panel + 1) / panels;
            for (int i = 0; i < 5; ++i)
                for (int j = 0; j < 5; ++j) {
                    const double alpha = 0.5 * (a0 + a1) + 0.5 * (a1 - a0) * gl_x[i];
                    const double rho = 0.5 * kR + 0.5 * kR * gl_x[j];
                    const double w = gl_w[i] * 0.5 * (a1 - a0) * gl_w[j] * 0.5 * kR * rho;
                    const double phi[3] = {1.0, rho * std::sin(alpha), -rho * std::cos(alpha)};
                    for (int r = 0; r < 3; ++r)
                        for (int c = 0; c < 3; ++c) reference[r][c] += kn * w * phi[r] * phi[c];
                }
        }
    }
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            const double scale = std::sqrt(std::abs(reference[r][r] * reference[c][c]));
            EXPECT_NEAR(measured[r][c] / scale, reference[r][c] / scale, 1e-9) << "row " << r << " col " << c;
        }
}

TEST(FlatJointEnergy, WorkOfTheLoadingEqualsStoredPlusBrokenPlusSlip) {
    FlatJointParams p = strong_joint();
    p.bond_tensile_strength_pa = 1e4;
    Simulation sim = joint_pair(p, kR, kR, kDt);
    BallStore& b = sim.balls();
    double work = 0.0;
    // Work done on ball 2 by whatever prescribes its motion, against the joint's force (trapezoid rule).
    auto drive = [&](const Vec3& v, const Vec3& w, int steps) {
        b.velocity[1] = v;
        b.spin[1] = w;
        for (int s = 0; s < steps; ++s) {
            const Vec3 f0 = sim.contact_force(1), m0 = sim.balls().moment[1];
            sim.step();
            const Vec3 f1 = sim.contact_force(1), m1 = sim.balls().moment[1];
            work -= 0.5 * (dot(f0 + f1, v) + dot(m0 + m1, w)) * kDt;
        }
    };
    drive({-1e-3, 0, 0}, {}, 2000);        // compress
    drive({1e-3, 5e-4, 0}, {0, 0, 0.2}, 6000);  // open, shear and bend until elements break
    drive({-1e-3, 0, 0}, {}, 6000);        // close again
    drive({0, 2e-3, 0}, {}, 4000);         // slide
    const JointCounts& c = sim.joint_counts();
    ASSERT_GT(c.cracks_tension + c.cracks_shear, 0u);
    ASSERT_GT(c.slip_work_j, 0.0);
    const double accounted = sim.joint_energy_j() + c.breakage_energy_j + c.slip_work_j;
    EXPECT_NEAR(accounted / work, 1.0, 0.01) << "stored " << sim.joint_energy_j() << ", broken "
                                            << c.breakage_energy_j << ", slip " << c.slip_work_j;
}

}  // namespace
}  // namespace crushlab
