// The bonded-model seam of Simulation: installation by model and the model-independent view of the bonds.
#include "engine/simulation.hpp"

namespace crushlab {

std::size_t Simulation::install_bonds(const BondedMaterial& material) {
    return material.model == BondedModel::FlatJoint ? install_flat_joints(material.flat_joint)
                                                    : install_parallel_bonds(material.parallel_bond);
}

BondedPairs Simulation::bonded_pairs(bool with_forces) const {
    BondedPairs out;
    if (bonded_model() == BondedModel::ParallelBond) {
        const ParallelBondTable& t = bonds_;
        out.elements = 1;
        out.ball1 = t.ball1;
        out.ball2 = t.ball2;
        out.active.resize(t.size());
        for (std::size_t k = 0; k < t.size(); ++k) out.active[k] = t.bond[k].status == ParallelBondStatus::Bonded ? 1 : 0;
        out.bonded_elements.assign(out.active.begin(), out.active.end());
        if (with_forces)
            for (const ParallelBond& b : t.bond)
                out.normal_force_n.push_back(b.status == ParallelBondStatus::Bonded ? b.bond_normal_force_n : 0.0);
        return out;
    }
    const JointTable& t = joints_;
    out.elements = t.elements_per_joint;
    out.ball1 = t.ball1;
    out.ball2 = t.ball2;
    out.active = t.active;
    out.bonded_elements.resize(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) out.bonded_elements[k] = t.active[k] ? t.bonded_elements[k] : std::uint16_t{0};
    if (with_forces) {
        out.normal_force_n.assign(t.size(), 0.0);
        for (std::size_t k = 0; k < t.size(); ++k)
            if (t.active[k])
                for (int e = 0; e < t.elements_per_joint; ++e) out.normal_force_n[k] += element_normal_force(t, k, e);
    }
    return out;
}

}  // namespace crushlab
