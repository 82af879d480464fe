#pragma once
/// \file Simulation: the DEM step — neighbour search, contact forces, gather, walls, integration.
#include <cstdint>
#include <utility>
#include <vector>

#include "contact/bonded_model.hpp"
#include "model/ball_store.hpp"
#include "model/contact_table.hpp"
#include "model/wall.hpp"

namespace crushlab {

class BinaryWriter;
class BinaryReader;

/// Settings of the engine (all SI).
struct SimulationSettings {
    LinearParams linear;                ///< linear model of unbonded ball–ball and ball–wall contacts
    double damping = 0.0;               ///< local non-viscous damping α in [0, 1)
    Vec3 gravity_m_per_s2;              ///< gravitational acceleration [m/s²]
    double fixed_time_step_s = 0.0;     ///< > 0: use this step; 0: automatic
    double time_step_factor = 0.8;      ///< safety factor f of the automatic step (0, 1]
    int time_step_interval = 100;       ///< automatic step recomputed every this many steps (and on rebuild)
    double skin_m = 0.0;                ///< Verlet skin [m]; 0: 0.2 × the smallest radius
    bool reference_joint_kernel = false;  ///< true: every joint by flat_joint_step (tests of the fast path)
    bool reference_contact_kernel = false;  ///< true: every ball–ball contact and every ball's update one by one
                                            ///< (tests of the linear and integration kernels)
    bool reference_freed_pairs = false;  ///< true: a deleted joint's pair joins the contact table at once, not
                                         ///< parked until it could touch (tests of parking)
};

/// Time spent in each stage of the step [s], accumulated. joints: the joint kernels; joint_events: the
/// serial part after them (the step's cracks in order, deletions, freed pairs into the contact table as
/// they come to touch).
struct StageTimes {
    double neighbours = 0, time_step = 0, pack = 0, contacts = 0, joints = 0, joint_events = 0, walls = 0, gather = 0,
           integrate = 0;
    /// The sum of every stage.
    double total() const {
        return neighbours + time_step + pack + contacts + joints + joint_events + walls + gather + integrate;
    }
    StageTimes operator-(const StageTimes& o) const {
        return {neighbours - o.neighbours, time_step - o.time_step, pack - o.pack, contacts - o.contacts,
                joints - o.joints, joint_events - o.joint_events, walls - o.walls, gather - o.gather,
                integrate - o.integrate};
    }
};

/// Running totals of the bonded model: the flat joints, or the parallel bonds (a case has one or the other).
/// For parallel bonds a bond is one "element": installed = bonded = the bonds installed, bonded_elements the
/// bonds intact, deleted the bonds broken (their pairs left to the linear contact), gapped = slit = 0, no
/// slip work (the linear part's slip is the linear contact's).
struct JointCounts {
    std::size_t installed = 0, bonded = 0, gapped = 0, slit = 0;  ///< at installation, by type
    std::size_t deleted = 0;                                       ///< joints deleted so far
    std::size_t bonded_elements = 0;                               ///< bonded elements left
    std::size_t cracks_tension = 0, cracks_shear = 0;              ///< element breaks so far
    double slip_work_j = 0;                                        ///< energy dissipated by element slip
    double breakage_energy_j = 0;                                  ///< strain energy held by broken elements
};

/// The DEM engine. Owns balls, walls and contacts; a lab test or a runner composes it and drives the
/// walls between steps. Every result is bitwise identical for any thread count.
class Simulation {
public:
    explicit Simulation(SimulationSettings settings);

    BallStore& balls() { return balls_; }
    const BallStore& balls() const { return balls_; }
    std::vector<Wall>& walls() { return walls_; }
    const std::vector<Wall>& walls() const { return walls_; }
    /// Adds a wall (its start point is recorded) and returns its index.
    std::size_t add_wall(const Wall& wall);
    /// Removes every wall (e.g. a genesis vessel) from the next step on.
    void clear_walls();
    /// Makes every present ball–wall contact stress-free: its current overlap becomes its reference.
    void make_wall_contacts_stress_free();
    const SimulationSettings& settings() const { return settings_; }
    SimulationSettings& settings() { return settings_; }

    /// Advances one step of time_step().
    void step();
    /// Advances n steps.
    void run(std::uint64_t n);

    double time_s() const { return time_; }
    std::uint64_t step_count() const { return step_; }
    /// The time step the next step will use [s] (computed on first use when automatic).
    double time_step_s();
    /// The automatic step estimate from the current contacts (flat-joint.md §7), before the factor.
    double critical_time_step_s() const;

