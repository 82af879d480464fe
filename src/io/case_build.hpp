#pragma once
/// \file Turns a validated case into a ready-to-step Simulation.
#include "engine/simulation.hpp"
#include "io/case_file.hpp"

namespace crushlab {

/// Adds the case's explicit and generated balls and its walls to a new Simulation, and installs its flat
/// joints on that initial scene.
/// Throws InputError when the packing cannot be generated (region too small).
Simulation build_simulation(const CaseConfig& c);

}  // namespace crushlab
