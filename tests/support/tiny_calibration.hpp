#pragma once
/// The calibration the CLI tests run: an L9 design of two factors on 12 × 6.5 mm Brazilian disks (a few
/// seconds a run), locally (tests/calibration/calibration_test.cpp) and through Slurm (slurm_slow_test.cpp).
#include <string>

namespace crushlab::test {

inline const std::string kTinyCalibration = R"(title = "tiny"
[design]
array = "L9"
seeds = [1]
tests = ["brazilian"]
[specimen]
brazilian_diameter_m = 0.012
brazilian_height_m = 0.0065
[[factor]]
key = "flat_joint.effective_modulus_pa"
levels = [6e9, 8e9, 10e9]
[[factor]]
key = "flat_joint.bond_tensile_strength_pa"
levels = [3e6, 4e6, 5e6]
)";

}  // namespace crushlab::test
