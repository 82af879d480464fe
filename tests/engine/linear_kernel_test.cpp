// The linear-contact and integration SIMD kernels against the reference paths (Simulation's contact-by-
// contact step and ball-by-ball update): the same bits, step for step, on a compressed random packing whose
// contacts slide, open, close and spin fast, with and without local damping.
#include <gtest/gtest.h>

#include <cmath>

#include "core/kernel_isa.hpp"
#include "core/parallel.hpp"
#include "core/rng.hpp"
#include "engine/simulation.hpp"
#include "genesis/random_packing.hpp"
#include "support/bitwise.hpp"

namespace crushlab {
namespace {

struct ShakeResult {
    std::vector<Vec3> position, spin, force, moment1, moment2, shear, normal;
    std::vector<double> normal_force;
    std::vector<std::uint8_t> touching;
    double elastic_energy = 0;
    std::size_t releases = 0;       // contacts that left touch during the run
    std::size_t sliding = 0;        // contacts at the Coulomb limit at the end
    std::size_t fast_spinning = 0;  // touching contacts turned by ≥ 1e-3 rad in the last step
};

/// A dense packing of the paper's balls, enlarged by 1 % so that it is compressed, with random velocities
/// and spins (a tenth of the balls spin fast enough to take the large-rotation branch; one in twenty is held
/// in some directions), in a box whose top
/// wall moves down. Friction 0.5, local damping α.
ShakeResult shake(bool reference, int steps, double alpha) {
    double side = 0.0;
    const std::vector<BallSpec> packing = dense_packing(600, 1.0e-3, 1.6e-3, 0.37, 3, side);
    SimulationSettings s;
    s.linear = {5e9, 2.5, 0.5};
    s.reference_contact_kernel = reference;
    s.damping = alpha;
    Simulation sim(s);
    Rng rng(7);
    for (BallSpec b : packing) {
        b.radius_m *= 1.01;
        b.velocity_m_per_s = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
        const double w = rng.uniform(0.0, 1.0) < 0.1 ? 3e4 : 300.0;
        b.spin_rad_per_s = {rng.uniform(-w, w), rng.uniform(-w, w), rng.uniform(-w, w)};
        if (rng.uniform(0.0, 1.0) < 0.05) b.fixed = static_cast<std::uint8_t>(rng.below(64));  // some directions held
        sim.balls().add(b);
    }
    std::vector<Wall> walls = box_walls({}, {side, side, side});
    walls[5].velocity_m_per_s = {0, 0, -0.5};
    for (const Wall& w : walls) sim.add_wall(w);
    ShakeResult r;
    std::vector<std::uint8_t> before;
    for (int k = 0; k < steps; ++k) {
        sim.step();
        const BallContacts& c = sim.ball_contacts();
        if (before.size() == c.size())
            for (std::size_t q = 0; q < c.size(); ++q) r.releases += before[q] && !c.touching[q];
        before = c.touching;
    }
    const BallContacts& c = sim.ball_contacts();
    r.position = sim.balls().position;
    r.spin = sim.balls().spin;
    r.force = c.force;
    r.moment1 = c.moment1;
    r.moment2 = c.moment2;
    r.shear = c.shear_force;
    r.normal = c.normal;
    r.normal_force = c.normal_force;
    r.touching = c.touching;
    r.elastic_energy = sim.elastic_energy_j();
    const double dt = sim.time_step_s();
    for (std::size_t q = 0; q < c.size(); ++q) {
        if (!c.touching[q]) continue;
        r.sliding += std::abs(norm(c.shear_force[q]) - 0.5 * c.normal_force[q]) <= 1e-12 * c.normal_force[q];
        const Vec3 mean = (sim.balls().spin[c.ball1[q]] + sim.balls().spin[c.ball2[q]]) * (0.5 * dt);
        r.fast_spinning += norm2(mean) >= 1e-6;
    }
    return r;
}

using test::differing;

void expect_same(const ShakeResult& fast, const ShakeResult& ref) {
    EXPECT_EQ(differing(fast.position, ref.position), 0u);
    EXPECT_EQ(differing(fast.spin, ref.spin), 0u);
    EXPECT_EQ(differing(fast.force, ref.force), 0u);
    EXPECT_EQ(differing(fast.moment1, ref.moment1), 0u);
    EXPECT_EQ(differing(fast.moment2, ref.moment2), 0u);
    EXPECT_EQ(differing(fast.shear, ref.shear), 0u);
    EXPECT_EQ(differing(fast.normal, ref.normal), 0u);
    EXPECT_EQ(differing(fast.normal_force, ref.normal_force), 0u);
    EXPECT_EQ(differing(fast.touching, ref.touching), 0u);
    EXPECT_EQ(fast.elastic_energy, ref.elastic_energy);
}

TEST(LinearKernel, GivesTheReferenceBitsWhileContactsSlideOpenAndSpin) {
    set_thread_count(1);
    const ShakeResult ref = shake(true, 400, 0.0);
    const ShakeResult fast = shake(false, 400, 0.0);
    // The run must have taken every branch of the law: contacts leaving touch, sliding at the limit,
    // and turning by more than the small-angle series covers.
    EXPECT_GT(ref.releases, 50u);
    EXPECT_GT(ref.sliding, 5u);
    EXPECT_GT(ref.fast_spinning, 5u);
    EXPECT_GT(ref.elastic_energy, 0.0);
    expect_same(fast, ref);
}

TEST(LinearKernel, GivesTheReferenceBitsDampedOnTwoThreadsAndEveryInstructionSet) {
    set_thread_count(1);
    const ShakeResult ref = shake(true, 200, 0.7);
    EXPECT_GT(ref.releases, 10u);
    const KernelIsa widest = simd_kernel_isa();
    int instances = 0;
    for (KernelIsa isa : {KernelIsa::Base, KernelIsa::X86_64_V3, KernelIsa::X86_64_V4}) {
        if (!set_simd_kernel_isa(isa)) continue;
        SCOPED_TRACE("instruction set level " + std::to_string(static_cast<int>(isa)));
        ++instances;
        set_thread_count(2);
        expect_same(shake(false, 200, 0.7), ref);
        set_thread_count(1);
    }
    EXPECT_TRUE(set_simd_kernel_isa(widest));
    EXPECT_GE(instances, 1);
}

}  // namespace
}  // namespace crushlab
