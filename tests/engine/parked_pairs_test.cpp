// A deleted joint's pair is parked out of the contact table until it could touch (Simulation's
// parked_pairs_). Against the reference, which puts it into the table at its deletion step: the same bits
// for the balls, the crack log, the elastic energy and the saved state, and a saved state with parked
// pairs resumes as the straight run goes on.
#include <gtest/gtest.h>

#include "core/binary_archive.hpp"
#include "core/parallel.hpp"
#include "engine/simulation.hpp"
#include "genesis/random_packing.hpp"
#include "support/bitwise.hpp"
#include "support/breakable_material.hpp"
#include "support/random_motion.hpp"

namespace crushlab {
namespace {

/// A bonded packing of the paper's balls with random velocities and spins, squeezed by the box's top wall,
/// with PFC's deletion rule: joints break, their balls part and are deleted, and some come back into touch.
Simulation squeezed(bool reference_freed_pairs, const std::vector<BallSpec>& packing, double side) {
    SimulationSettings s;
    s.damping = 0.1;
    s.reference_freed_pairs = reference_freed_pairs;
    Simulation sim(s);
    for (const BallSpec& b : test::with_random_motion(packing, 5, 0.2, 100)) sim.balls().add(b);
    std::vector<Wall> walls = box_walls({}, {side, side, side});
    walls[5].velocity_m_per_s = {0, 0, -1.0};
    for (const Wall& w : walls) sim.add_wall(w);
    FlatJointParams p = test::breakable_flat_joint();
    p.deletion_rule = DeletionRule::Pfc;
    sim.settings().linear = {p.effective_modulus_pa, p.stiffness_ratio, p.friction};
    sim.install_flat_joints(p);
    return sim;
}

std::string saved(const Simulation& sim) {
    BinaryWriter w;
    sim.save_state(w);
    return w.bytes;
}

bool same(const CrackEvent& a, const CrackEvent& b) {
    return a.step == b.step && a.joint == b.joint && a.element == b.element && a.mode == b.mode &&
           a.position_m == b.position_m && a.sigma_pa == b.sigma_pa && a.tau_pa == b.tau_pa && a.energy_j == b.energy_j;
}

TEST(ParkedPairs, GiveTheBitsOfPairsThatJoinTheContactTableAtTheirDeletion) {
    set_thread_count(2);
    double side = 0.0;
    const std::vector<BallSpec> packing = dense_packing(600, 1.0e-3, 1.6e-3, 0.37, 5, side);
    Simulation eager = squeezed(true, packing, side);
    Simulation parked = squeezed(false, packing, side);
    std::size_t differing = 0, energies = 0, states = 0, crack_rows = 0, samples_with_parked = 0;
    for (int block = 0; block < 12; ++block) {
        for (int k = 0; k < 250; ++k) {
            eager.step();
            parked.step();
            const auto& a = eager.step_cracks();
            const auto& b = parked.step_cracks();
            crack_rows += a.size();
            differing += a.size() != b.size();
            for (std::size_t c = 0; c < std::min(a.size(), b.size()); ++c) differing += !same(a[c], b[c]);
        }
        samples_with_parked += parked.parked_pair_count() > 0;
        energies += !(eager.elastic_energy_j() == parked.elastic_energy_j());
        states += saved(eager) != saved(parked);
    }
    // The run must have deleted joints, kept pairs parked at the samples and admitted some as they touched.
    ASSERT_GT(eager.joint_counts().deleted, 100u);
    ASSERT_GT(samples_with_parked, 3u);
    ASSERT_GT(parked.admitted_pairs(), 10u);
    ASSERT_GT(crack_rows, 100u);
    EXPECT_EQ(eager.admitted_pairs(), 0u);
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(test::differing(eager.balls().position, parked.balls().position), 0u);
    EXPECT_EQ(test::differing(eager.balls().spin, parked.balls().spin), 0u);
    EXPECT_EQ(energies, 0u);
    EXPECT_EQ(states, 0u);
    EXPECT_EQ(eager.time_s(), parked.time_s());
    EXPECT_EQ(eager.walls()[5].force_n, parked.walls()[5].force_n);
}

// The resumed run also drops the deleted joints from its balls' joint lists at once (load_state), the
// straight run only at its next neighbour rebuild: a deleted joint's zeros change no sum of the gather.
TEST(ParkedPairs, ASavedStateWithParkedPairsResumesAsTheStraightRunGoesOn) {
    set_thread_count(1);
    double side = 0.0;
    const std::vector<BallSpec> packing = dense_packing(600, 1.0e-3, 1.6e-3, 0.37, 5, side);
    Simulation run = squeezed(false, packing, side);
    int steps = 0;
    while (run.parked_pair_count() == 0 && steps < 5000) {
        run.step();
        ++steps;
    }
    ASSERT_GT(run.parked_pair_count(), 0u);
    BinaryWriter w;
    run.save_state(w);
    Simulation resumed = squeezed(false, packing, side);
    BinaryReader r(w.bytes, 0, w.bytes.size(), "state", "is not a valid state");
    resumed.load_state(r);
    EXPECT_EQ(resumed.parked_pair_count(), 0u);  // they are in its table, as the straight run's would be
    std::size_t differing = 0;
    for (int k = 0; k < 1500; ++k) {
        run.step();
        resumed.step();
        differing += run.step_cracks().size() != resumed.step_cracks().size();
    }
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(test::differing(run.balls().position, resumed.balls().position), 0u);
    EXPECT_EQ(test::differing(run.balls().spin, resumed.balls().spin), 0u);
    EXPECT_EQ(saved(run), saved(resumed));
}

}  // namespace
}  // namespace crushlab
