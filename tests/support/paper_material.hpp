#pragma once
// The paper's calibrated gypsum (Yu et al. 2019, Table 3, with its fixed values) for tests: as a
// [flat_joint] TOML table and as parameters.
#include "contact/flat_joint.hpp"

namespace crushlab::test {

/// The [flat_joint] table of the paper's material (the keys a case must give).
inline constexpr const char* kPaperFlatJointToml = R"([flat_joint]
effective_modulus_pa = 8.0e9
stiffness_ratio = 3.0
friction = 0.577
bond_tensile_strength_pa = 4.0e6
bond_cohesion_pa = 23.0e6
bond_friction_angle_deg = 30.0
installation_gap_m = 2.0e-4
)";

/// The same as parameters (defaults elsewhere: N_r = 1, N_α = 3, λ = 1, all bonded).
inline FlatJointParams paper_flat_joint() {
    FlatJointParams p;
    p.effective_modulus_pa = 8e9;
    p.stiffness_ratio = 3.0;
    p.friction = 0.577;
    p.bond_tensile_strength_pa = 4e6;
    p.bond_cohesion_pa = 23e6;
    p.bond_friction_angle_deg = 30;
    p.installation_gap_m = 2e-4;
    p.deletion_gap_m = 2e-4;
    return p;
}

}  // namespace crushlab::test
