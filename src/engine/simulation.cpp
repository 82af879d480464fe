#include "engine/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "contact/linear_kernel.hpp"
#include "engine/integrate_kernel.hpp"
#include "core/parallel.hpp"
#include "search/neighbour_search.hpp"

namespace crushlab {
namespace {

// The normal stiffness of a ball–wall contact: the linear model's deformability with L = r, and the
// wall's own E* where it has one.
double wall_normal_stiffness(const LinearParams& p, const Wall& w, double r) {
    return w.effective_modulus_pa > 0.0 ? std::numbers::pi * r * w.effective_modulus_pa : linear_normal_stiffness(p, r, r);
}

using Clock = std::chrono::steady_clock;

// How many groups of contacts ahead the step fetches the partner balls' records.
constexpr std::size_t kPrefetchGroups = 6;
// How many joint entries ahead the gather fetches a joint's force and moment (about three balls' worth).
constexpr std::size_t kGatherPrefetchEntries = 24;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Applies local non-viscous damping to one component and returns the damped force:
/// F_d = −α·|F|·sign(v) (flat-joint.md §7); F itself when α or v is zero. Written as selections, not
/// branches: the sign of a velocity component is a coin toss the branch predictor loses half the time.
inline double damped(double f, double v, double alpha) {
    const double d = f - alpha * std::abs(f) * (v > 0.0 ? 1.0 : -1.0);
    return (alpha == 0.0) | (v == 0.0) ? f : d;
}

}  // namespace

Simulation::Simulation(SimulationSettings settings) : settings_(settings) {}

std::size_t Simulation::add_wall(const Wall& wall) {
    walls_.push_back(wall);
    walls_.back().start_point_m = wall.point_m;
    stress_free_pending_.push_back(wall.stress_free_start ? 1 : 0);
    neighbours_valid_ = false;
    return walls_.size() - 1;
}

void Simulation::clear_walls() {
    walls_.clear();
    stress_free_pending_.clear();
    neighbours_valid_ = false;
}

void Simulation::make_wall_contacts_stress_free() {
    update_neighbours_if_needed();
    set_wall_references(false);
}

void Simulation::set_wall_references(bool only_pending) {
    for (std::size_t k = 0; k < wall_contacts_.size(); ++k) {
        const std::uint32_t w = wall_contacts_.wall[k];
        if (only_pending && !stress_free_pending_[w]) continue;
        const std::uint32_t i = wall_contacts_.ball[k];
        double gap;
        Vec3 n;
        if (ball_wall_gap(walls_[w], balls_.position[i], balls_.radius[i], gap, n))
            wall_contacts_.reference_overlap[k] = std::max(0.0, -gap);
    }
}

double Simulation::skin() const {
    if (settings_.skin_m > 0.0) return settings_.skin_m;
    double rmin = std::numeric_limits<double>::max();
    for (double r : balls_.radius) rmin = std::min(rmin, r);
    return balls_.size() ? 0.2 * rmin : 1e-3;
}

void Simulation::step() {
    update_neighbours_if_needed();
    if (!parked_pairs_.empty()) admit_parked_pairs();
    const auto t0 = Clock::now();
    const double dt = time_step_s();
    times_.time_step += seconds_since(t0);
    if (std::find(stress_free_pending_.begin(), stress_free_pending_.end(), 1) != stress_free_pending_.end()) {
        set_wall_references(true);  // walls added stress-free start from the overlaps present now
        std::fill(stress_free_pending_.begin(), stress_free_pending_.end(), 0);
    }
    const auto t1 = Clock::now();
    pack_ball_records();
    times_.pack += seconds_since(t1);
    compute_contact_forces();
    compute_joint_forces(dt);
    compute_parallel_bond_forces(dt);
    compute_wall_forces();
    gather_forces();
    integrate(dt);
    move_walls(dt);
    time_ += dt;
    ++step_;
}

void Simulation::run(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) step();
}

