#pragma once
/// \file PFC's linear parallel bond (Potyondy & Cundall 2004; Itasca's `linearpbond`), docs/parallel-bond.md:
/// parameters, the state of one bond, the force law of one bonded pair for one step, and the engine's table
/// of bonds (engine/parallel_bonds.cpp steps it).
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace crushlab {

class Rng;

/// Parameters of the linear parallel-bond material (PFC's names in docs/parallel-bond.md).
struct ParallelBondParams {
    // The linear part (PFC: `deformability emod kratio`, `fric`), the same law as crushlab's linear contact.
    double effective_modulus_pa = 1e9;  ///< E* [Pa]: k_n = π·r²·E*/(R1 + R2), r = min(R1, R2)
    double stiffness_ratio = 2.0;       ///< κ* = k_n/k_s
    double friction = 0.5;              ///< μ of the linear part, bonded or not
    // The bond part (PFC: `pb_deformability emod kratio`, `pb_ten`, `pb_coh`, `pb_fa`, `pb_rmul`, `pb_mcf`).
    double bond_effective_modulus_pa = 1e9;   ///< Ē* [Pa]: k̄_n = Ē*/(R1 + R2) per unit area [Pa/m]
    double bond_stiffness_ratio = 2.0;        ///< κ̄* = k̄_n/k̄_s
    double bond_tensile_strength_pa = 0.0;    ///< mean σ̄_c [Pa] ≥ 0
    double bond_tensile_strength_std_pa = 0;  ///< its standard deviation over bonds [Pa]
    double bond_cohesion_pa = 0.0;            ///< mean c̄ [Pa] ≥ 0
    double bond_cohesion_std_pa = 0;          ///< its standard deviation over bonds [Pa]
    double bond_friction_angle_deg = 0.0;     ///< φ̄ [deg] in [0, 90)
    double radius_multiplier = 1.0;           ///< λ̄ > 0: R̄ = λ̄·min(R1, R2)
    double moment_contribution = 1.0;         ///< β̄ in [0, 1]: the share of the moments in the bond stresses
};

/// How a simulation installs parallel bonds (a case's [parallel_bond] table, docs/parallel-bond.md).
struct ParallelBondSetup {
    /// The bond part. Its linear part (E*, κ*, μ) is set by the engine to its own linear contact's: a
    /// bonded pair's linear part is its linear contact.
    ParallelBondParams law;
    double installation_gap_m = 0;  ///< bonds every pair with a surface gap ≤ this [m] ≥ 0
    std::uint64_t seed = 1;         ///< the seed of the strength draws
};

/// The cross-section of a bond: a disk of radius R̄ on the contact plane, centred on the contact point.
struct ParallelBondSection {
    double radius_m = 0;          ///< R̄ = λ̄·min(R1, R2) [m]
    double area_m2 = 0;           ///< Ā = πR̄² [m²]
    double inertia_m4 = 0;        ///< Ī = πR̄⁴/4, about a diameter [m⁴]
    double polar_inertia_m4 = 0;  ///< J̄ = πR̄⁴/2, about the normal [m⁴]
};

/// The section of a bond between balls of radii r1_m and r2_m.
ParallelBondSection parallel_bond_section(double radius_multiplier, double r1_m, double r2_m);

/// Where a bond is in its life (PFC's `pb_state`, docs/parallel-bond.md §1).
enum class ParallelBondStatus : std::uint8_t { Bonded = 0, BrokenTension = 1, BrokenShear = 2 };

/// One bonded pair: what was mixed when the bond was installed, and the state the law carries. Vectors in
/// the contact plane are stored as components on the pair's own frame (t1, t2 = n × t1), which follows the
/// contact every step, so that carrying t1 carries the stored forces and moments with it.
struct ParallelBond {
    // Mixed once, at installation:
    ParallelBondSection section;
    double bond_normal_stiffness_pa_per_m = 0;  ///< k̄_n = Ē*/(R1 + R2) [Pa/m]
    double bond_shear_stiffness_pa_per_m = 0;   ///< k̄_s = k̄_n/κ̄* [Pa/m]
    double normal_stiffness_n_per_m = 0;        ///< linear part's k_n = π·min(R1, R2)²·E*/(R1 + R2) [N/m]
    double shear_stiffness_n_per_m = 0;         ///< linear part's k_s = k_n/κ* [N/m]
    double tensile_strength_pa = 0;             ///< σ̄_c of this bond [Pa]
    double cohesion_pa = 0;                     ///< c̄ of this bond [Pa]
    double tan_friction_angle = 0;              ///< tan φ̄
    // State:
    ParallelBondStatus status = ParallelBondStatus::Bonded;
    Vec3 normal;                       ///< unit normal from ball 1 to ball 2 (last step)
    Vec3 axis1;                        ///< t1, the frame's first in-plane axis (global, last step)
    double bond_normal_force_n = 0;    ///< F̄_n, tension-positive [N]
    Vec2 bond_shear_force_n;           ///< F̄_s on ball 2, on (t1, t2) [N]
    double bond_twist_moment_n_m = 0;  ///< M̄_t on ball 2 about n [N·m]
    Vec2 bond_bending_moment_n_m;      ///< M̄_b on ball 2, on (t1, t2) [N·m]
    Vec2 linear_shear_force_n;         ///< the linear part's shear force on ball 2, on (t1, t2) [N]
};

/// σ̄_c and c̄ of one bond.
struct ParallelBondStrengths {
    double tensile_strength_pa = 0;
    double cohesion_pa = 0;
};

/// Draws one bond's strengths from normal distributions of the parameters' means and deviations, truncated
/// at zero by redrawing (σ̄_c first, then c̄; a zero deviation gives the mean and draws nothing).
ParallelBondStrengths draw_parallel_bond_strengths(const ParallelBondParams& p, Rng& rng);

/// A stress-free bond between balls of radii r1_m, r2_m along the unit normal n (ball 1 to ball 2), with the
/// given strengths. PFC installs a bond with zero force and moment whatever the balls' gap.
ParallelBond make_parallel_bond(const ParallelBondParams& p, double r1_m, double r2_m, const Vec3& n,
                                const ParallelBondStrengths& strengths);

/// The kinematics of one bonded pair for one step (from the engine), as for the flat joint.
struct ParallelBondKinematics {
    Vec3 normal;                     ///< current unit normal from ball 1 to ball 2
    Vec3 contact_point_m;            ///< x_c, the centre of the bond's section [m]
    Vec3 shear_increment_m;          ///< Δδ_s, tangential displacement of 2 relative to 1 at x_c [m]
    double normal_increment_m = 0;   ///< Δδ_n, normal displacement of 2 relative to 1, > 0 opening [m]
    Vec3 bend_increment_rad;         ///< Δθ_b, the in-plane part of (ω2 − ω1)·Δt [rad]
    double twist_increment_rad = 0;  ///< Δθ_t = (ω2 − ω1)·Δt·n [rad]
    Vec3 mean_rotation_rad;          ///< ½(ω1 + ω2)·Δt, the frame's rotation about itself [rad]
    double overlap_m = 0;            ///< R1 + R2 − |x2 − x1|, the linear part's overlap; > 0 touching [m]
};

/// How a bond broke.
enum class BondBreakMode : std::uint8_t { Tension = 0, Shear = 1 };

/// One bond break (fields as the flat joint's CrackEvent names them, for the seam to map).
struct ParallelBondBreak {
    BondBreakMode mode = BondBreakMode::Tension;
    Vec3 position_m;    ///< the bond's centre x_c [m]
    Vec3 normal;        ///< the bond's normal
    double size_m = 0;  ///< 2R̄, the section's diameter [m]
    double sigma_pa = 0;  ///< σ̄ = F̄_n/Ā + β̄·|M̄_b|·R̄/Ī of the trial state that broke, tension-positive [Pa]
    double sigma_bending_pa = 0;   ///< its bending part β̄·|M̄_b|·R̄/Ī [Pa]
    double tau_pa = 0;             ///< τ̄ = |F̄_s|/Ā + β̄·|M̄_t|·R̄/J̄ of that state [Pa]
    double shear_strength_pa = 0;  ///< τ̄_c = c̄ − (F̄_n/Ā)·tan φ̄ of that state [Pa]
    double energy_j = 0;           ///< strain energy the bond held in that state [J]
};

/// What one step gives back: the forces on ball 2 and their parts. Ball 1 gets −force_n and
/// −moment_n_m − d × force_n about its centre, d from ball 1's centre to ball 2's (the engine converts).
struct ParallelBondStepResult {
    Vec3 force_n;            ///< total force on ball 2 [N]: linear part + bond
    Vec3 moment_n_m;         ///< total moment on ball 2 about x_c [N·m] (the bond's; the linear part has none)
    Vec3 bond_force_n;       ///< the bond's part of force_n: −F̄_n·n + F̄_s [N]
    Vec3 bond_moment_n_m;    ///< the bond's moment on ball 2 about x_c: M̄_t·n + M̄_b [N·m]
    Vec3 linear_force_n;     ///< the linear part's force on ball 2 [N]
    bool broke = false;      ///< the bond broke this step (one event appended)
    bool sliding = false;    ///< the linear part's shear force is at its Coulomb limit
    double slip_work_j = 0;  ///< energy dissipated by the linear part's slip this step [J]
};

/// Advances one bonded pair by one step: the frame follows the contact, the linear part's force (no tension,
/// Coulomb slip), and while bonded the bond's incremental force and moments, its stresses and its strength
/// checks (tension first, then shear). A bond that breaks carries nothing from this step on, and one event
/// is appended to events. Never throws, logs or allocates beyond events.
ParallelBondStepResult parallel_bond_step(ParallelBond& b, const ParallelBondKinematics& kin,
                                          const ParallelBondParams& p, std::vector<ParallelBondBreak>& events);

/// The bond's stresses of its current state, tension-positive [Pa]: σ̄ (x) and τ̄ (y); zero once broken.
Vec2 parallel_bond_stresses(const ParallelBond& b, const ParallelBondParams& p);

/// The strain energy the bond holds [J]: F̄_n²/(2k̄_nĀ) + |F̄_s|²/(2k̄_sĀ) + M̄_t²/(2k̄_sJ̄) + |M̄_b|²/(2k̄_nĪ).
double parallel_bond_strain_energy(const ParallelBond& b);

/// The parallel bonds of a simulation. In the engine a bond's linear part is the pair's entry in the
/// linear contact table (the engine steps the law with overlap 0, so only the bond part acts here); the
/// slots force and moment2 hold the bond's force on ball 2 and its moment about ball 2's centre.
struct ParallelBondTable {
    std::vector<std::uint32_t> ball1, ball2;  ///< ball indices, id(ball1) < id(ball2), sorted by the id pair
    std::vector<ParallelBond> bond;           ///< the state of each bond
    std::vector<Vec3> force;                  ///< the bond's force on ball 2 after the last step [N]
    std::vector<Vec3> moment2;                ///< its moment on ball 2 about ball 2's centre [N·m]
    std::size_t size() const { return bond.size(); }
};

/// Gives a table built with law `from` the law `to` (as reassign_joint_material for flat joints,
/// docs/calibration.md §3): k̄_n scales with Ē* and with it F̄_n and M̄_b, k̄_s = k̄_n/κ̄* and with it F̄_s and
/// M̄_t, so that every bond keeps its displacements; strengths scale with their means (exactly the new mean
/// when the old one is zero); tan φ̄ is set. The linear part is not touched (it is the linear contact's).
void reassign_parallel_bond_material(ParallelBondTable& t, const ParallelBondParams& from, const ParallelBondParams& to);

}  // namespace crushlab
