// The intact-joint SIMD kernel against the reference path (flat_joint_step for every joint): the same
// bits, step for step, on bonded random packings that are squeezed until their joints break.
#include <gtest/gtest.h>

#include "core/kernel_isa.hpp"
#include "core/parallel.hpp"
#include "engine/simulation.hpp"
#include "genesis/random_packing.hpp"
#include "support/bitwise.hpp"
#include "support/breakable_material.hpp"
#include "support/random_motion.hpp"

namespace crushlab {
namespace {

struct SqueezeResult {
    std::vector<Vec3> position, spin, joint_force, joint_moment2;
    std::vector<CrackEvent> cracks;
    std::uint64_t intact_steps = 0;
    std::uint64_t unbonded_kernel_steps = 0;  ///< kernel steps of joints with unbonded elements
    std::size_t deleted = 0;
    double slip = 0;
};

/// A bonded packing of the paper's balls with random velocities and spins, squeezed by the box's top wall;
/// or, with expansion_per_s > 0, flung apart from its centre at that strain rate, without walls or damping.
SqueezeResult squeeze(bool reference, int rings, int sectors, int steps, double expansion_per_s = 0.0,
                      DeletionRule rule = DeletionRule::Gap, ElementOrigin origin = ElementOrigin::Global) {
    double side = 0.0;
    const std::vector<BallSpec> packing = dense_packing(600, 1.0e-3, 1.6e-3, 0.37, 5, side);
    SimulationSettings s;
    s.damping = expansion_per_s > 0.0 ? 0.0 : 0.2;
    s.reference_joint_kernel = reference;
    Simulation sim(s);
    for (BallSpec b : test::with_random_motion(packing, 11, 0.05, 50)) {
        b.velocity_m_per_s = b.velocity_m_per_s + (b.position_m - Vec3{0.5 * side, 0.5 * side, 0.5 * side}) * expansion_per_s;
        sim.balls().add(b);
    }
    if (expansion_per_s == 0.0) {
        std::vector<Wall> walls = box_walls({}, {side, side, side});
        walls[5].velocity_m_per_s = {0, 0, -0.5};
        for (const Wall& w : walls) sim.add_wall(w);
    }
    FlatJointParams p = test::breakable_flat_joint();
    p.rings = rings;
    p.sectors = sectors;
    p.bonded_fraction = 0.9;
    p.gapped_fraction = 0.05;
    p.gap_mean_m = 0.01e-3;
    p.deletion_rule = rule;
    p.element_origin = origin;
    sim.settings().linear = {p.effective_modulus_pa, p.stiffness_ratio, p.friction};
    sim.install_flat_joints(p);
    if (origin == ElementOrigin::Random) randomise_element_origins(sim.joints(), p.seed);
    SqueezeResult r;
    for (int k = 0; k < steps; ++k) {
        sim.step();
        r.cracks.insert(r.cracks.end(), sim.step_cracks().begin(), sim.step_cracks().end());
    }
    r.position = sim.balls().position;
    r.spin = sim.balls().spin;
    r.joint_force = sim.joints().force;
    r.joint_moment2 = sim.joints().moment2;
    r.intact_steps = sim.intact_joint_steps();
    r.unbonded_kernel_steps = sim.unbonded_kernel_joint_steps();
    r.deleted = sim.joint_counts().deleted;
    r.slip = sim.joint_counts().slip_work_j;
    return r;
}

using test::differing;

void expect_same(const SqueezeResult& fast, const SqueezeResult& ref) {
    EXPECT_EQ(differing(fast.position, ref.position), 0u);
    EXPECT_EQ(differing(fast.spin, ref.spin), 0u);
    EXPECT_EQ(differing(fast.joint_force, ref.joint_force), 0u);
    EXPECT_EQ(differing(fast.joint_moment2, ref.joint_moment2), 0u);
    ASSERT_EQ(fast.cracks.size(), ref.cracks.size());
    std::size_t cracks = 0;
    for (std::size_t k = 0; k < fast.cracks.size(); ++k) {
        const CrackEvent &a = fast.cracks[k], &b = ref.cracks[k];
        cracks += !(a.step == b.step && a.joint == b.joint && a.element == b.element && a.mode == b.mode &&
                    a.sigma_pa == b.sigma_pa && a.tau_pa == b.tau_pa && a.position_m == b.position_m);
    }
    EXPECT_EQ(cracks, 0u);
    EXPECT_EQ(fast.deleted, ref.deleted);
    EXPECT_EQ(fast.slip, ref.slip);
}

TEST(IntactKernel, GivesTheReferenceBitsWhileJointsBreak) {
    set_thread_count(1);
    const SqueezeResult ref = squeeze(true, 1, 3, 3000);
    const SqueezeResult fast = squeeze(false, 1, 3, 3000);
    EXPECT_EQ(ref.intact_steps, 0u);
    // The kernel must have done most of the work, and the squeeze must have broken joints both ways.
    EXPECT_GT(fast.intact_steps, 3000u * 1000u);
    // Gapped and slit joints, and broken ones lying wholly open or closed, went through the kernel too.
    EXPECT_GT(fast.unbonded_kernel_steps, 3000u * 100u);
    std::size_t tension = 0, shear = 0;
    for (const CrackEvent& e : ref.cracks) (e.mode == CrackMode::Tension ? tension : shear)++;
    ASSERT_GT(tension, 10u);
    ASSERT_GT(shear, 10u);
    expect_same(fast, ref);
}

// Flung apart, the joints break in tension, open and are deleted by the gap rule, most of them while the
// kernel steps them (every element unbonded, the interface wholly open).
TEST(IntactKernel, GivesTheReferenceBitsWhileBrokenJointsOpenAndAreDeleted) {
    set_thread_count(1);
    const SqueezeResult ref = squeeze(true, 1, 3, 2000, 200.0);
    const SqueezeResult fast = squeeze(false, 1, 3, 2000, 200.0);
    ASSERT_GT(ref.deleted, 100u);
    EXPECT_GT(fast.unbonded_kernel_steps, 2000u * 100u);
    expect_same(fast, ref);
}

// The same with PFC's deletion rule (open and apart) and randomly turned element layouts: the kernel's
// deletion flags go through the engine's proximity test exactly as the reference's do.
TEST(IntactKernel, GivesTheReferenceBitsWithThePfcDeletionRuleAndRandomOrigins) {
    set_thread_count(1);
    const SqueezeResult ref = squeeze(true, 1, 3, 2000, 200.0, DeletionRule::Pfc, ElementOrigin::Random);
    const SqueezeResult fast = squeeze(false, 1, 3, 2000, 200.0, DeletionRule::Pfc, ElementOrigin::Random);
    const SqueezeResult global = squeeze(false, 1, 3, 2000, 200.0, DeletionRule::Pfc, ElementOrigin::Global);
    ASSERT_GT(ref.deleted, 100u);
    EXPECT_GT(fast.unbonded_kernel_steps, 2000u * 100u);
    expect_same(fast, ref);
    EXPECT_GT(differing(global.position, ref.position), 0u);  // the origin is a real choice: other bits
}

// The paper's deletion rule: a joint with no bonded element goes once its pieces' relative displacement exceeds
// its diameter, so a packing flung apart fast enough to open joints by millimetres meets it in both paths.
TEST(IntactKernel, GivesTheReferenceBitsWithTheDiameterDeletionRule) {
    set_thread_count(1);
    const SqueezeResult ref = squeeze(true, 1, 3, 2000, 600.0, DeletionRule::Diameter);
    const SqueezeResult fast = squeeze(false, 1, 3, 2000, 600.0, DeletionRule::Diameter);
    const SqueezeResult gap = squeeze(false, 1, 3, 2000, 600.0, DeletionRule::Gap);
    ASSERT_GT(ref.deleted, 100u);
    EXPECT_GT(fast.unbonded_kernel_steps, 2000u * 100u);
    expect_same(fast, ref);
    EXPECT_LT(ref.deleted, gap.deleted);  // the gap rule's 0.2 mm comes first
}

TEST(IntactKernel, GivesTheReferenceBitsForOtherLayoutsAndTwoThreads) {
    set_thread_count(1);
    const SqueezeResult ref = squeeze(true, 2, 4, 1500);
    set_thread_count(2);
    const SqueezeResult fast = squeeze(false, 2, 4, 1500);
    EXPECT_GT(fast.intact_steps, 1500u * 1000u);
    expect_same(fast, ref);
    set_thread_count(1);
}

// Each instruction-set instance of the kernel this CPU can run (the base one always) against the reference:
// no contraction anywhere, so the vector width changes no bits.
TEST(IntactKernel, EveryInstructionSetGivesTheReferenceBits) {
    set_thread_count(1);
    const SqueezeResult ref = squeeze(true, 1, 3, 1500);
    const KernelIsa widest = simd_kernel_isa();
    int instances = 0;
    for (KernelIsa isa : {KernelIsa::Base, KernelIsa::X86_64_V3, KernelIsa::X86_64_V4}) {
        if (!set_simd_kernel_isa(isa)) continue;
        SCOPED_TRACE("instruction set level " + std::to_string(static_cast<int>(isa)));
        ++instances;
        EXPECT_EQ(simd_kernel_isa(), isa);
        const SqueezeResult fast = squeeze(false, 1, 3, 1500);
        EXPECT_GT(fast.intact_steps, 1500u * 1000u);
        expect_same(fast, ref);
    }
    EXPECT_TRUE(set_simd_kernel_isa(widest));
    EXPECT_GE(instances, 1);
}

}  // namespace
}  // namespace crushlab