void Simulation::update_neighbours_if_needed() {
    const auto t0 = Clock::now();
    const double half_skin = 0.5 * built_skin_;  // the skin the current list was built with
    bool rebuild = !neighbours_valid_ || reference_positions_.size() != balls_.size() ||
                   wall_reference_points_.size() != walls_.size();
    if (!rebuild) {
        const std::size_t n = balls_.size();
        double max_d2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_d2) if (n >= kParallelMin)
        for (std::size_t i = 0; i < n; ++i)
            max_d2 = std::max(max_d2, norm2(balls_.position[i] - reference_positions_[i]));
        rebuild = max_d2 > half_skin * half_skin;
        for (std::size_t w = 0; w < walls_.size() && !rebuild; ++w)
            rebuild = norm2(walls_[w].point_m - wall_reference_points_[w]) > half_skin * half_skin;
    }
    if (rebuild) {
        const double s = skin();
        built_skin_ = s;
        parked_pairs_.clear();  // the search finds those within the skin, with a new pair's state as parked
        contacts_.rebuild(drop_joined_pairs(find_ball_pairs(balls_, s)), balls_.id);
        wall_contacts_.rebuild(find_wall_pairs(balls_, walls_, s), balls_.id);
        adjacency_.build(contacts_, balls_.size());
        wall_adjacency_.build(wall_contacts_, balls_.size());
        // The joints deleted since the last rebuild leave their balls' lists: their slots hold zeros, which
        // change no sum of the gather or the time step (a deleted joint is skipped there), so only reads go.
        if (joint_counts_.deleted > 0)
            joint_adjacency_.build(joints_.ball1, joints_.ball2, balls_.size(), joints_.active.data());
        reference_positions_ = balls_.position;
        wall_reference_points_.resize(walls_.size());
        for (std::size_t w = 0; w < walls_.size(); ++w) wall_reference_points_[w] = walls_[w].point_m;
        neighbours_valid_ = true;
        ++rebuilds_;
        if (settings_.fixed_time_step_s <= 0.0) dt_ = 0.0;  // recompute with the new contacts
    }
    times_.neighbours += seconds_since(t0);
}

void Simulation::admit_parked_pairs() {
    const auto t0 = Clock::now();
    std::vector<BallPair> admitted;
    std::size_t kept = 0;
    for (const BallPair& pair : parked_pairs_) {
        const double reach = balls_.radius[pair.first] + balls_.radius[pair.second];
        // Touching is overlap > 0; the margin leaves no rounding of that test to chance.
        if (norm(balls_.position[pair.second] - balls_.position[pair.first]) < reach * (1.0 + 1e-9))
            admitted.push_back(pair);
        else
            parked_pairs_[kept++] = pair;
    }
    parked_pairs_.resize(kept);
    if (!admitted.empty()) {
        admitted_pairs_ += admitted.size();
        const std::vector<std::uint32_t> added = contacts_.insert(admitted, balls_.id);
        adjacency_.insert(contacts_, added, balls_.size());
    }
    times_.joint_events += seconds_since(t0);
}

BallContacts Simulation::settled_contacts() const {
    BallContacts table = contacts_;
    table.insert(parked_pairs_, balls_.id);
    return table;
}

double Simulation::time_step_s() {
    if (settings_.fixed_time_step_s > 0.0) return settings_.fixed_time_step_s;
    if (dt_ == 0.0 || step_ - last_dt_step_ >= static_cast<std::uint64_t>(settings_.time_step_interval)) {
        if (!neighbours_valid_) update_neighbours_if_needed();
        if (!parked_pairs_.empty()) admit_parked_pairs();  // a pair that could touch counts, as in a step
        dt_ = settings_.time_step_factor * critical_time_step_s();
        last_dt_step_ = step_;
    }
    return dt_;
}

