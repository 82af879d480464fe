#include "contact/bonded_model.hpp"

namespace crushlab {

const char* bonded_model_table(BondedModel m) { return m == BondedModel::FlatJoint ? "flat_joint" : "parallel_bond"; }

const char* bonded_model_name(BondedModel m) { return m == BondedModel::FlatJoint ? "flat joint" : "parallel bond"; }

LinearParams BondedMaterial::linear() const {
    if (model == BondedModel::FlatJoint) return {flat_joint.effective_modulus_pa, flat_joint.stiffness_ratio, flat_joint.friction};
    const ParallelBondParams& l = parallel_bond.law;
    return {l.effective_modulus_pa, l.stiffness_ratio, l.friction};
}

std::uint64_t BondedMaterial::seed() const { return model == BondedModel::FlatJoint ? flat_joint.seed : parallel_bond.seed; }

void BondedMaterial::set_seed(std::uint64_t seed) {
    if (model == BondedModel::FlatJoint) flat_joint.seed = seed;
    else parallel_bond.seed = seed;
}

}  // namespace crushlab
