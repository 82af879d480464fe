// The production flat-joint kernel (in-plane state stored on the joint frame) against the reference
// kernel it replaced (state as global vectors, each carried by the exact frame rotation every step;
// kept here verbatim). Random joints under random loading histories, through breakage in tension and
// shear and slip of the broken elements: forces, moments, crack records and state agree to 1e-12.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "contact/flat_joint.hpp"
#include "core/rng.hpp"
#include "support/paper_material.hpp"

namespace crushlab {
namespace {

/// One joint's state with its in-plane vectors global: the reference kernel's layout.
struct ReferenceJoint {
    double radius = 0, kn = 0, gap = 0, initial_gap = 0, sigma_c = 0, cohesion = 0, tan_phi = 0;
    Vec3 normal, axis1, bend, slide;
    int bonded = 0;
    std::vector<ElementState> state;
    std::vector<Vec3> shear;
    Vec3 force, moment;  // on ball 2 about x_c
};

Vec3 in_plane(const Vec3& v, const Vec3& n) { return v - n * dot(v, n); }

/// The reference kernel (the former flat_joint_step, for one joint).
JointStepResult reference_step(ReferenceJoint& t, const std::vector<FlatJointElement>& unit, const JointKinematics& kin,
                               const FlatJointParams& p, std::vector<CrackEvent>& events) {
    JointStepResult result;
    const Vec3& n = kin.normal;
    const ContactFrameRotation rotation(t.normal, n, kin.mean_rotation_rad);
    auto carry = [&](const Vec3& v) { return in_plane(rotation(v), n); };
    const Vec3 t1 = normalized(carry(t.axis1));
    const Vec3 t2 = cross(n, t1);
    t.axis1 = t1;
    t.normal = n;
    t.bend = carry(t.bend) + kin.bend_increment_rad;
    t.slide = carry(t.slide) + kin.shear_increment_m;
    t.gap += kin.normal_increment_m;
    const double radius = t.radius, kn = t.kn, ks = kn / p.stiffness_ratio, g_s = t.gap;
    const Vec3 slope = cross(n, t.bend);
    const double a = dot(slope, t1) * radius, c = dot(slope, t2) * radius;
    const double r2 = radius * radius, r3 = r2 * radius;
    Vec3 force, moment;
    for (std::size_t e = 0; e < unit.size(); ++e) {
        const FlatJointElement& u = unit[e];
        const double area = u.area_m2 * r2;
        const Vec3 centroid = (t1 * u.centroid_x_m + t2 * u.centroid_y_m) * radius;
        const Vec3 shear_increment = kin.shear_increment_m + cross(n, centroid) * kin.twist_increment_rad;
        Vec3 shear = carry(t.shear[e]) - shear_increment * (ks * area);
        double normal_force = 0.0, mx = 0.0, my = 0.0;
        if (t.state[e] == ElementState::Bonded) {
            const ClosedGapIntegral full = full_gap_integral(g_s, a, c, u);
            normal_force = kn * full.gap_area_m3 * r2;
            mx = kn * full.gap_moment_x_m4 * r3;
            my = kn * full.gap_moment_y_m4 * r3;
            const double sigma = normal_force / area;
            const double tau = norm(shear) / area;
            const bool tension = sigma > t.sigma_c;
            const bool sheared = !tension && tau > t.cohesion - sigma * t.tan_phi;
            if (tension || sheared) {
                CrackEvent ev;
                ev.element = static_cast<std::uint16_t>(e);
                ev.mode = tension ? CrackMode::Tension : CrackMode::Shear;
                ev.position_m = kin.contact_point_m + centroid;
                ev.sigma_pa = sigma;
                ev.tau_pa = tau;
                ev.energy_j = 0.5 * kn * r2 * flat_joint_gap_squared_integral(g_s, a, c, u) + 0.5 * norm2(shear) / (ks * area);
                events.push_back(ev);
                ++result.breaks;
                t.state[e] = tension ? ElementState::BrokenTension : ElementState::BrokenShear;
                --t.bonded;
            }
        }
        if (t.state[e] != ElementState::Bonded) {
            const ClosedGapIntegral closed = closed_gap_integral(g_s, a, c, u);
            normal_force = kn * closed.gap_area_m3 * r2;
            mx = kn * closed.gap_moment_x_m4 * r3;
            my = kn * closed.gap_moment_y_m4 * r3;
            const double limit = p.friction * std::max(-normal_force, 0.0);
            const double magnitude = norm(shear);
            if (magnitude > limit) {
                result.slip_work_j += limit * (magnitude - limit) / (ks * area);
                shear = magnitude > 0.0 ? shear * (limit / magnitude) : Vec3{};
            }
        }
        t.shear[e] = shear;
        force += shear - n * normal_force;
        moment += t2 * mx - t1 * my + cross(centroid, shear);
    }
    t.force = force;
    t.moment = moment;
    const double deletion_gap = p.deletion_gap_m >= 0.0 ? p.deletion_gap_m : p.installation_gap_m;
    result.delete_joint = norm(t.slide) > 2.0 * radius || (t.bonded == 0 && g_s - t.initial_gap > deletion_gap);
    return result;
}

Vec3 random_unit(Rng& rng) {
    for (;;) {
        const Vec3 v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
        if (norm2(v) > 0.01 && norm2(v) < 1.0) return normalized(v);
    }
}

TEST(FlatJointKernel, MatchesTheGlobalVectorReferenceThroughBreakageAndSlip) {
    FlatJointParams p = test::paper_flat_joint();
    p.rings = 2;  // two rings of three sectors: inner and outer elements
    const double sigma_c = p.bond_tensile_strength_pa, cohesion = p.bond_cohesion_pa;
    const double tan_phi = std::tan(p.bond_friction_angle_deg * std::numbers::pi / 180.0);
    Rng rng(7);
    int tension = 0, shear = 0, slipping = 0;
    for (int joint = 0; joint < 40; ++joint) {
        JointTable t;
        t.elements_per_joint = p.rings * p.sectors;
        t.unit_elements = flat_joint_elements(1.0, p.rings, p.sectors);
        const double radius = rng.uniform(0.5e-3, 0.8e-3), kn = p.effective_modulus_pa / (2.6 * radius);
        const Vec3 n0 = random_unit(rng);
        t.add(0, 1, JointType::Bonded, radius, kn, 0.0, n0, sigma_c, cohesion, tan_phi);
        ReferenceJoint ref;
        ref.radius = radius; ref.kn = kn; ref.sigma_c = sigma_c; ref.cohesion = cohesion; ref.tan_phi = tan_phi;
        ref.normal = n0; ref.axis1 = t.axis1[0]; ref.bonded = t.elements_per_joint;
        ref.state.assign(t.elements_per_joint, ElementState::Bonded);
        ref.shear.assign(t.elements_per_joint, {});
        // A loading history: a tumbling frame, shear, bending and twist that drift, and an opening that
        // goes from compression to tension, so that elements break both ways and broken ones slip.
        const Vec3 spin_axis = random_unit(rng), drift = random_unit(rng), bend_axis = random_unit(rng);
        const double load_rate = rng.uniform(0.5, 1.5), shear_rate = rng.uniform(0.3, 3.0);
        Vec3 n = n0;
        double scale = 0.0, bend_scale = 0.0, slide_scale = 0.0;
        for (int s = 0; s < 3000; ++s) {
            const Vec3 mean_rotation = spin_axis * (2e-4 * std::sin(1e-3 * s)) + random_unit(rng) * 1e-6;
            const Vec3 n_next = normalized(rotate_by_vector(n, mean_rotation) + random_unit(rng) * 1e-5);
            const double phase = std::cos(2e-3 * s * load_rate);
            JointKinematics kin{};
            kin.normal = n_next;
            kin.contact_point_m = n_next * radius;
            kin.shear_increment_m = in_plane(drift * (1e-8 * shear_rate) + random_unit(rng) * 2e-9, n_next);
            kin.normal_increment_m = 2e-9 * phase + 2e-10;
            kin.bend_increment_rad = in_plane(bend_axis * (2e-6 * phase) + random_unit(rng) * 3e-7, n_next);
            kin.twist_increment_rad = 3e-7 * std::cos(3e-3 * s);
            kin.mean_rotation_rad = mean_rotation;
            n = n_next;
            std::vector<CrackEvent> fast_events, ref_events;
            const JointStepResult fast = flat_joint_step(t, 0, kin, p, fast_events);
            const JointStepResult slow = reference_step(ref, t.unit_elements, kin, p, ref_events);
            scale = std::max({scale, norm(ref.force), norm(ref.moment) / radius});
            ASSERT_LE(norm(t.force[0] - ref.force), 1e-12 * scale) << "joint " << joint << " step " << s;
            ASSERT_LE(norm(t.moment2[0] - ref.moment), 1e-12 * scale * radius) << "joint " << joint << " step " << s;
            // The elements' normal forces, which the table does not store, follow from its state.
            double normal_sum = 0.0;
            for (int e = 0; e < t.elements_per_joint; ++e) normal_sum += element_normal_force(t, 0, e);
            ASSERT_NEAR(normal_sum, -dot(ref.force, n), 1e-12 * scale) << "joint " << joint << " step " << s;
            ASSERT_EQ(fast_events.size(), ref_events.size()) << "joint " << joint << " step " << s;
            for (std::size_t e = 0; e < ref_events.size(); ++e) {
                EXPECT_EQ(fast_events[e].element, ref_events[e].element);
                EXPECT_EQ(fast_events[e].mode, ref_events[e].mode);
                EXPECT_NEAR(fast_events[e].sigma_pa, ref_events[e].sigma_pa, 1e-12 * (sigma_c + cohesion));
                EXPECT_NEAR(fast_events[e].tau_pa, ref_events[e].tau_pa, 1e-12 * (sigma_c + cohesion));
                EXPECT_LE(norm(fast_events[e].position_m - ref_events[e].position_m), 1e-12 * radius);
                EXPECT_NEAR(fast_events[e].energy_j, ref_events[e].energy_j, 1e-10 * std::abs(ref_events[e].energy_j));
                (ref_events[e].mode == CrackMode::Tension ? tension : shear)++;
            }
            EXPECT_EQ(fast.delete_joint, slow.delete_joint);
            // Slip work is the small difference limit·(|S| − limit)/(k_s·A): compared on the joint's energy scale.
            const double energy_scale = scale * scale / (kn / p.stiffness_ratio * std::numbers::pi * radius * radius);
            EXPECT_NEAR(fast.slip_work_j, slow.slip_work_j, 1e-12 * energy_scale);
            if (slow.slip_work_j > 0) ++slipping;
            // The stored state, compared in space.
            bend_scale = std::max(bend_scale, norm(ref.bend));
            slide_scale = std::max(slide_scale, norm(ref.slide));
            ASSERT_LE(norm(t.in_space(0, t.bend_rad[0]) - ref.bend), 1e-12 * bend_scale);
            ASSERT_LE(norm(t.in_space(0, t.shear_displacement_m[0]) - ref.slide), 1e-12 * slide_scale);
        }
    }
    // The histories did what they were made for.
    EXPECT_GT(tension, 10);
    EXPECT_GT(shear, 10);
    EXPECT_GT(slipping, 100);
}

}  // namespace
}  // namespace crushlab