double Simulation::critical_time_step_s() const {
    const std::size_t n = balls_.size();
    if (n == 0) return 1.0;
    const LinearParams& p = settings_.linear;
    // Stiffness sums from the geometric overlaps of the candidate pairs and the joints (no dependence on flags).
    // The linear stiffness of pair (i, j) (i its first ball) on ball `self`, when the two overlap.
    auto ball_ball = [&](std::uint32_t i, std::uint32_t j, std::uint32_t self, double& kt, double& kr) {
        const double dist = norm(balls_.position[j] - balls_.position[i]);
        const double ri = balls_.radius[i], rj = balls_.radius[j];
        if (dist >= ri + rj) return;
        const double kn = linear_normal_stiffness(p, std::min(ri, rj), ri + rj);
        const double ks = kn / p.stiffness_ratio;
        const double lever = (self == i ? ri : rj) - 0.5 * (ri + rj - dist);
        kt += std::max(kn, ks);
        kr += ks * lever * lever;
    };
    double best = std::numeric_limits<double>::max();
#pragma omp parallel for schedule(static) reduction(min : best) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
        const double r = balls_.radius[i];
        double kt = 0.0, kr = 0.0;
        const auto self = static_cast<std::uint32_t>(i);
        if (i + 1 < adjacency_.offsets.size())
            for (std::uint32_t e = adjacency_.offsets[i]; e < adjacency_.offsets[i + 1]; ++e)
                ball_ball(contacts_.ball1[adjacency_.entries[e] >> 1], contacts_.ball2[adjacency_.entries[e] >> 1], self, kt, kr);
        if (i + 1 < wall_adjacency_.offsets.size())
            for (std::uint32_t e = wall_adjacency_.offsets[i]; e < wall_adjacency_.offsets[i + 1]; ++e) {
                const std::uint32_t k = wall_adjacency_.entries[e];
                double gap;
                Vec3 nrm;
                if (!ball_wall_gap(walls_[wall_contacts_.wall[k]], balls_.position[i], r, gap, nrm) || gap >= 0.0)
                    continue;
                const double kn = wall_normal_stiffness(p, walls_[wall_contacts_.wall[k]], r);
                const double ks = kn / p.stiffness_ratio;
                kt += std::max(kn, ks);
                kr += ks * (r + gap) * (r + gap);
            }
        if (i + 1 < joint_adjacency_.offsets.size())
            for (std::uint32_t e = joint_adjacency_.offsets[i]; e < joint_adjacency_.offsets[i + 1]; ++e) {
                const std::uint32_t k = joint_adjacency_.entries[e] >> 1;
                if (!joints_.active[k]) continue;
                // flat-joint.md §7: k_n·A for translation; k_n·πR̄⁴/4 + k_s·πR̄⁴/2 + k_s·A·ℓ² for rotation.
                const double rj = joints_.radius_m[k];
                const double area = std::numbers::pi * rj * rj;
                const double kn = joints_.normal_stiffness[k];
                const double ks = kn / joint_params_.stiffness_ratio;
                const std::uint32_t other = (joints_.ball1[k] == self) ? joints_.ball2[k] : joints_.ball1[k];
                const double gap = norm(balls_.position[other] - balls_.position[i]) - r - balls_.radius[other];
                const double lever = r + 0.5 * gap;
                kt += std::max(kn, ks) * area;
                kr += kn * area * rj * rj / 4.0 + ks * area * rj * rj / 2.0 + ks * area * lever * lever;
                // Only the joint's law acts on a joined pair (the contact table leaves it out), overlapping or
                // not: its linear stiffness is not counted. A deleted joint's pair is out of touch when it
                // enters the contact table, and is counted like any other pair once it touches.
            }
        if (i + 1 < bond_adjacency_.offsets.size())
            for (std::uint32_t e = bond_adjacency_.offsets[i]; e < bond_adjacency_.offsets[i + 1]; ++e) {
                const std::uint32_t k = bond_adjacency_.entries[e] >> 1;
                const ParallelBond& bond = bonds_.bond[k];
                if (bond.status != ParallelBondStatus::Bonded) continue;
                // The bond part only (docs/parallel-bond.md): k̄_n·Ā for translation; k̄_n·Ī + k̄_s·J̄ + k̄_s·Ā·ℓ²
                // for rotation. The pair's linear part is its linear contact, counted above when it overlaps.
                const ParallelBondSection& sec = bond.section;
                const double kn = bond.bond_normal_stiffness_pa_per_m, ks = bond.bond_shear_stiffness_pa_per_m;
                const std::uint32_t other = (bonds_.ball1[k] == self) ? bonds_.ball2[k] : bonds_.ball1[k];
                const double gap = norm(balls_.position[other] - balls_.position[i]) - r - balls_.radius[other];
                const double lever = r + 0.5 * gap;
                kt += std::max(kn, ks) * sec.area_m2;
                kr += kn * sec.inertia_m4 + ks * sec.polar_inertia_m4 + ks * sec.area_m2 * lever * lever;
            }
        // A ball without contacts is given one nominal contact with a like ball.
        const double kn_nominal = linear_normal_stiffness(p, r, 2.0 * r);
        const double ks_nominal = kn_nominal / p.stiffness_ratio;
        kt = std::max(kt, std::max(kn_nominal, ks_nominal));
        kr = std::max(kr, ks_nominal * r * r);
        const double limit = std::min(std::sqrt(balls_.mass[i] / kt), std::sqrt(balls_.inertia[i] / kr));
        best = std::min(best, limit);
    }
    return best;
}

