#include "contact/parallel_bond_parameters.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace crushlab {
namespace {

using K = ParallelBondParameter::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Accessors of a field of the bond law, of the setup, or a whole number of the setup.
#define CRUSHLAB_LAW(field) \
    [](const ParallelBondSetup& p) { return p.law.field; }, [](ParallelBondSetup& p, double v) { p.law.field = v; }
#define CRUSHLAB_SETUP(field) \
    [](const ParallelBondSetup& p) { return p.field; }, [](ParallelBondSetup& p, double v) { p.field = v; }
#define CRUSHLAB_WHOLE(field)                                                        \
    [](const ParallelBondSetup& p) { return static_cast<double>(p.field); }, nullptr, \
    [](ParallelBondSetup& p, std::int64_t v) { p.field = static_cast<decltype(p.field)>(v); }

// key, unit, kind, lo, hi, lo_open, hi_open, required, default, default_from, choices, material, get, set
const ParallelBondParameter kTable[] = {
    {"bond_effective_modulus_pa", "Pa", K::Real, 0, kInf, true, false, true, 0, nullptr, nullptr, true, CRUSHLAB_LAW(bond_effective_modulus_pa)},
    {"bond_stiffness_ratio", "", K::Real, 0, kInf, true, false, true, 0, nullptr, nullptr, true, CRUSHLAB_LAW(bond_stiffness_ratio)},
    {"bond_tensile_strength_pa", "Pa", K::Real, 0, kInf, false, false, true, 0, nullptr, nullptr, true, CRUSHLAB_LAW(bond_tensile_strength_pa)},
    {"bond_cohesion_pa", "Pa", K::Real, 0, kInf, false, false, true, 0, nullptr, nullptr, true, CRUSHLAB_LAW(bond_cohesion_pa)},
    {"bond_friction_angle_deg", "deg", K::Real, 0, 90, false, true, true, 0, nullptr, nullptr, true, CRUSHLAB_LAW(bond_friction_angle_deg)},
    {"bond_tensile_strength_std_pa", "Pa", K::Real, 0, kInf, false, false, false, 0, nullptr, nullptr, false, CRUSHLAB_LAW(bond_tensile_strength_std_pa)},
    {"bond_cohesion_std_pa", "Pa", K::Real, 0, kInf, false, false, false, 0, nullptr, nullptr, false, CRUSHLAB_LAW(bond_cohesion_std_pa)},
    {"radius_multiplier", "", K::Real, 0, kInf, true, false, false, 1, nullptr, nullptr, false, CRUSHLAB_LAW(radius_multiplier)},
    {"moment_contribution", "", K::Real, 0, 1, false, false, false, 1, nullptr, nullptr, false, CRUSHLAB_LAW(moment_contribution)},
    {"installation_gap_m", "m", K::Real, 0, kInf, false, false, true, 0, nullptr, nullptr, false, CRUSHLAB_SETUP(installation_gap_m)},
    // A seed is any whole number up to 2^63 − 1 (hi: the reader's limit; it reads the value exactly).
    {"seed", "", K::Integer, 0, kInf, false, false, false, 1, nullptr, nullptr, false, CRUSHLAB_WHOLE(seed)},
};

#undef CRUSHLAB_LAW
#undef CRUSHLAB_SETUP
#undef CRUSHLAB_WHOLE

}  // namespace

std::span<const ParallelBondParameter> parallel_bond_parameters() { return kTable; }

const ParallelBondParameter* parallel_bond_parameter(const std::string& key) {
    for (const ParallelBondParameter& p : kTable)
        if (key == p.key) return &p;
    return nullptr;
}

}  // namespace crushlab
