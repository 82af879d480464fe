#pragma once
/// \file The seam for bonded models (docs/architecture.md, "Adding a bonded model"): which model bonds a
/// specimen, its material, and the per-pair view that the lab tests, the analysis and the VTK output read
/// whatever the model.
#include <cstdint>
#include <string>
#include <vector>

#include "contact/flat_joint.hpp"
#include "contact/linear.hpp"
#include "contact/parallel_bond.hpp"

namespace crushlab {

/// The installed bonded models.
enum class BondedModel : std::uint8_t { FlatJoint = 0, ParallelBond = 1 };

/// The case table that holds a model's material ("flat_joint", "parallel_bond").
const char* bonded_model_table(BondedModel m);
/// Its name for people ("flat joint", "parallel bond").
const char* bonded_model_name(BondedModel m);

/// A bonded material: the model and its parameters (only the model's own part is used).
struct BondedMaterial {
    BondedModel model = BondedModel::FlatJoint;
    FlatJointParams flat_joint;       ///< model FlatJoint: its E*, κ*, μ are also the linear contacts'
    ParallelBondSetup parallel_bond;  ///< model ParallelBond: its law's E*, κ*, μ are the linear part's
    /// The linear contact of unbonded pairs (and the parallel bond's linear part).
    LinearParams linear() const;
    /// The seed of the bonds' draws.
    std::uint64_t seed() const;
    void set_seed(std::uint64_t seed);
};

/// Every bonded pair of a simulation as the model-independent layers see it: a pair with `elements` parts
/// (a flat joint's elements; a parallel bond is one), how many are bonded, and whether the pair still holds
/// a bond record (a deleted flat joint or a broken parallel bond: active 0).
struct BondedPairs {
    int elements = 1;
    std::vector<std::uint32_t> ball1, ball2;     ///< ball indices
    std::vector<std::uint8_t> active;            ///< 1 while the pair has its bond record
    std::vector<std::uint16_t> bonded_elements;  ///< bonded parts left (0 when inactive)
    std::vector<double> normal_force_n;          ///< the bond's normal force, tension-positive [N]
    std::size_t size() const { return ball1.size(); }
};

}  // namespace crushlab