void Simulation::pack_ball_records() {
    const BallStore& b = balls_;
    const std::size_t n = b.size();
    ball_records_.resize(n * kBallRecord);
    double* out = ball_records_.data();
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
        double* r = out + i * kBallRecord;
        r[0] = b.position[i].x; r[1] = b.position[i].y; r[2] = b.position[i].z; r[3] = b.radius[i];
        r[4] = b.velocity[i].x; r[5] = b.velocity[i].y; r[6] = b.velocity[i].z;
        r[7] = b.spin[i].x; r[8] = b.spin[i].y; r[9] = b.spin[i].z;
    }
}

void Simulation::compute_contact_forces() {
    const auto t0 = Clock::now();
    const double dt = dt_ > 0.0 ? dt_ : settings_.fixed_time_step_s;
    const LinearParams& p = settings_.linear;
    const std::size_t m = contacts_.size();
    const BallStore& b = balls_;
    const JointBallView view{b.position.data(), b.velocity.data(), b.spin.data(), b.radius.data(), ball_records_.data()};
    // Whole groups through the linear-contact kernel (its bits are the reference's); the last few, and
    // every contact when the settings ask for the reference, one by one.
    const std::size_t groups = settings_.reference_contact_kernel ? 0 : m / kContactLanes;
    const std::size_t rest = groups * kContactLanes;
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
    for (std::size_t g = 0; g < groups; ++g) {
        // The partner balls of a group a few groups ahead, fetched early (as the joint step does).
        if (g + kPrefetchGroups < groups)
            for (std::size_t k = (g + kPrefetchGroups) * kContactLanes; k < (g + kPrefetchGroups + 1) * kContactLanes; ++k) {
                const double* ahead = ball_records_.data() + kBallRecord * static_cast<std::size_t>(contacts_.ball2[k]);
                __builtin_prefetch(ahead);
                __builtin_prefetch(ahead + kBallRecord - 1);
            }
        linear_contact_steps(contacts_, g * kContactLanes, view, p, dt);
    }
    for (std::size_t k = rest; k < m; ++k) contact_step(k, dt);
    times_.contacts += seconds_since(t0);
}

