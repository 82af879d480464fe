// Flat-joint stiffnesses against closed form (flat-joint.md §9) and objectivity of the stored state under
// rigid motion of a preloaded pair (§2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "contact/joint_pair.hpp"

namespace crushlab {
namespace {

using testing::joint_load;
using testing::joint_pair;
using testing::strong_joint;

constexpr double kPi = std::numbers::pi;

// Unequal balls: R̄ = min(R1, R2) = 1 mm, L = R1 + R2 = 2.5 mm.
constexpr double kR1 = 1.5e-3, kR2 = 1.0e-3, kDt = 1e-8;
constexpr int kSteps = 1000;

double kn_per_area() { return strong_joint().effective_modulus_pa / (kR1 + kR2); }

/// Runs kSteps with ball 2 moving at the given velocity and spin.
Simulation driven(const Vec3& v, const Vec3& w) {
    Simulation sim = joint_pair(strong_joint(), kR1, kR2, kDt);
    sim.balls().velocity[1] = v;
    sim.balls().spin[1] = w;
    sim.run(kSteps);
    return sim;
}

TEST(FlatJointStiffness, NormalIsKnTimesArea) {
    for (double sign : {1.0, -1.0}) {
        const Simulation sim = driven({sign * 1e-3, 0, 0}, {});
        const double opening = sign * 1e-3 * kSteps * kDt;  // the imposed displacement
        const double expected = -kn_per_area() * kPi * kR2 * kR2 * opening;  // force on ball 2 along n
        EXPECT_NEAR(sim.contact_force(1).x / expected, 1.0, 1e-9);
    }
}

TEST(FlatJointStiffness, ShearIsKsTimesArea) {
    const Simulation sim = driven({0, 1e-3, 0}, {});
    const double slide = 1e-3 * kSteps * kDt;
    const double ks = kn_per_area() / strong_joint().stiffness_ratio;
    EXPECT_NEAR(sim.contact_force(1).y / (-ks * kPi * kR2 * kR2 * slide), 1.0, 1e-9);
}

TEST(FlatJointStiffness, BendingIsKnTimesPiR4Over4) {
    // Ball 2 turns about z (in the joint plane) about its centre: bend θ = ω·t.
    const double omega = 0.2;
    const Simulation sim = driven({}, {0, 0, omega});
    const double theta = omega * kSteps * kDt;
    const double expected = -kn_per_area() * kPi * std::pow(kR2, 4) / 4.0 * theta;
    EXPECT_NEAR(joint_load(sim).moment_n_m.z / expected, 1.0, 1e-9);
}

TEST(FlatJointStiffness, TwistingIsKsTimesSumOfAreaTimesCentroidRadiusSquared) {
    const double omega = 0.2;
    const Simulation sim = driven({}, {omega, 0, 0});
    const double theta = omega * kSteps * kDt;
    // N_α = 3 sectors of half-angle h = π/3: A_e = πR̄²/3, ρ_e = (2/3)·R̄·sin(h)/h.
    const double h = kPi / 3.0, area = kPi * kR2 * kR2 / 3.0, rho = 2.0 / 3.0 * kR2 * std::sin(h) / h;
    const double ks = kn_per_area() / strong_joint().stiffness_ratio;
    const double expected = -ks * 3.0 * area * rho * rho * theta;
    EXPECT_NEAR(joint_load(sim).moment_n_m.x / expected, 1.0, 1e-9);
}

/// Components of v in the frame (e0, e1, e2).
Vec3 in_frame(const Vec3& v, const Vec3 frame[3]) { return {dot(v, frame[0]), dot(v, frame[1]), dot(v, frame[2])}; }

TEST(FlatJointTimeStep, CountsAnOverlappingJoinedPairByItsJointOnly) {
    // flat-joint.md, "Time step": k_n·A for translation and k_n·πR̄⁴/4 + k_s·πR̄⁴/2 + k_s·A·ℓ² for rotation,
    // with no linear-contact stiffness although the balls overlap; a ball's bound is never below one
    // nominal contact with a like ball (linear k_n = π·r·E*/2, k_s = k_n/κ*).
    constexpr double overlap = 2e-5;
    Simulation sim = joint_pair(strong_joint(), kR1, kR2, kDt, -overlap);
    sim.step();
    const FlatJointParams p = strong_joint();
    const double area = kPi * kR2 * kR2, kn = kn_per_area(), ks = kn / p.stiffness_ratio;
    double expected = 1e300;
    for (double r : {kR1, kR2}) {
        const double mass = 2650.0 * 4.0 / 3.0 * kPi * r * r * r, inertia = 0.4 * mass * r * r;
        const double lever = r - 0.5 * overlap;
        const double nominal_kn = kPi * r * p.effective_modulus_pa / 2.0, nominal_ks = nominal_kn / p.stiffness_ratio;
        const double kt = std::max(kn * area, nominal_kn);
        const double kr = std::max(kn * area * kR2 * kR2 / 4.0 + ks * area * kR2 * kR2 / 2.0 + ks * area * lever * lever,
                                   nominal_ks * r * r);
        expected = std::min({expected, std::sqrt(mass / kt), std::sqrt(inertia / kr)});
    }
    EXPECT_NEAR(sim.critical_time_step_s() / expected, 1.0, 1e-12);
}

TEST(FlatJointObjectivity, PreloadedPairTurnedAndTranslatedRigidlyKeepsItsState) {
    Simulation sim = joint_pair(strong_joint(), kR1, kR2, kDt);
    BallStore& b = sim.balls();
    // Preload: compression, shear, bend and twist all at once.
    b.velocity[1] = {-2e-3, 1e-3, 0.5e-3};
    b.spin[1] = {0.3, 0.2, -0.4};
    sim.run(500);
    // Translate the pair rigidly.
    b.velocity[0] = b.velocity[1] = {0.01, -0.02, 0.03};
    b.spin[0] = b.spin[1] = {};
    sim.run(200);
    b.velocity[0] = b.velocity[1] = {};
    const JointTable& t = sim.joints();
    const Vec3 frame0[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const Vec3 bend0 = in_frame(t.in_space(0, t.bend_rad[0]), frame0);
    const Vec3 slide0 = in_frame(t.in_space(0, t.shear_displacement_m[0]), frame0);
    Vec3 shear0[3];
    for (int e = 0; e < 3; ++e) shear0[e] = in_frame(t.in_space(0, t.element_shear_n[t.element(0, e)]), frame0);
    const double gap0 = t.surface_gap_m[0];
    ASSERT_GT(norm(bend0), 1e-6);
    ASSERT_GT(norm(slide0), 1e-9);
    ASSERT_LT(gap0, -1e-10);

    // A quarter turn about an oblique axis through a point off the pair, in 1,000 steps.
    const Vec3 axis = normalized({1, 2, 3});
    const Vec3 point{0.003, -0.002, 0.001};
    const int steps = 1000;
    const double rate = kPi / 2 / (steps * kDt);
    for (std::size_t i = 0; i < 2; ++i) sim.balls().set_rigid_rotation(i, axis, point, rate, sim.time_s());
    sim.run(steps);
    // The last forces were evaluated at the pose after steps − 1 increments: the pair frame turned by that.
    const Vec3 turn = axis * (rate * (steps - 1) * kDt);
    const Vec3 frame[3] = {rotate_by_vector(frame0[0], turn), rotate_by_vector(frame0[1], turn),
                           rotate_by_vector(frame0[2], turn)};
    auto expect_same = [](const Vec3& now, const Vec3& before, const char* what) {
        EXPECT_NEAR(norm(now - before) / norm(before), 0.0, 1e-9) << what;
    };
    expect_same(in_frame(t.in_space(0, t.bend_rad[0]), frame), bend0, "bend rotation");
    expect_same(in_frame(t.in_space(0, t.shear_displacement_m[0]), frame), slide0, "shear displacement");
    for (int e = 0; e < 3; ++e) expect_same(in_frame(t.in_space(0, t.element_shear_n[t.element(0, e)]), frame), shear0[e], "element shear");
    EXPECT_NEAR(t.surface_gap_m[0] / gap0, 1.0, 1e-9);
}

TEST(FlatJointMaterial, AReassignedMaterialCarriesTheElementsOnAsIfItHadBeenThereFromTheStart) {
    // Elastic elements under a prescribed motion: their forces are the stiffness times the displacement
    // history, so a table built with material A and given material B mid-way must hold what a pair with
    // B from the start holds (calibration reuses one bonded packing this way).
    FlatJointParams a = strong_joint(), b = strong_joint();
    b.effective_modulus_pa = 1.7 * a.effective_modulus_pa;
    b.stiffness_ratio = 2.6;
    b.friction = 0.3;
    b.bond_tensile_strength_pa = 2e12;
    b.bond_cohesion_pa = 3e12;
    b.bond_friction_angle_deg = 40.0;
    Simulation first = joint_pair(a, kR1, kR2, kDt), only = joint_pair(b, kR1, kR2, kDt);
    for (Simulation* s : {&first, &only}) {
        s->balls().velocity[1] = {-2e-3, 1e-3, 0.5e-3};
        s->balls().spin[1] = {0.3, 0.2, -0.4};
        s->run(250);
    }
    JointTable t = first.joints();
    reassign_joint_material(t, a, b);
    first.adopt_flat_joints(t, b);
    for (Simulation* s : {&first, &only}) s->run(250);
    const JointTable &x = first.joints(), &y = only.joints();
    EXPECT_DOUBLE_EQ(x.normal_stiffness[0], b.effective_modulus_pa / (kR1 + kR2));
    EXPECT_DOUBLE_EQ(x.tensile_strength_pa[0], 2e12);
    EXPECT_DOUBLE_EQ(x.cohesion_pa[0], 3e12);
    EXPECT_NEAR(x.tan_friction_angle[0], std::tan(40.0 * kPi / 180.0), 1e-15);
    EXPECT_EQ(first.flat_joint_params().friction, 0.3);
    for (int e = 0; e < x.elements_per_joint; ++e) {
        const std::size_t k = x.element(0, e);
        const double nx = element_normal_force(x, 0, e), ny = element_normal_force(y, 0, e);
        ASSERT_GT(std::abs(ny), 1e-3);
        EXPECT_NEAR(nx, ny, 1e-9 * std::abs(ny));
        const Vec2 mx = element_moments(x, 0, e), my = element_moments(y, 0, e);
        EXPECT_NEAR(mx.x, my.x, 1e-9 * std::abs(my.x) + 1e-18);
        EXPECT_NEAR(mx.y, my.y, 1e-9 * std::abs(my.y) + 1e-18);
        const Vec2 ds = x.element_shear_n[k] - y.element_shear_n[k];
        EXPECT_LT(std::hypot(ds.x, ds.y), 1e-9 * std::hypot(y.element_shear_n[k].x, y.element_shear_n[k].y)) << e;
    }
}

}  // namespace
}  // namespace crushlab
