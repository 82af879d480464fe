#pragma once
/// \file The measurements of a specimen's genesis report: counts, porosity (whole, interior shells and
/// layers), coordination, fabric, floaters.
#include "engine/simulation.hpp"
#include "genesis/genesis.hpp"

namespace crushlab {

/// Fills the geometric and contact fields of the report from the simulation's current state (balls,
/// joints, touching contacts). The interior excludes a boundary layer of two median diameters.
void describe_specimen(const Simulation& sim, const VesselSpec& vessel, GenesisReport& report);

/// Largest eigenvalue of a symmetric 3×3 matrix (a00, a11, a22, a01, a02, a12).
double largest_eigenvalue(double a00, double a11, double a22, double a01, double a02, double a12);

}  // namespace crushlab