void Simulation::contact_step(std::size_t k, double dt) {
    const LinearParams& p = settings_.linear;
    const BallStore& b = balls_;
    // A pair out of contact holds nothing: its slots are cleared once, when it leaves, and a pair that
    // stays apart costs no stores.
    auto release = [&] {
        if (!contacts_.touching[k]) return;
        contacts_.shear_force[k] = {};
        contacts_.force[k] = {};
        contacts_.moment1[k] = {};
        contacts_.moment2[k] = {};
        contacts_.normal_force[k] = 0.0;
        contacts_.touching[k] = 0;
    };
    const std::uint32_t i = contacts_.ball1[k], j = contacts_.ball2[k];
    const Vec3 d = b.position[j] - b.position[i];
    const double dist = norm(d);
    const double ri = b.radius[i], rj = b.radius[j];
    const double overlap = ri + rj - dist;
    if (overlap <= 0.0 || dist == 0.0) {
        release();
        return;
    }
    const Vec3 n = d / dist;
    const Vec3 xc = b.position[i] + n * (ri - 0.5 * overlap);
    const Vec3 vrel = (b.velocity[j] + cross(b.spin[j], xc - b.position[j])) -
                      (b.velocity[i] + cross(b.spin[i], xc - b.position[i]));
    const Vec3 step_disp = vrel * dt;
    ContactKinematics kin{n, overlap, step_disp - n * dot(step_disp, n), (b.spin[i] + b.spin[j]) * (0.5 * dt)};
    const double kn = linear_normal_stiffness(p, std::min(ri, rj), ri + rj);
    const Vec3 old_n = contacts_.touching[k] ? contacts_.normal[k] : n;
    const LinearForce f = linear_force(kin, kn, p.stiffness_ratio, p.friction, old_n, contacts_.shear_force[k]);
    contacts_.force[k] = f.force_on_2_n;
    contacts_.moment2[k] = cross(xc - b.position[j], f.force_on_2_n);
    contacts_.moment1[k] = cross(xc - b.position[i], -f.force_on_2_n);
    contacts_.normal_force[k] = kn * overlap;
    contacts_.normal[k] = n;
    contacts_.touching[k] = 1;
}

void Simulation::compute_wall_forces() {
    const auto t0 = Clock::now();
    const double dt = dt_ > 0.0 ? dt_ : settings_.fixed_time_step_s;
    const LinearParams& p = settings_.linear;
    const std::size_t m = wall_contacts_.size();
    const BallStore& b = balls_;
    WallContacts& wc = wall_contacts_;
#pragma omp parallel for schedule(static) if (m >= kParallelMin)
    for (std::size_t k = 0; k < m; ++k) {
        const std::uint32_t i = wc.ball[k];
        const Wall& w = walls_[wc.wall[k]];
        const double r = b.radius[i];
        double gap;
        Vec3 n;
        const bool faces = ball_wall_gap(w, b.position[i], r, gap, n);
        const double overlap = -gap - wc.reference_overlap[k];
        if (!faces || overlap <= 0.0) {
            if (!faces || gap >= 0.0) wc.reference_overlap[k] = 0.0;  // contact lost: reference is spent
            wc.shear_force[k] = {};
            wc.force[k] = {};
            wc.moment[k] = {};
            wc.energy[k] = 0.0;
            wc.touching[k] = 0;
            continue;
        }
        const Vec3 xc = b.position[i] - n * (r + 0.5 * gap);
        const Vec3 vrel = b.velocity[i] + cross(b.spin[i], xc - b.position[i]) - w.velocity_m_per_s;
        const Vec3 step_disp = vrel * dt;
        ContactKinematics kin{n, overlap, step_disp - n * dot(step_disp, n), b.spin[i] * (0.5 * dt)};
        const double kn = wall_normal_stiffness(p, w, r);
        const double mu = w.friction >= 0.0 ? w.friction : p.friction;
        const Vec3 old_n = wc.touching[k] ? wc.normal[k] : n;
        const LinearForce f = linear_force(kin, kn, p.stiffness_ratio, mu, old_n, wc.shear_force[k]);
        wc.force[k] = f.force_on_2_n;
        wc.moment[k] = cross(xc - b.position[i], f.force_on_2_n);
        const double fn = kn * overlap;
        wc.energy[k] = 0.5 * fn * fn / kn + 0.5 * norm2(wc.shear_force[k]) * p.stiffness_ratio / kn;
        wc.normal[k] = n;
        wc.touching[k] = 1;
    }
    // Wall reactions, summed in the table's fixed (ball id, wall) order.
    for (Wall& w : walls_) w.force_n = {};
    for (std::size_t k = 0; k < m; ++k)
        if (wc.touching[k]) walls_[wc.wall[k]].force_n -= wc.force[k];
    times_.walls += seconds_since(t0);
}