    /// Σ ½mv² + ½Iω² [J], at the half-step velocities (deterministic reduction).
    double kinetic_energy_j() const;
    /// Elastic energy stored in all contacts after the last step [J].
    double elastic_energy_j() const;
    /// Number of ball–ball and ball–wall contacts touching after the last step.
    std::size_t touching_contacts() const;
    /// The contact force (ball–ball and ball–wall) on ball i after the last step [N].
    const Vec3& contact_force(std::size_t i) const { return balls_.force[i]; }
    /// Largest ball–ball overlap after the last step [m].
    double max_overlap_m() const;

    /// Installs flat joints on every ball pair whose gap is ≤ p.installation_gap_m (stress-free; types by
    /// a seeded shuffle, strengths optionally drawn per joint). Replaces any earlier joints; returns the
    /// number installed. Pairs without a joint, and contacts that form later, use the linear model.
    std::size_t install_flat_joints(const FlatJointParams& p);
    /// Takes over joints built elsewhere (a specimen file), with their full state; ball indices refer to
    /// the present ball order. The counts are rebuilt from the table (installed = its size).
    void adopt_flat_joints(JointTable joints, const FlatJointParams& p);
    const JointTable& joints() const { return joints_; }
    JointTable& joints() { return joints_; }
    const FlatJointParams& flat_joint_params() const { return joint_params_; }
    const JointCounts& joint_counts() const { return joint_counts_; }
    /// Joint-steps taken by the SIMD joint kernel so far (the rest took flat_joint_step), and those of them
    /// of joints with unbonded elements.
    std::uint64_t intact_joint_steps() const { return intact_joint_steps_; }
    std::uint64_t unbonded_kernel_joint_steps() const { return unbonded_kernel_joint_steps_; }
    /// Installs parallel bonds on every ball pair whose gap is ≤ setup.installation_gap_m (stress-free,
    /// strengths drawn per bond in pair order from setup.seed). The bonds' linear part is this simulation's
    /// linear contact (settings().linear, set before this call). Replaces any earlier bonds and resets the
    /// counts; returns the number installed. Not to be combined with flat joints.
    std::size_t install_parallel_bonds(const ParallelBondSetup& setup);
    /// Takes over parallel bonds built elsewhere (a specimen file), with their state; ball indices refer to
    /// the present ball order. Counts are rebuilt from the table.
    void adopt_parallel_bonds(ParallelBondTable bonds, const ParallelBondSetup& setup);
    const ParallelBondTable& parallel_bonds() const { return bonds_; }
    /// The parallel bonds' setup, its law's linear part set to the linear contact's.
    const ParallelBondSetup& parallel_bond_setup() const { return bond_setup_; }
    /// Installs the material's bonds (install_flat_joints or install_parallel_bonds); the linear contact
    /// must already be material.linear(). Returns the number installed.
    std::size_t install_bonds(const BondedMaterial& material);
    /// The model whose bonds are installed (flat joints when none are).
    BondedModel bonded_model() const { return bonds_.size() > 0 ? BondedModel::ParallelBond : BondedModel::FlatJoint; }
    /// Every installed bonded pair, model-independent (docs/architecture.md): the lab tests' split check,
    /// the fragments, the joints' CSV and VTK files read this. with_forces: also each pair's normal force.
    BondedPairs bonded_pairs(bool with_forces = false) const;
    /// Strain energy held by the intact parallel bonds [J].
    double parallel_bond_energy_j() const;
    /// The element breaks of the last step, in (joint, element) order, then the parallel-bond breaks in
    /// bond order (joint = the bond's index, element 0).
    const std::vector<CrackEvent>& step_cracks() const { return step_cracks_; }
    /// Elastic energy stored in the joints [J] (exact for bonded elements; for partly closed unbonded
    /// elements the normal part is N²/(2·k_n·A_closed)).
    double joint_energy_j() const;

