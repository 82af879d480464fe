#include "contact/parallel_bond.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "contact/flat_joint.hpp"  // joint_axis_for: the same in-plane axis as a flat joint's
#include "core/rng.hpp"

namespace crushlab {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 in_plane(const Vec3& v, const Vec3& n) {
    return v - n * dot(v, n);
}

/// The bond's mean normal stress F̄_n/Ā and its stresses at the periphery σ̄, τ̄ (docs/parallel-bond.md §4).
struct BondStresses {
    double mean_normal_pa = 0;  ///< σ = F̄_n/Ā, tension-positive
    double normal_pa = 0;       ///< σ̄ = F̄_n/Ā + β̄·|M̄_b|·R̄/Ī
    double shear_pa = 0;        ///< τ̄ = |F̄_s|/Ā + β̄·|M̄_t|·R̄/J̄
};

BondStresses bond_stresses(const ParallelBond& b, double moment_contribution) {
    const ParallelBondSection& s = b.section;
    BondStresses out;
    out.mean_normal_pa = b.bond_normal_force_n / s.area_m2;
    out.normal_pa =
        out.mean_normal_pa + moment_contribution * norm(b.bond_bending_moment_n_m) * s.radius_m / s.inertia_m4;
    out.shear_pa = norm(b.bond_shear_force_n) / s.area_m2 +
                   moment_contribution * std::abs(b.bond_twist_moment_n_m) * s.radius_m / s.polar_inertia_m4;
    return out;
}

}  // namespace

ParallelBondSection parallel_bond_section(double radius_multiplier, double r1_m, double r2_m) {
    ParallelBondSection s;
    s.radius_m = radius_multiplier * std::min(r1_m, r2_m);
    const double r2 = s.radius_m * s.radius_m;
    s.area_m2 = kPi * r2;
    s.inertia_m4 = kPi * r2 * r2 / 4.0;
    s.polar_inertia_m4 = kPi * r2 * r2 / 2.0;
    return s;
}

ParallelBondStrengths draw_parallel_bond_strengths(const ParallelBondParams& p, Rng& rng) {
    ParallelBondStrengths s;
    s.tensile_strength_pa = rng.normal_non_negative(p.bond_tensile_strength_pa, p.bond_tensile_strength_std_pa);
    s.cohesion_pa = rng.normal_non_negative(p.bond_cohesion_pa, p.bond_cohesion_std_pa);
    return s;
}

ParallelBond make_parallel_bond(const ParallelBondParams& p, double r1_m, double r2_m, const Vec3& n,
                                const ParallelBondStrengths& strengths) {
    ParallelBond b;
    b.section = parallel_bond_section(p.radius_multiplier, r1_m, r2_m);
    const double length = r1_m + r2_m;  // L = R1 + R2 of both parts (deformability method)
    b.bond_normal_stiffness_pa_per_m = p.bond_effective_modulus_pa / length;
    b.bond_shear_stiffness_pa_per_m = b.bond_normal_stiffness_pa_per_m / p.bond_stiffness_ratio;
    const double r = std::min(r1_m, r2_m);
    b.normal_stiffness_n_per_m = kPi * r * r * p.effective_modulus_pa / length;  // linear_normal_stiffness()
    b.shear_stiffness_n_per_m = b.normal_stiffness_n_per_m / p.stiffness_ratio;
    b.tensile_strength_pa = strengths.tensile_strength_pa;
    b.cohesion_pa = strengths.cohesion_pa;
    b.tan_friction_angle = std::tan(p.bond_friction_angle_deg * kPi / 180.0);
    b.normal = n;
    b.axis1 = joint_axis_for(n);
    return b;
}

Vec2 parallel_bond_stresses(const ParallelBond& b, const ParallelBondParams& p) {
    if (b.status != ParallelBondStatus::Bonded) return {};
    const BondStresses s = bond_stresses(b, p.moment_contribution);
    return {s.normal_pa, s.shear_pa};
}

double parallel_bond_strain_energy(const ParallelBond& b) {
    const ParallelBondSection& s = b.section;
    const double kn = b.bond_normal_stiffness_pa_per_m, ks = b.bond_shear_stiffness_pa_per_m;
    double e = 0.0;
    if (kn > 0.0) {
        e += b.bond_normal_force_n * b.bond_normal_force_n / (2.0 * kn * s.area_m2);
        e += norm2(b.bond_bending_moment_n_m) / (2.0 * kn * s.inertia_m4);
    }
    if (ks > 0.0) {
        e += norm2(b.bond_shear_force_n) / (2.0 * ks * s.area_m2);
        e += b.bond_twist_moment_n_m * b.bond_twist_moment_n_m / (2.0 * ks * s.polar_inertia_m4);
    }
    return e;
}