void Simulation::gather_forces() {
    const auto t0 = Clock::now();
    const std::size_t n = balls_.size();
    // Sums ball i's pair forces through an adjacency in its fixed (partner-id) order: the low bit of an
    // entry says whether the ball is the pair's second ball (force and moment2 as stored) or its first
    // (−force, and moment1). Contacts store moment1; a joint does not, and its ball1 gets −M2 − d × F, d
    // from ball1's centre to ball2's (the pair's moments about the two centres differ by (x1 − x2) × F).
    // Contacts out of touch are added as they are, without a test (whether a pair touches is a coin toss
    // for the branch predictor): their slots hold zeros, and a sum that starts at +0 and only ever adds is
    // never −0, so adding ±0 leaves its bits as they were.
    // A bonded model's slots (flat joints, parallel bonds) through its adjacency: ball2's as stored; ball1
    // gets −F and −M2 − d × F. The pair a few entries ahead (a later ball's, at the end of a ball's list):
    // its force and moment, which the bond step wrote out of cache's reach on large specimens, fetched early.
    const auto add_bonded = [this](const Adjacency& adjacency, const Vec3* force, const Vec3* moment2,
                                   const std::uint32_t* ball2, std::size_t i, Vec3& f, Vec3& m) {
        if (i + 1 >= adjacency.offsets.size()) return;
        const std::uint32_t* entries = adjacency.entries.data();
        const std::size_t entry_count = adjacency.entries.size();
        const auto prefetch = [&](std::uint32_t e) {
            if (e + kGatherPrefetchEntries < entry_count) {
                const std::uint32_t ahead = entries[e + kGatherPrefetchEntries] >> 1;
                __builtin_prefetch(&force[ahead]);
                __builtin_prefetch(&moment2[ahead]);
            }
        };
        // The ball's pairs as their second ball, then as their first (Adjacency::firsts): the entries'
        // order, without a branch on the side (where a ball's list changes side is a coin toss).
        const std::uint32_t split = adjacency.firsts[i], end = adjacency.offsets[i + 1];
        for (std::uint32_t e = adjacency.offsets[i]; e < split; ++e) {
            prefetch(e);
            const std::uint32_t k = entries[e] >> 1;
            f += force[k];
            m += moment2[k];
        }
        for (std::uint32_t e = split; e < end; ++e) {
            prefetch(e);
            const std::uint32_t k = entries[e] >> 1;
            f -= force[k];
            m -= moment2[k] + cross(balls_.position[ball2[k]] - balls_.position[i], force[k]);
        }
    };
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 f, m;
        const BallContacts& c = contacts_;
        // Without a branch on the ball's side (another coin toss): f + (−1)·F has the bits of f − F.
        const Vec3* const moments[2] = {c.moment1.data(), c.moment2.data()};
        static constexpr double kSign[2] = {-1.0, 1.0};
        for (std::uint32_t e = adjacency_.offsets[i]; e < adjacency_.offsets[i + 1]; ++e) {
            const std::uint32_t entry = adjacency_.entries[e];
            const std::uint32_t k = entry >> 1;
            const std::uint32_t second = entry & 1u;
            f += c.force[k] * kSign[second];
            m += moments[second][k];
        }
        for (std::uint32_t e = wall_adjacency_.offsets[i]; e < wall_adjacency_.offsets[i + 1]; ++e) {
            const std::uint32_t k = wall_adjacency_.entries[e];
            f += wall_contacts_.force[k];
            m += wall_contacts_.moment[k];
        }
        add_bonded(joint_adjacency_, joints_.force.data(), joints_.moment2.data(), joints_.ball2.data(), i, f, m);
        add_bonded(bond_adjacency_, bonds_.force.data(), bonds_.moment2.data(), bonds_.ball2.data(), i, f, m);
        balls_.force[i] = f;
        balls_.moment[i] = m;
    }
    times_.gather += seconds_since(t0);
}