    /// The ball–ball contact table. The pairs of joints deleted since the last neighbour rebuild join it
    /// only at the first step they could touch (parked_pairs_), so until then it lacks pairs that are apart.
    const BallContacts& ball_contacts() const { return contacts_; }
    const WallContacts& wall_contacts() const { return wall_contacts_; }
    std::uint64_t neighbour_rebuilds() const { return rebuilds_; }
    /// Freed pairs that joined the contact table because they could touch, before a rebuild took them.
    std::uint64_t admitted_pairs() const { return admitted_pairs_; }
    /// Freed pairs parked out of the contact table now (apart since their joint's deletion).
    std::size_t parked_pair_count() const { return parked_pairs_.size(); }
    /// Forces a neighbour rebuild at the next step (after balls or radii were edited by hand).
    void invalidate_neighbours() { neighbours_valid_ = false; }
    const StageTimes& stage_times() const { return times_; }
    /// Writes everything the next step depends on (a checkpoint's engine part; docs/reliability.md):
    /// balls, walls, contacts and joints with their history, the neighbour list's reference positions,
    /// the time-step state, step and time. The settings are not written (they come from the case).
    void save_state(BinaryWriter& w) const;
    /// Restores a state saved by a simulation built the same way (the same balls in the same order);
    /// the next step is then bitwise the one the saved simulation would have taken. Throws InputError
    /// through the reader on a mismatch or a damaged record.
    void load_state(BinaryReader& r);
    /// Bytes held by the ball store, the contact and joint tables and the neighbour data (capacities).
    std::size_t memory_bytes() const;

private:
    void update_neighbours_if_needed();
    /// Moves the parked pairs that could touch now (within 1e-9 of their radii's sum) into the contact
    /// table and its adjacency; the others stay parked.
    void admit_parked_pairs();
    /// A copy of the contact table with the parked pairs in it, as fresh contacts out of touch: the table
    /// joining them at once would have (checkpoints, the elastic-energy sum).
    BallContacts settled_contacts() const;
    /// Copies every ball's position, radius, velocity and spin into ball_records_ (the kernels' view).
    void pack_ball_records();
    void compute_contact_forces();
    /// The linear law of ball–ball contact k, one contact at a time (the reference of the kernel).
    void contact_step(std::size_t k, double dt);
    void compute_wall_forces();
    void compute_joint_forces(double dt);
    /// The bond part of every intact parallel bond (engine/parallel_bonds.cpp); its breaks join step_cracks_.
    void compute_parallel_bond_forces(double dt);
    /// Removes the pairs an active flat joint holds (they take the joint's law, not the linear one).
    std::vector<BallPair> drop_joined_pairs(std::vector<BallPair> pairs) const;
    /// Makes the present contacts of every wall (or of the walls pending a stress-free start) take
    /// their current overlap as reference.
    void set_wall_references(bool only_pending);
    void gather_forces();
    void integrate(double dt);
    void move_walls(double dt);
    double skin() const;

    SimulationSettings settings_;
    BallStore balls_;
    std::vector<Wall> walls_;
    BallContacts contacts_;
    WallContacts wall_contacts_;
    Adjacency adjacency_, wall_adjacency_, joint_adjacency_;
    JointTable joints_;
    FlatJointParams joint_params_;
    JointCounts joint_counts_;
    std::vector<CrackEvent> step_cracks_;
    std::vector<std::vector<CrackEvent>> thread_cracks_;
    std::vector<std::uint8_t> joint_delete_;
    /// Pairs freed by a joint's deletion that are not in the contact table yet, sorted like it. The gap and
    /// PFC rules delete a joint with its balls apart (the diameter rule may not: such a pair joins at the
    /// next step's start), and a pair that is apart adds nothing to any step (its slots hold zeros, its
    /// state is a new pair's), so it joins the table only at the first step it could touch, or at the next
    /// neighbour rebuild, which finds it by search: the same bits as joining at once, without a pass over
    /// the whole table at every step that deletes a joint. Checkpoints and the energy sum see the table
    /// the pairs would have joined.
    std::vector<BallPair> parked_pairs_;
    std::uint64_t admitted_pairs_ = 0;
    std::vector<std::uint64_t> joint_intact_parts_, joint_unbonded_parts_;
    std::uint64_t intact_joint_steps_ = 0, unbonded_kernel_joint_steps_ = 0;
    /// Per thread: the nonzero slip energies of one block's joints, summed in joint order.
    std::vector<std::vector<std::pair<std::uint32_t, double>>> thread_slip_terms_;
    std::vector<double> joint_slip_parts_;        ///< per-block slip work of the last step
    ParallelBondTable bonds_;
    ParallelBondSetup bond_setup_;
    Adjacency bond_adjacency_;
    std::vector<std::vector<ParallelBondBreak>> thread_bond_breaks_;  ///< per thread: the step's breaks
    std::vector<std::vector<std::uint32_t>> thread_bond_broken_;      ///< per thread: their bonds' indices
    std::vector<double> ball_records_;        ///< kBallRecord doubles a ball, packed at the start of each step
    std::vector<Vec3> reference_positions_;   ///< ball positions at the last rebuild
    std::vector<Vec3> wall_reference_points_;  ///< wall points at the last rebuild
    bool neighbours_valid_ = false;
    double built_skin_ = 0.0;                  ///< skin of the current neighbour list [m]
    std::vector<std::uint8_t> stress_free_pending_;  ///< walls whose present contacts start at zero force
    double time_ = 0.0;
    double dt_ = 0.0;
    std::uint64_t step_ = 0;
    std::uint64_t last_dt_step_ = 0;
    std::uint64_t rebuilds_ = 0;
    StageTimes times_;
};

}  // namespace crushlab
