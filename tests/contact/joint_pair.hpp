#pragma once
// Two balls joined by one flat joint along x, for the flat-joint tests: ball 1 (id 1) at the origin is
// held fixed; ball 2 (id 2) touches it at x = R1 + R2. Every velocity and spin component of both balls
// is prescribed (zero) unless a test frees it.
#include "core/parallel.hpp"
#include "engine/simulation.hpp"

namespace crushlab::testing {

inline FlatJointParams strong_joint() {
    FlatJointParams p;
    p.effective_modulus_pa = 1e9;
    p.stiffness_ratio = 2.0;
    p.friction = 0.5;
    p.bond_tensile_strength_pa = 1e12;  // unbreakable unless a test lowers it
    p.bond_cohesion_pa = 1e12;
    p.bond_friction_angle_deg = 30.0;
    p.rings = 1;
    p.sectors = 3;
    p.installation_gap_m = 1e-5;
    return p;
}

constexpr std::uint8_t kAllFixed = kFixVelocityX | kFixVelocityY | kFixVelocityZ | kFixSpinX | kFixSpinY | kFixSpinZ;

/// gap_m: the balls' surface gap at installation (negative: they overlap).
inline Simulation joint_pair(const FlatJointParams& p, double r1 = 1e-3, double r2 = 1e-3, double dt = 1e-8, double gap_m = 0.0) {
    set_thread_count(1);
    SimulationSettings s;
    s.linear = {p.effective_modulus_pa, p.stiffness_ratio, p.friction};
    s.fixed_time_step_s = dt;
    Simulation sim(s);
    BallSpec a;
    a.id = 1;
    a.radius_m = r1;
    a.density_kg_per_m3 = 2650;
    a.fixed = kAllFixed;
    BallSpec b = a;
    b.id = 2;
    b.radius_m = r2;
    b.position_m = {r1 + r2 + gap_m, 0, 0};
    sim.balls().add(a);
    sim.balls().add(b);
    sim.install_flat_joints(p);
    return sim;
}

/// The joint's generalised forces from its elements: N (tension-positive), and the moment on ball 2
/// about the contact point [N·m].
struct JointLoad {
    double normal_n = 0;
    Vec3 moment_n_m;
    Vec3 force_n;
};

inline JointLoad joint_load(const Simulation& sim, std::size_t k = 0) {
    const JointTable& t = sim.joints();
    JointLoad l;
    const Vec3 t1 = t.axis1[k], t2 = cross(t.normal[k], t1);
    for (int e = 0; e < t.elements_per_joint; ++e) {
        const std::size_t slot = t.element(k, e);
        l.normal_n += element_normal_force(t, k, e);
        const FlatJointElement& u = t.unit_elements[static_cast<std::size_t>(e)];
        const Vec3 centroid = (t1 * u.centroid_x_m + t2 * u.centroid_y_m) * t.radius_m[k];
        const Vec2 m = element_moments(t, k, e);
        l.moment_n_m += t2 * m.x - t1 * m.y + cross(centroid, t.in_space(k, t.element_shear_n[slot]));
    }
    l.force_n = t.force[k];
    return l;
}

}  // namespace crushlab::testing