void Simulation::integrate(double dt) {
    const auto t0 = Clock::now();
    BallStore& b = balls_;
    const std::size_t n = b.size();
    const double alpha = settings_.damping;
    const Vec3 g = settings_.gravity_m_per_s2;
    // Ball by ball (the reference of the kernel; rigidly rotated balls are placed below).
    auto update = [&](std::size_t i) {
        if (b.rotation_slot(i) >= 0) return;
        const Vec3 f = b.force[i] + b.applied_force[i] + g * b.mass[i];
        const Vec3 m = b.moment[i] + b.applied_moment[i];
        const std::uint8_t fixed = b.fixed[i];
        for (int c = 0; c < 3; ++c) {
            if (!(fixed & (kFixVelocityX << c)))
                b.velocity[i][c] += damped(f[c], b.velocity[i][c], alpha) / b.mass[i] * dt;
            if (!(fixed & (kFixSpinX << c)))
                b.spin[i][c] += damped(m[c], b.spin[i][c], alpha) / b.inertia[i] * dt;
        }
        b.position[i] += b.velocity[i] * dt;
    };
    // Groups without rigidly rotated balls through the integration kernel (the reference's bits), the
    // others one by one.
    const std::size_t groups = settings_.reference_contact_kernel ? 0 : n / kBallLanes;
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
    for (std::size_t q = 0; q < groups; ++q) {
        const std::size_t first = q * kBallLanes;
        bool free = true;
        for (std::size_t i = first; i < first + kBallLanes; ++i) free &= b.rotation_slot(i) < 0;
        if (free) {
            integrate_balls(b, first, dt, alpha, g);
        } else {
            for (std::size_t i = first; i < first + kBallLanes; ++i) update(i);
        }
    }
    for (std::size_t i = groups * kBallLanes; i < n; ++i) update(i);
    // Exact rigid rotations: the pose from the start pose, v = Ω × (x − p) and spin Ω at that pose, so
    // that the next step's contact kinematics see no relative motion between balls turning together.
    const double t_new = time_ + dt;
    for (std::size_t r = 0; r < b.rotated.size(); ++r) {
        const std::uint32_t i = b.rotated[r];
        const RigidRotation& rot = b.rotations[r];
        const Vec3 omega = rot.axis * rot.rate_rad_per_s;
        const Vec3 arm = rotate_by_vector(rot.start_position_m - rot.point_m, omega * (t_new - rot.start_time_s));
        b.position[i] = rot.point_m + arm;
        b.velocity[i] = cross(omega, arm);
        b.spin[i] = omega;
    }
    times_.integrate += seconds_since(t0);
}

void Simulation::move_walls(double dt) {
    for (Wall& w : walls_) w.point_m += w.velocity_m_per_s * dt;
}

double Simulation::kinetic_energy_j() const {
    const BallStore& b = balls_;
    return deterministic_sum(b.size(), [&](std::size_t i) {
        return 0.5 * b.mass[i] * norm2(b.velocity[i]) + 0.5 * b.inertia[i] * norm2(b.spin[i]);
    });
}

