#pragma once
// A soft, weak flat-joint material for tests in which bonded packings break within a few thousand steps:
// tension and shear breaks both occur when a box wall squeezes a packing of the paper's balls.
#include "contact/flat_joint.hpp"

namespace crushlab::test {

/// E* = 0.1 GPa, κ* = 2, μ = 0.5, σ_c = 0.2 ± 0.05 MPa, c = 0.4 MPa, φ = 30°, g_i = 0.2 mm.
inline FlatJointParams breakable_flat_joint() {
    FlatJointParams p;
    p.effective_modulus_pa = 1e8;
    p.stiffness_ratio = 2.0;
    p.friction = 0.5;
    p.bond_tensile_strength_pa = 2e5;
    p.bond_cohesion_pa = 4e5;
    p.bond_friction_angle_deg = 30;
    p.bond_tensile_strength_std_pa = 0.5e5;
    p.installation_gap_m = 0.2e-3;
    return p;
}

}  // namespace crushlab::test
