#pragma once
/// \file Fragments (docs/lab-tests.md): connected sets of balls linked by bonded pairs (joints, bonds)
/// that still have at least one bonded element.
#include <cstdint>
#include <vector>

#include "contact/bonded_model.hpp"
#include "model/ball_store.hpp"

namespace crushlab {

struct Fragment {
    std::size_t balls = 0;
    double mass_kg = 0;
    Vec3 centre_m;     ///< centre of mass
    Vec3 extent_m;     ///< size of the axis-aligned box around its balls (surfaces included)
    std::size_t first_ball = 0;  ///< the smallest ball index in it (the tie-break of the order)
};

struct FragmentAnalysis {
    std::vector<Fragment> fragments;          ///< by mass, largest first (ties: smaller first_ball first)
    std::vector<std::int32_t> ball_fragment;  ///< per ball: its fragment's index in `fragments`
    double total_mass_kg = 0;
    /// Fragments holding at least `fraction` of the total mass.
    std::size_t count_above(double fraction) const;
    /// Mass share of the k-th largest fragment (0 if there is none).
    double mass_fraction(std::size_t k) const;
};

/// The fragments of the present state: a bonded pair (a flat joint, a parallel bond) links its balls while
/// it is active and has a bonded element. A ball without such a pair is a fragment of its own.
FragmentAnalysis find_fragments(const BallStore& balls, const BondedPairs& joints);

}  // namespace crushlab