double Simulation::elastic_energy_j() const {
    // ½F_n²/k_n + ½|F_s|²·κ/k_n of each touching contact, k_n from the radii as in the step.
    const LinearParams& p = settings_.linear;
    // Over the table the parked pairs would have joined (their terms are zeros), so that the sum's blocks,
    // and its bits, do not depend on when they join.
    const BallContacts settled = parked_pairs_.empty() ? BallContacts{} : settled_contacts();
    const BallContacts& c = parked_pairs_.empty() ? contacts_ : settled;
    const auto contact_energy = [&](std::size_t k) {
        if (!c.touching[k]) return 0.0;
        const double ri = balls_.radius[c.ball1[k]], rj = balls_.radius[c.ball2[k]];
        const double kn = linear_normal_stiffness(p, std::min(ri, rj), ri + rj);
        const double fn = c.normal_force[k];
        return 0.5 * fn * fn / kn + 0.5 * norm2(c.shear_force[k]) * p.stiffness_ratio / kn;
    };
    const double energy = deterministic_sum(c.size(), contact_energy) +
                          deterministic_sum(wall_contacts_.size(), [&](std::size_t k) { return wall_contacts_.energy[k]; }) +
                          joint_energy_j();
    return bonds_.size() == 0 ? energy : energy + parallel_bond_energy_j();
}

std::size_t Simulation::touching_contacts() const {
    std::size_t n = 0;
    for (std::uint8_t t : contacts_.touching) n += t;
    for (std::uint8_t t : wall_contacts_.touching) n += t;
    return n;
}

double Simulation::max_overlap_m() const {
    double best = 0.0;
    const std::size_t m = contacts_.size();
#pragma omp parallel for schedule(static) reduction(max : best) if (m >= kParallelMin)
    for (std::size_t k = 0; k < m; ++k) {
        const std::uint32_t i = contacts_.ball1[k], j = contacts_.ball2[k];
        best = std::max(best, balls_.radius[i] + balls_.radius[j] - norm(balls_.position[j] - balls_.position[i]));
    }
    return best;
}

}  // namespace crushlab

namespace crushlab {
namespace {
template <class V>
std::size_t bytes(const V& v) { return v.capacity() * sizeof(typename V::value_type); }
}  // namespace

std::size_t Simulation::memory_bytes() const {
    const BallStore& b = balls_;
    std::size_t total = bytes(b.id) + bytes(b.position) + bytes(b.velocity) + bytes(b.spin) + bytes(b.force) +
                        bytes(b.moment) + bytes(b.applied_force) + bytes(b.applied_moment) +
                        bytes(b.start_position) + bytes(b.radius) + bytes(b.mass) + bytes(b.inertia) +
                        bytes(b.density) + bytes(b.fixed) + bytes(b.by_id()) + b.size() * 3 * sizeof(void*);
    const BallContacts& c = contacts_;
    total += bytes(c.ball1) + bytes(c.ball2) + bytes(c.shear_force) + bytes(c.normal) + bytes(c.force) +
             bytes(c.moment1) + bytes(c.moment2) + bytes(c.normal_force) + bytes(c.touching);
    const WallContacts& w = wall_contacts_;
    total += bytes(w.ball) + bytes(w.wall) + bytes(w.shear_force) + bytes(w.normal) + bytes(w.reference_overlap) +
             bytes(w.force) + bytes(w.moment) + bytes(w.energy) + bytes(w.touching);
    total += bytes(adjacency_.offsets) + bytes(adjacency_.entries) + bytes(wall_adjacency_.offsets) +
             bytes(wall_adjacency_.entries) + bytes(reference_positions_) + bytes(ball_records_);
    total += joints_.memory_bytes() + bytes(joint_adjacency_.offsets) + bytes(joint_adjacency_.entries) +
             bytes(joint_adjacency_.firsts) + bytes(joint_delete_) + bytes(parked_pairs_);
    total += bytes(bonds_.ball1) + bytes(bonds_.ball2) + bytes(bonds_.bond) + bytes(bonds_.force) +
             bytes(bonds_.moment2) + bytes(bond_adjacency_.offsets) + bytes(bond_adjacency_.entries) +
             bytes(bond_adjacency_.firsts);
    return total;
}

}  // namespace crushlab