ParallelBondStepResult parallel_bond_step(ParallelBond& b, const ParallelBondKinematics& kin,
                                          const ParallelBondParams& p, std::vector<ParallelBondBreak>& events) {
    ParallelBondStepResult result;
    // 1. The frame follows the contact (docs/parallel-bond.md §3): the stored in-plane vectors are components
    //    on (t1, t2), so carrying t1 — the balls' mean rotation, then the minimal tilt onto the new normal —
    //    rotates F̄_s, M̄_b and the linear shear force with the contact plane.
    const Vec3& n = kin.normal;
    const ContactFrameRotation rotation(b.normal, n, kin.mean_rotation_rad);
    const Vec3 t1 = normalized(in_plane(rotation(b.axis1), n));
    const Vec3 t2 = cross(n, t1);
    b.axis1 = t1;
    b.normal = n;
    const Vec2 shear_step{dot(kin.shear_increment_m, t1), dot(kin.shear_increment_m, t2)};

    // 2. The linear part (§5): F_n = k_n·overlap, no tension; F_s ← F_s − k_s·Δδ_s, |F_s| ≤ μ·F_n.
    Vec2 linear_shear;
    double linear_normal = 0.0;
    if (kin.overlap_m > 0.0) {
        linear_normal = b.normal_stiffness_n_per_m * kin.overlap_m;
        const double ks = b.shear_stiffness_n_per_m;
        linear_shear = b.linear_shear_force_n - shear_step * ks;
        const double limit = p.friction * linear_normal;
        const double magnitude = norm(linear_shear);
        if (magnitude > limit) {
            if (ks > 0.0) result.slip_work_j = limit * (magnitude - limit) / ks;
            linear_shear = magnitude > 0.0 ? linear_shear * (limit / magnitude) : Vec2{};
            result.sliding = true;
        }
    }
    b.linear_shear_force_n = linear_shear;

    // 3. The bond (§4): incremental force and moments on its section, then the strength checks.
    if (b.status == ParallelBondStatus::Bonded) {
        const ParallelBondSection& s = b.section;
        const double kn = b.bond_normal_stiffness_pa_per_m, ks = b.bond_shear_stiffness_pa_per_m;
        const Vec2 bend_step{dot(kin.bend_increment_rad, t1), dot(kin.bend_increment_rad, t2)};
        b.bond_normal_force_n += kn * s.area_m2 * kin.normal_increment_m;              // F̄_n += k̄_n·Ā·Δδ_n
        b.bond_shear_force_n = b.bond_shear_force_n - shear_step * (ks * s.area_m2);   // F̄_s −= k̄_s·Ā·Δδ_s
        b.bond_twist_moment_n_m -= ks * s.polar_inertia_m4 * kin.twist_increment_rad;  // M̄_t −= k̄_s·J̄·Δθ_t
        b.bond_bending_moment_n_m = b.bond_bending_moment_n_m - bend_step * (kn * s.inertia_m4);  // M̄_b −= k̄_n·Ī·Δθ_b

        const BondStresses stress = bond_stresses(b, p.moment_contribution);
        const bool tension = stress.normal_pa >= b.tensile_strength_pa;
        const double shear_strength = b.cohesion_pa - stress.mean_normal_pa * b.tan_friction_angle;
        const bool sheared = !tension && stress.shear_pa >= shear_strength;
        if (tension || sheared) {
            ParallelBondBreak ev;
            ev.mode = tension ? BondBreakMode::Tension : BondBreakMode::Shear;
            ev.position_m = kin.contact_point_m;
            ev.normal = n;
            ev.size_m = 2.0 * s.radius_m;
            ev.sigma_pa = stress.normal_pa;
            ev.sigma_bending_pa = stress.normal_pa - stress.mean_normal_pa;
            ev.tau_pa = stress.shear_pa;
            ev.shear_strength_pa = shear_strength;
            ev.energy_j = parallel_bond_strain_energy(b);
            events.push_back(ev);
            result.broke = true;
            // The bond's material goes with its force, moments and stiffness; the linear part stays.
            b.status = tension ? ParallelBondStatus::BrokenTension : ParallelBondStatus::BrokenShear;
            b.bond_normal_force_n = 0.0;
            b.bond_shear_force_n = {};
            b.bond_twist_moment_n_m = 0.0;
            b.bond_bending_moment_n_m = {};
        }
    }

    // 4. Assembly on ball 2: bond −F̄_n·n + F̄_s and M̄_t·n + M̄_b; linear F_n·n + F_s (pushes ball 2 away).
    const auto in_space = [&t1, &t2](const Vec2& v) { return t1 * v.x + t2 * v.y; };
    result.bond_force_n = in_space(b.bond_shear_force_n) - n * b.bond_normal_force_n;
    result.bond_moment_n_m = n * b.bond_twist_moment_n_m + in_space(b.bond_bending_moment_n_m);
    result.linear_force_n = n * linear_normal + in_space(linear_shear);
    result.force_n = result.bond_force_n + result.linear_force_n;
    result.moment_n_m = result.bond_moment_n_m;
    return result;
}

void reassign_parallel_bond_material(ParallelBondTable& t, const ParallelBondParams& from, const ParallelBondParams& to) {
    const double normal = to.bond_effective_modulus_pa / from.bond_effective_modulus_pa;
    const double shear = normal * from.bond_stiffness_ratio / to.bond_stiffness_ratio;
    const auto scaled = [](double value, double mean_from, double mean_to) {
        return mean_from > 0.0 ? value * (mean_to / mean_from) : mean_to;
    };
    const double tan_phi = std::tan(to.bond_friction_angle_deg * std::numbers::pi / 180.0);
    for (ParallelBond& b : t.bond) {
        b.bond_normal_stiffness_pa_per_m *= normal;
        b.bond_shear_stiffness_pa_per_m *= shear;
        b.bond_normal_force_n *= normal;
        b.bond_bending_moment_n_m = b.bond_bending_moment_n_m * normal;
        b.bond_shear_force_n = b.bond_shear_force_n * shear;
        b.bond_twist_moment_n_m *= shear;
        b.tensile_strength_pa = scaled(b.tensile_strength_pa, from.bond_tensile_strength_pa, to.bond_tensile_strength_pa);
        b.cohesion_pa = scaled(b.cohesion_pa, from.bond_cohesion_pa, to.bond_cohesion_pa);
        b.tan_friction_angle = tan_phi;
    }
}

}  // namespace crushlab
