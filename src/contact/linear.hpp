#pragma once
/// \file The linear contact model (PFC's deformability method) for unbonded ball–ball and ball–wall
/// contacts: k_n = A·E*/L, k_s = k_n/κ*, no tension, incremental shear with a Coulomb limit.
#include <algorithm>
#include <numbers>

#include "core/vec3.hpp"

namespace crushlab {

/// Parameters of the linear model, mixed once per contact from these.
struct LinearParams {
    double effective_modulus_pa = 1e9;  ///< E* [Pa] > 0
    double stiffness_ratio = 1.0;       ///< κ* = k_n/k_s ≥ 1 usually
    double friction = 0.0;              ///< Coulomb coefficient μ ≥ 0
};

/// Normal stiffness k_n = π r²·E*/L [N/m] of a contact with radius r = min(R1, R2) and length L
/// (R1 + R2 ball–ball, R1 ball–wall) — flat-joint.md §6.
inline double linear_normal_stiffness(const LinearParams& p, double contact_radius_m, double length_m) {
    return std::numbers::pi * contact_radius_m * contact_radius_m * p.effective_modulus_pa / length_m;
}

/// The kinematics of one contact for one step.
struct ContactKinematics {
    Vec3 normal;               ///< unit normal from body 1 to body 2
    double overlap_m;          ///< overlap [m] beyond the reference overlap; > 0 touching
    Vec3 shear_increment_m;    ///< relative tangential displacement of body 2 w.r.t. 1 this step [m]
    Vec3 mean_rotation_rad;    ///< ½(ω1 + ω2)·Δt, the contact frame's rotation about itself [rad]
};

/// Result of one linear contact evaluation.
struct LinearForce {
    Vec3 force_on_2_n;  ///< force on body 2 [N]; body 1 gets the opposite
    bool touching;      ///< overlap > 0 (else the force and the shear state are zero)
    bool sliding;       ///< the shear force is at the Coulomb limit
};

/// Linear force law. shear_force_n is the contact's stored shear force on body 2 (state, updated);
/// old_normal is last step's normal (the shear force lies in its plane).
inline LinearForce linear_force(const ContactKinematics& k, double normal_stiffness_n_per_m,
                                double stiffness_ratio, double friction, const Vec3& old_normal,
                                Vec3& shear_force_n) {
    if (k.overlap_m <= 0.0) {
        shear_force_n = {};
        return {{}, false, false};
    }
    const double fn = normal_stiffness_n_per_m * k.overlap_m;
    // A zero shear force (a new contact, or a frictionless one) needs no frame rotation: same bits, less work.
    Vec3 fs = shear_force_n == Vec3{} ? Vec3{} : follow_contact_frame(shear_force_n, old_normal, k.normal, k.mean_rotation_rad);
    fs -= k.shear_increment_m * (normal_stiffness_n_per_m / stiffness_ratio);
    const double limit = friction * fn;
    const double fs_mag2 = norm2(fs);
    bool sliding = false;
    if (fs_mag2 > limit * limit) {
        fs *= fs_mag2 > 0.0 ? limit / std::sqrt(fs_mag2) : 0.0;
        sliding = true;
    }
    shear_force_n = fs;
    return {k.normal * fn + fs, true, sliding};
}

}  // namespace crushlab
