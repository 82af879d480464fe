#pragma once
/// The calibration the CLI tests run (tests/support/tiny_calibration.toml, also read by the Python tests):
/// an L9 design of two factors on 12 × 6.5 mm Brazilian disks, a few seconds a run; locally
/// (tests/calibration/calibration_test.cpp) and through Slurm (slurm_slow_test.cpp).
#include <string>

#include "support/command.hpp"

namespace crushlab::test {

inline const std::string kTinyCalibration = slurp(std::string(CRUSHLAB_SOURCE_DIR) + "/tests/support/tiny_calibration.toml");

}  // namespace crushlab::test
