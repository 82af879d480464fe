#pragma once
// A genesis case of the paper's material small enough for command-line tests: an 8 mm sphere, about 150
// balls, built in well under a second.
#include <string>

#include "support/paper_material.hpp"

namespace crushlab::test {

inline const std::string kGenesis = std::string(R"([genesis]
vessel = "sphere"
diameter_m = 0.008
ball_diameter_min_m = 1.0e-3
ball_diameter_max_m = 1.6e-3
bulk_density_kg_per_m3 = 2650.0
seed = 3
)") + kPaperFlatJointToml;

}  // namespace crushlab::test
