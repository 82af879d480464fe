#include "contact/flat_joint.hpp"

#include <cmath>
#include <numbers>

namespace crushlab {
namespace {

Vec3 in_plane(const Vec3& v, const Vec3& n) { return v - n * dot(v, n); }

}  // namespace

double flat_joint_gap_squared_integral(double g_s, double a, double c, const FlatJointElement& e) {
    const double r4 = (std::pow(e.r_out_m, 4) - std::pow(e.r_in_m, 4)) / 4.0;
    const double lo = e.angle_lo_rad, hi = e.angle_hi_rad;
    const double ixx = r4 * ((hi - lo) / 2.0 + (std::sin(2 * hi) - std::sin(2 * lo)) / 4.0);
    const double iyy = r4 * ((hi - lo) / 2.0 - (std::sin(2 * hi) - std::sin(2 * lo)) / 4.0);
    const double ixy = r4 * (std::sin(hi) * std::sin(hi) - std::sin(lo) * std::sin(lo)) / 2.0;
    const double sx = e.area_m2 * e.centroid_x_m, sy = e.area_m2 * e.centroid_y_m;
    return g_s * g_s * e.area_m2 + 2.0 * g_s * (a * sx + c * sy) + a * a * ixx + 2.0 * a * c * ixy + c * c * iyy;
}

Vec3 joint_axis_for(const Vec3& n) {
    // The coordinate axis least aligned with n (first such on ties), projected onto the plane.
    const double ax = std::abs(n.x), ay = std::abs(n.y), az = std::abs(n.z);
    Vec3 e{0, 0, 1};
    if (ax <= ay && ax <= az) e = {1, 0, 0};
    else if (ay <= az) e = {0, 1, 0};
    return normalized(in_plane(e, n));
}

void JointTable::add(std::uint32_t b1, std::uint32_t b2, JointType t, double radius, double kn, double g0,
                     const Vec3& n, double sigma_c, double cohesion_value, double tan_phi) {
    ball1.push_back(b1);
    ball2.push_back(b2);
    type.push_back(t);
    active.push_back(1);
    radius_m.push_back(radius);
    normal_stiffness.push_back(kn);
    initial_gap_m.push_back(g0);
    surface_gap_m.push_back(g0);
    bend_rad.push_back({});
    shear_displacement_m.push_back({});
    axis1.push_back(joint_axis_for(n));
    normal.push_back(n);
    tensile_strength_pa.push_back(sigma_c);
    cohesion_pa.push_back(cohesion_value);
    tan_friction_angle.push_back(tan_phi);
    const bool bonded = t == JointType::Bonded;
    bonded_elements.push_back(bonded ? static_cast<std::uint16_t>(elements_per_joint) : 0);
    for (int e = 0; e < elements_per_joint; ++e) {
        element_state.push_back(bonded ? ElementState::Bonded : ElementState::Unbonded);
        element_shear_n.push_back({});
        element_normal_n.push_back(0.0);
        element_moment_x.push_back(0.0);
        element_moment_y.push_back(0.0);
    }
    force.push_back({});
    moment1.push_back({});
    moment2.push_back({});
}

JointStepResult flat_joint_step(JointTable& t, std::size_t k, const JointKinematics& kin, const FlatJointParams& p,
                                std::vector<CrackEvent>& events) {
    JointStepResult result;
    const Vec3 old_n = t.normal[k];
    const Vec3& n = kin.normal;
    // Objectivity (flat-joint.md §2): the stored in-plane vectors follow the contact frame exactly.
    const ContactFrameRotation rotation(old_n, n, kin.mean_rotation_rad);
    auto carry = [&](const Vec3& v) { return in_plane(rotation(v), n); };
    const Vec3 t1 = normalized(carry(t.axis1[k]));
    const Vec3 t2 = cross(n, t1);
    t.axis1[k] = t1;
    t.normal[k] = n;
    t.bend_rad[k] = carry(t.bend_rad[k]) + kin.bend_increment_rad;
    t.shear_displacement_m[k] = carry(t.shear_displacement_m[k]) + kin.shear_increment_m;
    t.surface_gap_m[k] += kin.normal_increment_m;

    const double radius = t.radius_m[k];
    const double kn = t.normal_stiffness[k];
    const double ks = kn / p.stiffness_ratio;
    const double g_s = t.surface_gap_m[k];
    // Gap field g(x, y) = g_s + (θ_b × r)·n = g_s + r·(n × θ_b); on the unit layout the slopes scale by R̄.
    const Vec3 slope = cross(n, t.bend_rad[k]);
    const double a = dot(slope, t1) * radius, c = dot(slope, t2) * radius;
    const double r2 = radius * radius, r3 = r2 * radius;

    Vec3 force, moment;  // on ball2, about x_c
    for (int e = 0; e < t.elements_per_joint; ++e) {
        const std::size_t slot = t.element(k, e);
        const FlatJointElement& u = t.unit_elements[static_cast<std::size_t>(e)];
        const double area = u.area_m2 * r2;
        const Vec3 centroid = (t1 * u.centroid_x_m + t2 * u.centroid_y_m) * radius;
        const Vec3 shear_increment = kin.shear_increment_m + cross(n, centroid) * kin.twist_increment_rad;
        Vec3 shear = carry(t.element_shear_n[slot]) - shear_increment * (ks * area);
        double normal_force = 0.0, mx = 0.0, my = 0.0;
        if (t.element_state[slot] == ElementState::Bonded) {
            const ClosedGapIntegral full = full_gap_integral(g_s, a, c, u);
            normal_force = kn * full.gap_area_m3 * r2;
            mx = kn * full.gap_moment_x_m4 * r3;
            my = kn * full.gap_moment_y_m4 * r3;
            const double sigma = normal_force / area;
            const double tau = norm(shear) / area;
            const bool tension = sigma > t.tensile_strength_pa[k];
            const bool sheared = !tension && tau > t.cohesion_pa[k] - sigma * t.tan_friction_angle[k];
            if (tension || sheared) {
                CrackEvent ev;
                ev.joint = static_cast<std::uint32_t>(k);
                ev.element = static_cast<std::uint16_t>(e);
                ev.mode = tension ? CrackMode::Tension : CrackMode::Shear;
                ev.position_m = kin.contact_point_m + centroid;
                ev.normal = n;
                ev.size_m = 2.0 * std::sqrt(area / std::numbers::pi);
                ev.sigma_pa = sigma;
                ev.tau_pa = tau;
                ev.energy_j = 0.5 * kn * r2 * flat_joint_gap_squared_integral(g_s, a, c, u) + 0.5 * norm2(shear) / (ks * area);
                events.push_back(ev);
                ++result.breaks;
                t.element_state[slot] = tension ? ElementState::BrokenTension : ElementState::BrokenShear;
                --t.bonded_elements[k];
            }
        }
        if (t.element_state[slot] != ElementState::Bonded) {
            // Compression only, integrated exactly over the closed part; Coulomb slip.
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
        t.element_shear_n[slot] = shear;
        t.element_normal_n[slot] = normal_force;
        t.element_moment_x[slot] = mx;
        t.element_moment_y[slot] = my;
        // F2 = Σ(−N_e·n + S_e); M2 = Σ(k_n∫g·x dA·t2 − k_n∫g·y dA·t1 + r_e × S_e) about x_c.
        force += shear - n * normal_force;
        moment += t2 * mx - t1 * my + cross(centroid, shear);
    }
    t.force[k] = force;
    t.moment2[k] = moment;

    const double deletion_gap = p.deletion_gap_m >= 0.0 ? p.deletion_gap_m : p.installation_gap_m;
    result.delete_joint = norm(t.shear_displacement_m[k]) > 2.0 * radius ||
                          (t.bonded_elements[k] == 0 && g_s - t.initial_gap_m[k] > deletion_gap);
    return result;
}

}  // namespace crushlab
