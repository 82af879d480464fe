// The linear parallel bond's reference law against closed form (docs/parallel-bond.md §9): the four elastic
// stiffnesses, the tension and shear breaks with the moments' contribution, PFC's shear strength under a held
// compression, β̄ = 0, the linear part in parallel and after the break, objectivity, and the energy balance.
// The law is driven directly with prescribed kinematics of one pair (no engine); every expected number is
// computed here from the parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "contact/parallel_bond.hpp"
#include "core/rng.hpp"

namespace crushlab {
namespace {

constexpr double kPi = std::numbers::pi;
// Unequal balls along x: R̄ = λ̄·min(R1, R2) = 0.8 mm, L = R1 + R2 = 2.5 mm.
constexpr double kR1 = 1.5e-3, kR2 = 1.0e-3, kLambda = 0.8;
const Vec3 kNormal{1, 0, 0};

ParallelBondParams strong_bond() {
    ParallelBondParams p;
    p.effective_modulus_pa = 1e9;
    p.stiffness_ratio = 2.0;
    p.friction = 0.5;
    p.bond_effective_modulus_pa = 2e9;
    p.bond_stiffness_ratio = 2.5;
    p.bond_tensile_strength_pa = 1e12;  // unbreakable unless a test lowers it
    p.bond_cohesion_pa = 1e12;
    p.bond_friction_angle_deg = 30.0;
    p.radius_multiplier = kLambda;
    p.moment_contribution = 1.0;
    return p;
}

/// The closed forms of docs/parallel-bond.md §2, computed from the parameters alone.
struct ClosedForm {
    double radius, area, inertia, polar, kn, ks, linear_kn, linear_ks;
    explicit ClosedForm(const ParallelBondParams& p) {
        radius = p.radius_multiplier * std::min(kR1, kR2);
        area = kPi * radius * radius;
        inertia = kPi * std::pow(radius, 4) / 4.0;
        polar = kPi * std::pow(radius, 4) / 2.0;
        kn = p.bond_effective_modulus_pa / (kR1 + kR2);
        ks = kn / p.bond_stiffness_ratio;
        linear_kn = kPi * kR2 * kR2 * p.effective_modulus_pa / (kR1 + kR2);
        linear_ks = linear_kn / p.stiffness_ratio;
    }
};

/// The relative motion of ball 2 with respect to ball 1 in one step.
struct Increment {
    double normal_m = 0;   ///< Δδ_n, > 0 opening
    Vec3 shear_m;          ///< Δδ_s (in the plane x = const)
    double twist_rad = 0;  ///< Δθ_t about x
    Vec3 bend_rad;         ///< Δθ_b (in the plane)
};

/// One bonded pair along x whose kinematics the test prescribes; the bond is installed at the surface gap
/// gap_m (positive: the balls do not touch, so the linear part stays off until the pair closes by gap_m).
class BondedPair {
public:
    BondedPair(const ParallelBondParams& p, double gap_m) : p_(p), gap_(gap_m) {
        bond = make_parallel_bond(p, kR1, kR2, kNormal, {p.bond_tensile_strength_pa, p.bond_cohesion_pa});
    }

    ParallelBondStepResult step(const Increment& d) {
        opening_ += d.normal_m;
        ParallelBondKinematics k;
        k.normal = kNormal;
        k.contact_point_m = {kR1 + 0.5 * (gap_ + opening_), 0, 0};
        k.shear_increment_m = d.shear_m;
        k.normal_increment_m = d.normal_m;
        k.bend_increment_rad = d.bend_rad;
        k.twist_increment_rad = d.twist_rad;
        k.overlap_m = -(gap_ + opening_);
        last = parallel_bond_step(bond, k, p_, events);
        return last;
    }

    /// Steps n times with the same increment.
    void run(const Increment& d, int n) {
        for (int i = 0; i < n; ++i) step(d);
    }

    /// Steps with the same increment until the bond breaks (at most max_steps); returns the number of steps
    /// taken, the breaking one included, and keeps the result of the last intact step in before_break.
    int run_until_break(const Increment& d, int max_steps) {
        for (int i = 1; i <= max_steps; ++i) {
            const ParallelBondStepResult previous = last;
            step(d);
            if (last.broke) {
                before_break = previous;
                return i;
            }
        }
        return -1;
    }

