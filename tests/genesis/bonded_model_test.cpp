// The bonded-model seam (docs/architecture.md, "Adding a bonded model") with the parallel bond through it:
// genesis bonds the same packing with either model, the specimen file carries parallel bonds bit for bit,
// a lab test runs on a parallel-bonded specimen, and a case's material file swaps the model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "analysis/fragments.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/lab_case.hpp"
#include "io/material_tables.hpp"
#include "io/specimen_file.hpp"
#include "lab/lab_procedure.hpp"
#include "support/paper_material.hpp"

namespace crushlab {
namespace {

/// An 8 × 16 mm cylinder of the paper's ball sizes.
GenesisSpec small_cylinder() {
    GenesisSpec g;
    g.vessel.shape = VesselSpec::Shape::Cylinder;
    g.vessel.diameter_m = 0.008;
    g.vessel.height_m = 0.016;
    g.ball_diameter_min_m = 1.0e-3;
    g.ball_diameter_max_m = 1.6e-3;
    g.bulk_density_kg_per_m3 = 2650;
    g.flat_joint = test::paper_flat_joint();
    return g;
}

/// The parallel-bonded gypsum of examples/gypsum/parallel_bond.toml with strengths of the fit's order:
/// the linear part is the flat joint's E*, κ*, μ and the bonds take the flat joints' gap.
ParallelBondSetup parallel_bond_gypsum() {
    ParallelBondSetup s;
    s.law.effective_modulus_pa = 8e9;
    s.law.stiffness_ratio = 3.0;
    s.law.friction = 0.577;
    s.law.bond_effective_modulus_pa = 4e9;
    s.law.bond_stiffness_ratio = 3.0;
    s.law.bond_tensile_strength_pa = 16e6;
    s.law.bond_cohesion_pa = 16e6;
    s.law.bond_friction_angle_deg = 30;
    s.installation_gap_m = 2e-4;
    return s;
}

GenesisSpec parallel_bonded_cylinder() {
    GenesisSpec g = small_cylinder();
    g.model = BondedModel::ParallelBond;
    g.parallel_bond = parallel_bond_gypsum();
    return g;
}

const Specimen& flat_specimen() {
    static const Specimen s = [] {
        set_thread_count(2);
        return run_genesis(small_cylinder());
    }();
    return s;
}

const Specimen& bonded_specimen() {
    static const Specimen s = [] {
        set_thread_count(2);
        return run_genesis(parallel_bonded_cylinder());
    }();
    return s;
}

TEST(BondedModel, GenesisBondsTheSamePairsOfTheSamePackingWithEitherModel) {
    // The packing depends on the linear contact only, which both materials share: the same balls, and
    // every pair within g_i of the other at bonding gets a joint in one and a bond in the other.
    const Specimen& fj = flat_specimen();
    const Specimen& pb = bonded_specimen();
    ASSERT_EQ(pb.model, BondedModel::ParallelBond);
    ASSERT_EQ(fj.balls.size(), pb.balls.size());
    ASSERT_GT(fj.joints.size(), 2 * fj.balls.size());  // a bonded packing, not a few pairs
    EXPECT_EQ(pb.joints.size(), 0u);
    ASSERT_EQ(pb.bonds.size(), fj.joints.size());
    for (std::size_t k = 0; k < pb.bonds.size(); ++k) {
        ASSERT_EQ(pb.bonds.ball1[k], fj.joints.ball1[k]) << k;
        ASSERT_EQ(pb.bonds.ball2[k], fj.joints.ball2[k]) << k;
    }
    // Each bond's section and stiffness from the closed forms of docs/parallel-bond.md §2 on the specimen's
    // radii, and no spread: every strength is the mean.
    const ParallelBondParams& law = pb.parallel_bond.law;
    EXPECT_EQ(law.effective_modulus_pa, 8e9);  // the linear part is the linear contact's
    for (std::size_t k = 0; k < pb.bonds.size(); ++k) {
        const double r1 = pb.balls[pb.bonds.ball1[k]].radius_m, r2 = pb.balls[pb.bonds.ball2[k]].radius_m;
        const ParallelBond& b = pb.bonds.bond[k];
        const double radius = std::min(r1, r2);
        ASSERT_NEAR(b.section.area_m2, std::numbers::pi * radius * radius, 1e-12 * radius * radius);
        ASSERT_NEAR(b.bond_normal_stiffness_pa_per_m, 4e9 / (r1 + r2), 1e-9 * 4e9 / (r1 + r2));
        ASSERT_EQ(b.tensile_strength_pa, 16e6);
        ASSERT_EQ(b.cohesion_pa, 16e6);
    }
    // The report counts the bonds as it counts joints.
    EXPECT_EQ(pb.report.joints, pb.bonds.size());
    EXPECT_NEAR(pb.report.bond_coordination, 2.0 * static_cast<double>(pb.bonds.size()) / static_cast<double>(pb.balls.size()), 1e-12);
}

TEST(BondedModel, AParallelBondedSpecimenFileReadsBackBitForBit) {
    const Specimen& pb = bonded_specimen();
    const std::string bytes = specimen_bytes(pb);
    std::uint32_t version = 0;
    const Specimen back = parse_specimen(bytes, "memory.clb", &version);
    EXPECT_EQ(version, kSpecimenFormatVersion);
    ASSERT_EQ(back.model, BondedModel::ParallelBond);
    ASSERT_EQ(back.bonds.size(), pb.bonds.size());
    EXPECT_EQ(back.bonds.ball1, pb.bonds.ball1);
    EXPECT_EQ(back.bonds.ball2, pb.bonds.ball2);
    for (std::size_t k = 0; k < pb.bonds.size(); ++k) {
        const ParallelBond &a = pb.bonds.bond[k], &b = back.bonds.bond[k];
        ASSERT_EQ(a.bond_normal_force_n, b.bond_normal_force_n);
        ASSERT_EQ(a.bond_shear_force_n.x, b.bond_shear_force_n.x);
        ASSERT_EQ(a.bond_bending_moment_n_m.y, b.bond_bending_moment_n_m.y);
        ASSERT_EQ(a.normal.z, b.normal.z);
        ASSERT_EQ(a.status, b.status);
    }
    EXPECT_EQ(back.parallel_bond.law.bond_effective_modulus_pa, 4e9);
    EXPECT_EQ(back.parallel_bond.installation_gap_m, 2e-4);
    EXPECT_EQ(specimen_bytes(back), bytes);  // nothing lost: written again, the same file
    // A flat-joint specimen stays a flat-joint one.
    EXPECT_EQ(parse_specimen(specimen_bytes(flat_specimen()), "fj.clb").model, BondedModel::FlatJoint);
}

TEST(BondedModel, AParallelBondedUcsPeaksAndEveryCrackIsABondLost) {
    set_thread_count(2);
    const Specimen& s = bonded_specimen();
    SimulationSettings st;
    st.damping = 0.7;
    st.linear = specimen_linear(s);
    EXPECT_EQ(st.linear.friction, 0.577);
    Simulation sim(st);
    for (const BallSpec& b : s.balls) sim.balls().add(b);
    adopt_specimen_bonds(sim, s);
    EXPECT_EQ(sim.bonded_model(), BondedModel::ParallelBond);
    LabTestSpec spec;
    spec.kind = LabTestKind::Ucs;
    LabTest test(spec, s.vessel);
    test.setup(sim);
    for (int guard = 0; !test.done() && guard < 2'000'000; ++guard) test.step(sim);
    ASSERT_TRUE(test.done());
    ASSERT_FALSE(test.fault());
    EXPECT_GT(test.peak_force_n(), 0.0);
    // Every crack is one bond that is no longer bonded, counted in the table itself.
    std::size_t broken = 0;
    for (const ParallelBond& b : sim.parallel_bonds().bond) broken += b.status != ParallelBondStatus::Bonded;
    const JointCounts& c = sim.joint_counts();
    EXPECT_GT(broken, 0u);
    EXPECT_EQ(c.cracks_tension + c.cracks_shear, broken);
    // The model-independent view sees the same: as many inactive pairs as broken bonds, one element each.
    const BondedPairs pairs = sim.bonded_pairs(true);
    EXPECT_EQ(pairs.elements, 1);
    EXPECT_EQ(static_cast<std::size_t>(std::count(pairs.active.begin(), pairs.active.end(), 0)), broken);
    // The UCS (peak stress on the cylinder's section) is of the bonds' strength: between a tenth and ten times.
    const double ucs = test.peak_force_n() / (std::numbers::pi * 0.004 * 0.004);
    EXPECT_GT(ucs, 1.6e6);
    EXPECT_LT(ucs, 160e6);
}

TEST(BondedModel, AMaterialFileSwapsTheCasesModelAndBadOnesAreRefusedNamingTheTable) {
    const std::string material = "[linear]\neffective_modulus_pa = 8e9\nstiffness_ratio = 3\nfriction = 0.577\n"
                                 "[parallel_bond]\nbond_effective_modulus_pa = 4e9\nbond_stiffness_ratio = 3\n"
                                 "bond_tensile_strength_pa = 16e6\nbond_cohesion_pa = 16e6\nbond_friction_angle_deg = 30\n"
                                 "installation_gap_m = 2e-4\n";
    const std::string lab = std::string("[test]\nkind = \"ucs\"\n[genesis]\nvessel = \"cylinder\"\ndiameter_m = 0.008\n"
                                        "height_m = 0.016\nball_diameter_min_m = 1e-3\nball_diameter_max_m = 1.6e-3\n"
                                        "bulk_density_kg_per_m3 = 2650\nseed = 3\n") + test::kPaperFlatJointToml;
    const LabCase flat = parse_lab_case(lab, "ucs.toml");
    EXPECT_EQ(flat.genesis->model, BondedModel::FlatJoint);
    const LabCase bonded = parse_lab_case(case_with_material(lab, "ucs.toml", material, "pb.toml"), "ucs_pb.toml");
    ASSERT_TRUE(bonded.genesis);
    EXPECT_EQ(bonded.genesis->model, BondedModel::ParallelBond);
    EXPECT_EQ(bonded.genesis->parallel_bond.law.bond_effective_modulus_pa, 4e9);
    EXPECT_EQ(bonded.genesis->parallel_bond.law.effective_modulus_pa, 8e9);  // from [linear]
    EXPECT_EQ(bonded.genesis->parallel_bond.seed, 3u);                        // genesis's seed draws the bonds
    EXPECT_EQ(bonded.genesis->seed, 3u);
    // Both models, or a parallel bond without its linear part, name the table at fault.
    auto message = [](const std::string& text) {
        try {
            parse_lab_case(text, "bad.toml");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string both = lab + material.substr(material.find("[parallel_bond]"));
    EXPECT_NE(message(both).find("parallel_bond"), std::string::npos) << message(both);
    const std::string no_linear = case_with_material(lab, "ucs.toml", material.substr(material.find("[parallel_bond]")), "pb.toml");
    EXPECT_NE(message(no_linear).find("linear"), std::string::npos) << message(no_linear);
}

}  // namespace
}  // namespace crushlab