    ParallelBond bond;
    std::vector<ParallelBondBreak> events;
    ParallelBondStepResult last, before_break;

private:
    ParallelBondParams p_;
    double gap_;
    double opening_ = 0;
};

constexpr int kSteps = 1000;
constexpr double kGap = 1e-4;  // installed apart: the linear part never acts in the elastic tests

TEST(ParallelBondSection, IsTheDiskOfLambdaTimesTheSmallerRadius) {
    const ParallelBondSection s = parallel_bond_section(kLambda, kR1, kR2);
    const double r = 0.8e-3;
    EXPECT_NEAR(s.radius_m / r, 1.0, 1e-15);
    EXPECT_NEAR(s.area_m2 / (kPi * r * r), 1.0, 1e-15);
    EXPECT_NEAR(s.inertia_m4 / (kPi * r * r * r * r / 4), 1.0, 1e-15);
    EXPECT_NEAR(s.polar_inertia_m4 / (kPi * r * r * r * r / 2), 1.0, 1e-15);
}

TEST(ParallelBondStiffness, NormalIsKnTimesArea) {
    const ClosedForm c(strong_bond());
    for (double sign : {1.0, -1.0}) {
        BondedPair pair(strong_bond(), kGap);
        Increment d;
        d.normal_m = sign * 1e-9;
        pair.run(d, kSteps);
        const double opening = sign * 1e-9 * kSteps;
        const double expected = -c.kn * c.area * opening;  // force on ball 2 along n
        EXPECT_NEAR(pair.last.force_n.x / expected, 1.0, 1e-9);
        EXPECT_NEAR(pair.bond.bond_normal_force_n / (c.kn * c.area * opening), 1.0, 1e-9);
        EXPECT_EQ(pair.last.linear_force_n, Vec3{});
    }
}

TEST(ParallelBondStiffness, ShearIsKsTimesArea) {
    const ClosedForm c(strong_bond());
    BondedPair pair(strong_bond(), kGap);
    Increment d;
    d.shear_m = {0, 0.6e-9, -0.8e-9};
    pair.run(d, kSteps);
    const Vec3 slide = d.shear_m * kSteps;
    const Vec3 expected = slide * (-c.ks * c.area);
    EXPECT_NEAR(norm(pair.last.force_n - expected) / norm(expected), 0.0, 1e-9);
}

TEST(ParallelBondStiffness, TwistIsKsTimesPolarInertia) {
    const ClosedForm c(strong_bond());
    BondedPair pair(strong_bond(), kGap);
    Increment d;
    d.twist_rad = 1e-6;
    pair.run(d, kSteps);
    const double expected = -c.ks * c.polar * 1e-6 * kSteps;
    EXPECT_NEAR(pair.last.moment_n_m.x / expected, 1.0, 1e-9);
    EXPECT_EQ(pair.last.force_n, Vec3{});
}

TEST(ParallelBondStiffness, BendingIsKnTimesInertia) {
    const ClosedForm c(strong_bond());
    BondedPair pair(strong_bond(), kGap);
    Increment d;
    d.bend_rad = {0, 0.8e-6, 0.6e-6};
    pair.run(d, kSteps);
    const Vec3 expected = d.bend_rad * (-c.kn * c.inertia * kSteps);
    EXPECT_NEAR(norm(pair.last.moment_n_m - expected) / norm(expected), 0.0, 1e-9);
}

TEST(ParallelBondStrength, PullingApartBreaksInTensionAtSigmaCTimesArea) {
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 1e6;
    const ClosedForm c(p);
    BondedPair pair(p, kGap);
    Increment d;
    d.normal_m = 1.1e-9;  // the breaking opening σ̄_c/k̄_n is 1136.4 such steps: no tie with a step
    const double strength_force = p.bond_tensile_strength_pa * c.area;
    const double step_force = c.kn * c.area * d.normal_m;
    const int steps = pair.run_until_break(d, 5000);
    EXPECT_EQ(steps, static_cast<int>(std::ceil(strength_force / step_force)));
    // The trial force that broke it is within one step's increment above σ̄_c·πR̄², the last intact one below.
    const double trial = c.kn * c.area * d.normal_m * steps;
    EXPECT_GE(trial, strength_force);
    EXPECT_LT(trial - step_force, strength_force);
    EXPECT_NEAR(-pair.before_break.force_n.x / (trial - step_force), 1.0, 1e-9);
    ASSERT_EQ(pair.events.size(), 1u);
    const ParallelBondBreak& ev = pair.events[0];
    EXPECT_EQ(ev.mode, BondBreakMode::Tension);
    EXPECT_NEAR(ev.sigma_pa / (trial / c.area), 1.0, 1e-9);
    EXPECT_EQ(ev.tau_pa, 0.0);
    EXPECT_NEAR(ev.energy_j / (trial * trial / (2 * c.kn * c.area)), 1.0, 1e-9);
    EXPECT_NEAR(ev.size_m / (2 * c.radius), 1.0, 1e-15);
    EXPECT_EQ(ev.normal, kNormal);
    EXPECT_NEAR(ev.position_m.x, kR1 + 0.5 * (kGap + d.normal_m * steps), 1e-15);
    // Broken: the bond carries nothing in the step it broke and after; the pair is apart, so nothing at all.
    EXPECT_EQ(pair.last.force_n, Vec3{});
    EXPECT_EQ(pair.bond.status, ParallelBondStatus::BrokenTension);
    pair.run(d, 10);
    EXPECT_EQ(pair.last.force_n, Vec3{});
    EXPECT_EQ(pair.events.size(), 1u);
}

TEST(ParallelBondStrength, PureTwistBreaksInShearAtCohesionTimesPolarInertiaOverBetaRadius) {
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 1e6;
    p.bond_cohesion_pa = 2e6;
    p.moment_contribution = 0.6;
    const ClosedForm c(p);
    BondedPair pair(p, kGap);
    Increment d;
    d.twist_rad = 1.3e-5;
    // τ̄ = β̄·|M̄_t|·R̄/J̄ reaches τ̄_c = c̄ (no normal force) at M̄_t = c̄·J̄/(β̄·R̄).
    const double strength_moment = p.bond_cohesion_pa * c.polar / (p.moment_contribution * c.radius);
    const double step_moment = c.ks * c.polar * d.twist_rad;
    const int steps = pair.run_until_break(d, 5000);
    EXPECT_EQ(steps, static_cast<int>(std::ceil(strength_moment / step_moment)));
    const double trial = step_moment * steps;
    EXPECT_GE(trial, strength_moment);
    EXPECT_LT(trial - step_moment, strength_moment);
    EXPECT_NEAR(-pair.before_break.moment_n_m.x / (trial - step_moment), 1.0, 1e-9);
    ASSERT_EQ(pair.events.size(), 1u);
    EXPECT_EQ(pair.events[0].mode, BondBreakMode::Shear);
    EXPECT_NEAR(pair.events[0].tau_pa / (p.moment_contribution * trial * c.radius / c.polar), 1.0, 1e-9);
    EXPECT_NEAR(pair.events[0].shear_strength_pa / p.bond_cohesion_pa, 1.0, 1e-12);
    EXPECT_EQ(pair.bond.status, ParallelBondStatus::BrokenShear);
    EXPECT_EQ(pair.last.moment_n_m, Vec3{});
}

TEST(ParallelBondStrength, PureBendingBreaksInTensionAtSigmaCTimesInertiaOverBetaRadius) {
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 1e6;
    p.bond_cohesion_pa = 1e6;  // τ̄ stays 0 under pure bending: no shear break whatever c̄
    p.moment_contribution = 0.6;
    const ClosedForm c(p);
    BondedPair pair(p, kGap);
    Increment d;
    d.bend_rad = {0, 0.6 * 2.7e-6, 0.8 * 2.7e-6};
    const double strength_moment = p.bond_tensile_strength_pa * c.inertia / (p.moment_contribution * c.radius);
    const double step_moment = c.kn * c.inertia * 2.7e-6;
    const int steps = pair.run_until_break(d, 5000);
    EXPECT_EQ(steps, static_cast<int>(std::ceil(strength_moment / step_moment)));
    const double trial = step_moment * steps;
    EXPECT_GE(trial, strength_moment);
    EXPECT_LT(trial - step_moment, strength_moment);
    EXPECT_NEAR(norm(pair.before_break.moment_n_m) / (trial - step_moment), 1.0, 1e-9);
    ASSERT_EQ(pair.events.size(), 1u);
    EXPECT_EQ(pair.events[0].mode, BondBreakMode::Tension);
    EXPECT_NEAR(pair.events[0].sigma_pa / (p.moment_contribution * trial * c.radius / c.inertia), 1.0, 1e-9);
}

TEST(ParallelBondStrength, ShearUnderHeldCompressionBreaksAtCohesionPlusMeanCompressionTimesTanPhi) {
    // PFC's shear strength τ̄_c = c̄ − σ·tan φ̄ takes the mean normal stress σ = F̄_n/Ā, not σ̄: a bending
    // moment held with the compression raises σ̄ but leaves τ̄_c. τ̄ counts the twisting moment with β̄.
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 1e6;
    p.bond_cohesion_pa = 2e6;
    p.bond_friction_angle_deg = 30.0;
    p.moment_contribution = 0.7;
    const ClosedForm c(p);
    BondedPair pair(p, kGap);
    const double compression = 5e6, bending_stress = 3e6;  // [Pa]
    Increment press;
    press.normal_m = -compression / c.kn / kSteps;
    pair.run(press, kSteps);
    Increment bend;
    bend.bend_rad = {0, 0, bending_stress / (p.moment_contribution * c.radius * c.kn) / kSteps};
    pair.run(bend, kSteps);
    ASSERT_TRUE(pair.events.empty());
    // Then shear and twist together, compression and bending held.
    Increment slide;
    slide.shear_m = {0, 12e-9, 0};
    slide.twist_rad = 2e-5;
    const double tan_phi = std::tan(30.0 * kPi / 180.0);
    const double shear_strength = p.bond_cohesion_pa + compression * tan_phi;
    // τ̄ grows each step by k̄_s·Ā·|Δδ_s|/Ā + β̄·k̄_s·J̄·Δθ_t·R̄/J̄.
    const double step_tau = c.ks * 12e-9 + p.moment_contribution * c.ks * 2e-5 * c.radius;
    const int steps = pair.run_until_break(slide, 5000);
    EXPECT_EQ(steps, static_cast<int>(std::ceil(shear_strength / step_tau)));
    ASSERT_EQ(pair.events.size(), 1u);
    const ParallelBondBreak& ev = pair.events[0];
    EXPECT_EQ(ev.mode, BondBreakMode::Shear);
    EXPECT_NEAR(ev.shear_strength_pa / shear_strength, 1.0, 1e-9);
    EXPECT_NEAR(ev.sigma_pa / (bending_stress - compression), 1.0, 1e-9);
    EXPECT_GE(ev.tau_pa, shear_strength);
    EXPECT_LT(ev.tau_pa - step_tau, shear_strength);
    EXPECT_NEAR(ev.tau_pa / (step_tau * steps), 1.0, 1e-9);
}

TEST(ParallelBondStrength, ZeroMomentContributionLeavesTheMomentsOutOfTheStresses) {
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 1e6;
    p.bond_cohesion_pa = 2e6;
    p.moment_contribution = 0.0;
    const ClosedForm c(p);
    BondedPair pair(p, kGap);
    // Twist and bend to 100 times the moments that would break the bond with β̄ = 1.
    Increment turn;
    turn.twist_rad = 100 * p.bond_cohesion_pa / (c.radius * c.ks) / kSteps;
    turn.bend_rad = {0, 100 * p.bond_tensile_strength_pa / (c.radius * c.kn) / kSteps, 0};
    pair.run(turn, kSteps);
    EXPECT_TRUE(pair.events.empty());
    EXPECT_NEAR(pair.last.moment_n_m.x / (-c.ks * c.polar * turn.twist_rad * kSteps), 1.0, 1e-9);
    // Then a pull with the moments held breaks it where a pull alone does: σ̄ = F̄_n/Ā.
    Increment pull;
    pull.normal_m = 1.1e-9;
    const int steps = pair.run_until_break(pull, 5000);
    EXPECT_EQ(steps, static_cast<int>(std::ceil(p.bond_tensile_strength_pa / (c.kn * pull.normal_m))));
    ASSERT_EQ(pair.events.size(), 1u);
    EXPECT_EQ(pair.events[0].mode, BondBreakMode::Tension);
    EXPECT_NEAR(pair.events[0].sigma_pa / (c.kn * pull.normal_m * steps), 1.0, 1e-9);
    EXPECT_EQ(pair.events[0].tau_pa, 0.0);
}

TEST(ParallelBondStrength, ComparisonsIncludeEqualitySoZeroStrengthsBreakAtOnceUnlessCompressed) {
    // docs/parallel-bond.md §4 [choice]: σ̄ ≥ σ̄_c and τ̄ ≥ τ̄_c break. An unloaded bond has σ̄ = τ̄ = 0.
    Increment none;
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 0.0;
    BondedPair tension(p, kGap);
    tension.step(none);
    ASSERT_EQ(tension.events.size(), 1u);
    EXPECT_EQ(tension.events[0].mode, BondBreakMode::Tension);
    p = strong_bond();
    p.bond_cohesion_pa = 0.0;
    BondedPair shear(p, kGap);
    shear.step(none);
    ASSERT_EQ(shear.events.size(), 1u);
    EXPECT_EQ(shear.events[0].mode, BondBreakMode::Shear);
    // Compressed from its first step (φ̄ = 30°), a zero-cohesion bond holds: τ̄ = 0 < −σ·tan φ̄.
    BondedPair pressed(p, kGap);
    Increment press;
    press.normal_m = -1e-9;
    pressed.run(press, 10);
    EXPECT_TRUE(pressed.events.empty());
}

TEST(ParallelBondLinearPart, ActsInParallelWhileBondedAndAloneAsAFrictionalContactAfterTheBreak) {
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 1e6;
    p.bond_cohesion_pa = 1e6;
    p.bond_friction_angle_deg = 0.0;
    p.friction = 0.5;
    const ClosedForm c(p);
    BondedPair pair(p, 0.0);  // installed touching: every closing is an overlap
    Increment press;
    press.normal_m = -1e-9;
    pair.run(press, kSteps);
    const double overlap = 1e-9 * kSteps;
    // Both parts push ball 2 away: k_n·overlap + k̄_n·Ā·overlap.
    EXPECT_NEAR(pair.last.force_n.x / ((c.linear_kn + c.kn * c.area) * overlap), 1.0, 1e-9);
    EXPECT_NEAR(pair.last.linear_force_n.x / (c.linear_kn * overlap), 1.0, 1e-9);
    // Slide along y until the bond breaks in shear (τ̄_c = c̄ with φ̄ = 0), then on: the linear part alone,
    // sliding at μ·k_n·overlap against the motion.
    Increment slide;
    slide.shear_m = {0, 2e-9, 0};
    const int steps = pair.run_until_break(slide, 5000);
    EXPECT_EQ(steps, static_cast<int>(std::ceil(p.bond_cohesion_pa / (c.ks * 2e-9))));
    ASSERT_EQ(pair.events.size(), 1u);
    EXPECT_EQ(pair.events[0].mode, BondBreakMode::Shear);
    pair.run(slide, 100);
    EXPECT_TRUE(pair.last.sliding);
    EXPECT_NEAR(pair.last.force_n.x / (c.linear_kn * overlap), 1.0, 1e-9);
    EXPECT_NEAR(pair.last.force_n.y / (-p.friction * c.linear_kn * overlap), 1.0, 1e-9);
    EXPECT_EQ(pair.last.moment_n_m, Vec3{});
    // Opened past contact it carries no tension.
    Increment open;
    open.normal_m = 2e-9;
    pair.run(open, kSteps);
    EXPECT_EQ(pair.last.force_n, Vec3{});
}

/// Components of v in the frame (e0, e1, e2).
Vec3 in_frame(const Vec3& v, const Vec3 frame[3]) {
    return {dot(v, frame[0]), dot(v, frame[1]), dot(v, frame[2])};
}

TEST(ParallelBondObjectivity, PreloadedPairTurnedRigidlyKeepsItsForcesAndMomentsInItsOwnFrame) {
    ParallelBondParams p = strong_bond();
    p.friction = 10.0;  // the linear part stays elastic
    BondedPair pair(p, 0.0);
    // Preload: compression (with overlap: the linear part carries a shear force too), shear, twist, bend.
    Increment load;
    load.normal_m = -1e-9;
    load.shear_m = {0, 0.7e-9, -0.4e-9};
    load.twist_rad = 2e-6;
    load.bend_rad = {0, -1e-6, 1.5e-6};
    pair.run(load, 500);
    const ParallelBondStepResult before = pair.last;
    ASSERT_GT(norm(before.linear_force_n - kNormal * dot(before.linear_force_n, kNormal)), 1e-3);
    const Vec3 frame0[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const Vec3 force0 = in_frame(before.bond_force_n, frame0), moment0 = in_frame(before.bond_moment_n_m, frame0);
    const Vec3 linear0 = in_frame(before.linear_force_n, frame0);

    // A quarter turn about an oblique axis in 1,000 steps: the normal turns, the frame turns with the balls'
    // common spin, and there is no relative motion.
    const Vec3 axis = normalized({1, 2, 3});
    const int steps = 1000;
    const double step_angle = kPi / 2 / steps;
    ParallelBondStepResult r;
    std::vector<ParallelBondBreak> events;
    for (int i = 1; i <= steps; ++i) {
        ParallelBondKinematics k;
        k.normal = rotate_by_vector(kNormal, axis * (step_angle * i));
        k.mean_rotation_rad = axis * step_angle;
        k.overlap_m = 500 * 1e-9;
        r = parallel_bond_step(pair.bond, k, p, events);
    }
    ASSERT_TRUE(events.empty());
    const Vec3 turn = axis * (kPi / 2);
    const Vec3 frame[3] = {rotate_by_vector(frame0[0], turn), rotate_by_vector(frame0[1], turn),
                           rotate_by_vector(frame0[2], turn)};
    auto expect_same = [](const Vec3& now, const Vec3& then, const char* what) {
        EXPECT_NEAR(norm(now - then) / norm(then), 0.0, 1e-9) << what;
    };
    expect_same(in_frame(r.bond_force_n, frame), force0, "bond force");
    expect_same(in_frame(r.bond_moment_n_m, frame), moment0, "bond moment");
    expect_same(in_frame(r.linear_force_n, frame), linear0, "linear force");
}

TEST(ParallelBondEnergy, WorkOfTheLoadingIsTheStoredStrainEnergyUntilTheBreak) {
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 4e6;
    p.bond_cohesion_pa = 4e6;
    p.moment_contribution = 0.5;
    const ClosedForm c(p);
    BondedPair pair(p, kGap);
    Increment d;
    d.normal_m = 2e-9;
    d.shear_m = {0, 1e-9, 0.5e-9};
    d.twist_rad = 1e-6;
    d.bend_rad = {0, 0.5e-6, -1e-6};
    // Work done by the loading on the bond, trapezoidal in each step: −½(F_old + F_new)·Δu − ½(M_old + M_new)·Δθ,
    // the force and moment being the bond's on ball 2.
    const Vec3 du = kNormal * d.normal_m + d.shear_m, dtheta = kNormal * d.twist_rad + d.bend_rad;
    double work = 0.0;
    int steps = 0;
    ParallelBondStepResult previous;
    for (; steps < 100000; ++steps) {
        const ParallelBondStepResult now = pair.step(d);
        if (now.broke) break;
        work -= 0.5 * (dot(previous.bond_force_n + now.bond_force_n, du) +
                       dot(previous.bond_moment_n_m + now.bond_moment_n_m, dtheta));
        previous = now;
    }
    ASSERT_EQ(pair.events.size(), 1u);
    ASSERT_GT(steps, 500);
    // Stored energy of the imposed displacements after the last intact step, in closed form.
    const auto stored = [&c, &d](int n) {
        const double dn = d.normal_m * n, tw = d.twist_rad * n;
        return 0.5 * c.kn * c.area * dn * dn + 0.5 * c.ks * c.area * norm2(d.shear_m * n) +
               0.5 * c.ks * c.polar * tw * tw + 0.5 * c.kn * c.inertia * norm2(d.bend_rad * n);
    };
    EXPECT_NEAR(work / stored(steps), 1.0, 0.01);
    // The break reports the energy of the state that broke, one step further; nothing is carried after it.
    EXPECT_NEAR(pair.events[0].energy_j / stored(steps + 1), 1.0, 0.01);
    EXPECT_EQ(pair.last.bond_force_n, Vec3{});
    EXPECT_EQ(pair.last.bond_moment_n_m, Vec3{});
    EXPECT_EQ(parallel_bond_strain_energy(pair.bond), 0.0);
}

TEST(ParallelBondStrengths, DrawsTruncatedNormalStrengthsAndTheMeansWithoutSpread) {
    ParallelBondParams p = strong_bond();
    p.bond_tensile_strength_pa = 1e6;
    p.bond_cohesion_pa = 2e6;
    Rng rng(7);
    const ParallelBondStrengths exact = draw_parallel_bond_strengths(p, rng);
    EXPECT_EQ(exact.tensile_strength_pa, 1e6);
    EXPECT_EQ(exact.cohesion_pa, 2e6);
    p.bond_tensile_strength_std_pa = 0.5e6;  // half the mean: truncation at zero redraws about 2 %
    p.bond_cohesion_std_pa = 0.2e6;
    double sum = 0.0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
        const ParallelBondStrengths s = draw_parallel_bond_strengths(p, rng);
        ASSERT_GE(s.tensile_strength_pa, 0.0);
        ASSERT_GE(s.cohesion_pa, 0.0);
        sum += s.cohesion_pa;
    }
    EXPECT_NEAR(sum / n, 2e6, 4 * 0.2e6 / std::sqrt(n));
}

TEST(ParallelBondMaterial, AReassignedBondHoldsTheStateOfOneBuiltWithTheNewLaw) {
    // A pair loaded in every mode with law a, then given law b, against the same pair built with b: the
    // forces and moments follow the new stiffnesses (the displacements are kept), the strengths the new means.
    ParallelBondParams a = strong_bond(), b = strong_bond();
    b.bond_effective_modulus_pa = 3.4e9;
    b.bond_stiffness_ratio = 1.6;
    b.bond_tensile_strength_pa = 3e11;
    b.bond_cohesion_pa = 5e11;
    b.bond_friction_angle_deg = 40.0;
    Increment d;
    d.normal_m = 2e-8;
    d.shear_m = {0, 3e-8, -1e-8};
    d.twist_rad = 4e-6;
    d.bend_rad = {0, -2e-6, 5e-6};
    BondedPair with_a(a, 1e-5), with_b(b, 1e-5);
    with_a.run(d, 50);
    with_b.run(d, 50);
    ParallelBondTable t;
    t.bond.push_back(with_a.bond);
    reassign_parallel_bond_material(t, a, b);
    const ParallelBond &got = t.bond[0], &want = with_b.bond;
    const auto near = [](double x, double y) { EXPECT_NEAR(x, y, 1e-12 * std::max(std::abs(x), std::abs(y))); };
    ASSERT_GT(std::abs(want.bond_normal_force_n), 0.0);
    near(got.bond_normal_stiffness_pa_per_m, want.bond_normal_stiffness_pa_per_m);
    near(got.bond_shear_stiffness_pa_per_m, want.bond_shear_stiffness_pa_per_m);
    near(got.bond_normal_force_n, want.bond_normal_force_n);
    near(got.bond_shear_force_n.x, want.bond_shear_force_n.x);
    near(got.bond_shear_force_n.y, want.bond_shear_force_n.y);
    near(got.bond_twist_moment_n_m, want.bond_twist_moment_n_m);
    near(got.bond_bending_moment_n_m.x, want.bond_bending_moment_n_m.x);
    near(got.bond_bending_moment_n_m.y, want.bond_bending_moment_n_m.y);
    near(got.tensile_strength_pa, 3e11);
    near(got.cohesion_pa, 5e11);
    near(got.tan_friction_angle, std::tan(40.0 * kPi / 180.0));
    // The linear part is the linear contact's: untouched.
    EXPECT_EQ(got.normal_stiffness_n_per_m, with_a.bond.normal_stiffness_n_per_m);
}

}  // namespace
}  // namespace crushlab
