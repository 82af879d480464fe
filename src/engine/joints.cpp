// The flat-joint part of Simulation: installation, the per-step joint forces, crack events, deletion.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>

#include <omp.h>

#include "core/parallel.hpp"
#include "core/rng.hpp"
#include "engine/simulation.hpp"
#include "search/neighbour_search.hpp"

namespace crushlab {
namespace {
// How many joints ahead the step fetches a partner ball's record (measured: 48 gives the joint stage about
// 10 % on an AVX2 EPYC at 30,000 balls, against 16 and 96; docs/performance.md).
constexpr std::size_t kPrefetchJoints = 48;
}  // namespace

std::size_t Simulation::install_flat_joints(const FlatJointParams& p) {
    joint_params_ = p;
    joints_ = JointTable{};
    joints_.elements_per_joint = p.rings * p.sectors;
    joints_.unit_elements = flat_joint_elements(1.0, p.rings, p.sectors);
    joint_counts_ = JointCounts{};

    // Every pair with gap g_c ≤ g_i, overlapping ones included, in (id1, id2) order.
    const double g_i = p.installation_gap_m;
    std::vector<BallPair> pairs;
    for (const BallPair& pair : find_ball_pairs(balls_, g_i + 1e-12 * (1.0 + g_i))) {
        const double gap = norm(balls_.position[pair.second] - balls_.position[pair.first]) -
                           balls_.radius[pair.first] - balls_.radius[pair.second];
        if (gap <= g_i) pairs.push_back(pair);
    }
    // Types by a seeded shuffle of the exact counts; then the per-joint draws, in joint order.
    Rng rng(p.seed);
    const std::size_t n = pairs.size();
    const auto bonded = static_cast<std::size_t>(std::llround(p.bonded_fraction * static_cast<double>(n)));
    const auto gapped = std::min(n - bonded, static_cast<std::size_t>(std::llround(p.gapped_fraction * static_cast<double>(n))));
    std::vector<JointType> types(n, JointType::Slit);
    std::fill(types.begin(), types.begin() + static_cast<std::ptrdiff_t>(bonded), JointType::Bonded);
    std::fill(types.begin() + static_cast<std::ptrdiff_t>(bonded), types.begin() + static_cast<std::ptrdiff_t>(bonded + gapped),
              JointType::Gapped);
    for (std::size_t k = n; k > 1; --k) std::swap(types[k - 1], types[rng.below(k)]);  // Fisher–Yates
    const double tan_phi = std::tan(p.bond_friction_angle_deg * std::numbers::pi / 180.0);
    joints_.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
        const auto [i, j] = pairs[k];
        const double ri = balls_.radius[i], rj = balls_.radius[j];
        const double sigma_c = rng.normal_non_negative(p.bond_tensile_strength_pa, p.bond_tensile_strength_std_pa);
        const double cohesion = rng.normal_non_negative(p.bond_cohesion_pa, p.bond_cohesion_std_pa);
        const double g0 = types[k] == JointType::Gapped ? rng.normal_non_negative(p.gap_mean_m, p.gap_std_m) : 0.0;
        const Vec3 normal = normalized(balls_.position[j] - balls_.position[i]);
        joints_.add(i, j, types[k], p.radius_multiplier * std::min(ri, rj), p.effective_modulus_pa / (ri + rj), g0,
                    normal, sigma_c, cohesion, tan_phi);
    }
    joint_counts_.installed = n;
    joint_counts_.bonded = bonded;
    joint_counts_.gapped = gapped;
    joint_counts_.slit = n - bonded - gapped;
    joint_counts_.bonded_elements = bonded * static_cast<std::size_t>(joints_.elements_per_joint);
    joint_delete_.assign(n, 0);
    joint_adjacency_.build(joints_.ball1, joints_.ball2, balls_.size(), joints_.active.data());
    neighbours_valid_ = false;
    if (settings_.fixed_time_step_s <= 0.0) dt_ = 0.0;
    return n;
}

void Simulation::adopt_flat_joints(JointTable joints, const FlatJointParams& p) {
    joint_params_ = p;
    joints_ = std::move(joints);
    joint_counts_ = JointCounts{};
    const std::size_t n = joints_.size();
    joint_counts_.installed = n;
    for (std::size_t k = 0; k < n; ++k) {
        if (joints_.type[k] == JointType::Bonded) ++joint_counts_.bonded;
        else if (joints_.type[k] == JointType::Gapped) ++joint_counts_.gapped;
        else ++joint_counts_.slit;
        if (!joints_.active[k]) ++joint_counts_.deleted;
        joint_counts_.bonded_elements += joints_.bonded_elements[k];
    }
    joint_delete_.assign(n, 0);
    joint_adjacency_.build(joints_.ball1, joints_.ball2, balls_.size(), joints_.active.data());
    neighbours_valid_ = false;
    if (settings_.fixed_time_step_s <= 0.0) dt_ = 0.0;
}

std::vector<BallPair> Simulation::drop_joined_pairs(std::vector<BallPair> pairs) const {
    // Both lists are sorted by the ordered id pair: one merge finds the pairs an active joint holds.
    const auto& ids = balls_.id;
    std::size_t j = 0, kept = 0;
    for (const BallPair& pair : pairs) {
        const auto key = std::make_pair(ids[pair.first], ids[pair.second]);
        while (j < joints_.size() && std::make_pair(ids[joints_.ball1[j]], ids[joints_.ball2[j]]) < key) ++j;
        const bool joined = j < joints_.size() && joints_.active[j] &&
                            std::make_pair(ids[joints_.ball1[j]], ids[joints_.ball2[j]]) == key;
        if (!joined) pairs[kept++] = pair;
    }
    pairs.resize(kept);
    return pairs;
}

void Simulation::compute_joint_forces(double dt) {
    step_cracks_.clear();
    const std::size_t m = joints_.size();
    if (m == 0) return;
    const auto t0 = std::chrono::steady_clock::now();
    const BallStore& b = balls_;
    const int threads = thread_count();
    thread_cracks_.resize(static_cast<std::size_t>(threads));
    for (auto& v : thread_cracks_) v.clear();
    thread_slip_terms_.resize(static_cast<std::size_t>(threads));
    double slip = 0.0;
    std::vector<double>& slip_parts = joint_slip_parts_;
    slip_parts.assign((m + kReductionBlock - 1) / kReductionBlock, 0.0);
    std::vector<std::uint64_t>& intact_parts = joint_intact_parts_;
    intact_parts.assign(slip_parts.size(), 0);
    std::vector<std::uint64_t>& unbonded_parts = joint_unbonded_parts_;
    unbonded_parts.assign(slip_parts.size(), 0);
    const JointBallView view{b.position.data(), b.velocity.data(), b.spin.data(), b.radius.data(), ball_records_.data()};
    const int elements = joints_.elements_per_joint;
    const bool intact_kernel = !settings_.reference_joint_kernel && elements <= kIntactMaxElements;
#pragma omp parallel num_threads(threads) if (m >= kParallelMin)
    {
        std::vector<CrackEvent>& events = thread_cracks_[static_cast<std::size_t>(omp_get_thread_num())];
        std::vector<std::pair<std::uint32_t, double>>& slip_terms = thread_slip_terms_[static_cast<std::size_t>(omp_get_thread_num())];
        // A joint's slip energy for its block's sum; zeros are left out (they change no sum that starts at +0).
        auto add_slip = [&](std::size_t k, double s) {
            if (s != 0.0) slip_terms.emplace_back(static_cast<std::uint32_t>(k), s);
        };
        // The reference path of one joint: kinematics, flat_joint_step, moments about the ball centres.
        // The two balls come from their packed records (the values of the ball arrays, copied this step):
        // one or two cache lines a ball instead of four arrays.
        auto reference_step = [&](std::size_t k) {
            const std::uint32_t i = joints_.ball1[k], j = joints_.ball2[k];
            const double* ri = ball_records_.data() + kBallRecord * static_cast<std::size_t>(i);
            const double* rj = ball_records_.data() + kBallRecord * static_cast<std::size_t>(j);
            const Vec3 p_i{ri[0], ri[1], ri[2]}, v_i{ri[4], ri[5], ri[6]}, w_i{ri[7], ri[8], ri[9]};
            const Vec3 p_j{rj[0], rj[1], rj[2]}, v_j{rj[4], rj[5], rj[6]}, w_j{rj[7], rj[8], rj[9]};
            const Vec3 d = p_j - p_i;
            const double dist = norm(d);
            const Vec3 n = dist > 0.0 ? d * (1.0 / dist) : joints_.normal[k];
            const double gap = dist - ri[3] - rj[3];
            const Vec3 xc = p_i + n * (ri[3] + 0.5 * gap);
            const Vec3 vrel = (v_j + cross(w_j, xc - p_j)) - (v_i + cross(w_i, xc - p_i));
            const Vec3 step_disp = vrel * dt;
            const double dn = dot(step_disp, n);
            const Vec3 rotation = (w_j - w_i) * dt;
            const double twist = dot(rotation, n);
            const JointKinematics kin{n, xc, step_disp - n * dn, dn, rotation - n * twist, twist, (w_i + w_j) * (0.5 * dt)};
            const std::size_t before = events.size();
            const JointStepResult r = flat_joint_step(joints_, k, kin, joint_params_, events);
            for (std::size_t e = before; e < events.size(); ++e) {
                events[e].ball1 = b.id[i];
                events[e].ball2 = b.id[j];
            }
            joint_delete_[k] = r.delete_joint;
            const Vec3& f = joints_.force[k];
            joints_.moment2[k] = joints_.moment2[k] + cross(xc - p_j, f);
            return r.slip_work_j;
        };
        // Blocks are handed out as threads come free: a block of broken joints (the reference path, several
        // times an intact joint's cost) sits where the specimen cracks, so equal shares would leave one
        // thread waiting. Each block writes only its own slots and the events are sorted below: the
        // schedule changes no bits.
#pragma omp for schedule(dynamic, 1)
        for (std::size_t block = 0; block < slip_parts.size(); ++block) {
            slip_terms.clear();
            const std::size_t end = std::min(m, (block + 1) * kReductionBlock);
            // Joints go through the SIMD kernel kJointLanes at a time, in two queues: intact joints (the
            // kernel's instance without unbonded elements) and the others it takes. The joints it hands back
            // and the rest take the reference path. Each joint's result is its own, and the slip energies are
            // summed in joint order, so the grouping (fixed by the block, not by the thread count) changes
            // no bits.
            // A queue's count is of another type than its lanes, so that a lane's store cannot be taken to
            // change it, and the block's kernel counts are summed into its parts once: counts kept in
            // memory and updated joint by joint made a chain of stores and reloads.
            struct Queue {
                std::uint32_t lanes[kJointLanes];
                std::size_t queued = 0;
            } intact, unbonded;
            std::uint8_t remove[kJointLanes];
            double lane_slip[kJointLanes];
            std::uint64_t kernel_steps = 0, unbonded_steps = 0;
            auto flush = [&](Queue& q, bool with_unbonded) {
                const int count = static_cast<int>(q.queued);
                const std::uint32_t back = flat_joint_intact_steps(joints_, q.lanes, count, view, dt, joint_params_,
                                                                   with_unbonded, remove, lane_slip);
                int taken = 0;
                for (int l = 0; l < count; ++l) {
                    const std::uint32_t k = q.lanes[l];
                    if (back & (1u << l)) {
                        add_slip(k, reference_step(k));
                        continue;
                    }
                    joint_delete_[k] = remove[l];
                    ++taken;
                    if (with_unbonded) add_slip(k, lane_slip[l]);
                }
                kernel_steps += static_cast<std::uint64_t>(taken);
                if (with_unbonded) unbonded_steps += static_cast<std::uint64_t>(taken);
                q.queued = 0;
            };
            const double* records = ball_records_.data();
            // The partner ball of a joint a few groups ahead, fetched early: ball2 is the one that jumps.
            auto prefetch_partner = [&](std::size_t k) {
                if (k + kPrefetchJoints < m) {
                    const double* ahead = records + kBallRecord * static_cast<std::size_t>(joints_.ball2[k + kPrefetchJoints]);
                    __builtin_prefetch(ahead);
                    __builtin_prefetch(ahead + kBallRecord - 1);
                }
            };
            const std::uint8_t* active = joints_.active.data();
            const std::uint16_t* bonded = joints_.bonded_elements.data();
            for (std::size_t k = block * kReductionBlock; k < end; ++k) {
                // A whole group of active, wholly bonded joints with the intact queue empty (the common case):
                // into the kernel as it is, without queueing joint by joint. The queue would have held the
                // same joints, and nothing else runs between them: the same bits.
                if (intact_kernel && intact.queued == 0 && k + kJointLanes <= end) {
                    bool whole = true;
                    for (int l = 0; l < kJointLanes; ++l)
                        whole &= (active[k + static_cast<std::size_t>(l)] != 0) & (bonded[k + static_cast<std::size_t>(l)] == elements);
                    if (whole) {
                        for (int l = 0; l < kJointLanes; ++l) {
                            prefetch_partner(k + static_cast<std::size_t>(l));
                            intact.lanes[l] = static_cast<std::uint32_t>(k) + static_cast<std::uint32_t>(l);
                        }
                        intact.queued = kJointLanes;
                        flush(intact, false);
                        k += kJointLanes - 1;
                        continue;
                    }
                }
                prefetch_partner(k);
                if (!active[k]) continue;
                if (intact_kernel) {
                    const bool whole = bonded[k] == elements;
                    // A branch for each queue rather than a reference to either: each count then stays
                    // in a register.
                    if (whole) {
                        intact.lanes[intact.queued++] = static_cast<std::uint32_t>(k);
                        if (intact.queued == static_cast<std::size_t>(kJointLanes)) flush(intact, false);
                    } else {
                        unbonded.lanes[unbonded.queued++] = static_cast<std::uint32_t>(k);
                        if (unbonded.queued == static_cast<std::size_t>(kJointLanes)) flush(unbonded, true);
                    }
                    continue;
                }
                add_slip(k, reference_step(k));
            }
            if (intact.queued > 0) flush(intact, false);
            if (unbonded.queued > 0) flush(unbonded, true);
            intact_parts[block] = kernel_steps;
            unbonded_parts[block] = unbonded_steps;
            std::sort(slip_terms.begin(), slip_terms.end());
            double block_slip = 0.0;
            for (const auto& term : slip_terms) block_slip += term.second;
            slip_parts[block] = block_slip;
        }
    }
    for (double s_part : slip_parts) slip += s_part;
    for (std::uint64_t n_part : intact_parts) intact_joint_steps_ += n_part;
    for (std::uint64_t n_part : unbonded_parts) unbonded_kernel_joint_steps_ += n_part;
    joint_counts_.slip_work_j += slip;
    const auto t1 = std::chrono::steady_clock::now();
    times_.joints += std::chrono::duration<double>(t1 - t0).count();
    // Merge the events in (joint, element) order: the same log for any thread count.
    for (const auto& v : thread_cracks_) step_cracks_.insert(step_cracks_.end(), v.begin(), v.end());
    std::sort(step_cracks_.begin(), step_cracks_.end(), [](const CrackEvent& x, const CrackEvent& y) {
        return x.joint < y.joint || (x.joint == y.joint && x.element < y.element);
    });
    for (CrackEvent& ev : step_cracks_) {
        ev.step = step_;
        ev.time_s = time_;
        (ev.mode == CrackMode::Tension ? joint_counts_.cracks_tension : joint_counts_.cracks_shear)++;
        --joint_counts_.bonded_elements;
        joint_counts_.breakage_energy_j += ev.energy_j;
    }
    // Deletions (serial, in joint order): the pair falls back to the linear model from the next step. It
    // is parked out of the contact table until it could touch (parked_pairs_; the neighbour list stays as
    // it is; its linear stiffness enters the time step once the pair touches, as any contact's does).
    std::vector<BallPair> freed;
    const std::uint8_t* flags = joint_delete_.data();  // 0 or 1: the next 1 found by memchr (most steps none)
    for (std::size_t k = 0; k < m; ++k) {
        const void* next = std::memchr(flags + k, 1, m - k);
        if (next == nullptr) break;
        k = static_cast<std::size_t>(static_cast<const std::uint8_t*>(next) - flags);
        joint_delete_[k] = 0;  // so that a deleted joint is not found again
        if (!joints_.active[k]) continue;
        if (joint_params_.deletion_rule == DeletionRule::Pfc) {
            // PFC deletes a contact only once its balls are beyond the detection proximity (0 after bonding).
            const std::uint32_t i = joints_.ball1[k], j = joints_.ball2[k];
            if (norm(balls_.position[j] - balls_.position[i]) <= balls_.radius[i] + balls_.radius[j]) continue;
        }
        joints_.active[k] = 0;
        joints_.force[k] = {};
        joints_.moment2[k] = {};
        joint_counts_.bonded_elements -= joints_.bonded_elements[k];
        ++joint_counts_.deleted;
        freed.emplace_back(joints_.ball1[k], joints_.ball2[k]);
    }
    if (!freed.empty() && neighbours_valid_ && settings_.reference_freed_pairs) {
        const std::vector<std::uint32_t> added = contacts_.insert(freed, balls_.id);
        adjacency_.insert(contacts_, added, balls_.size());
    } else if (!freed.empty() && neighbours_valid_) {
        // Parked until they could touch (parked_pairs_): both lists are in (id1, id2) order.
        const auto& ids = balls_.id;
        std::vector<BallPair> merged(parked_pairs_.size() + freed.size());
        std::merge(parked_pairs_.begin(), parked_pairs_.end(), freed.begin(), freed.end(), merged.begin(),
                   [&](const BallPair& x, const BallPair& y) {
                       return std::make_pair(ids[x.first], ids[x.second]) < std::make_pair(ids[y.first], ids[y.second]);
                   });
        parked_pairs_ = std::move(merged);
    }
    times_.joint_events += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
}

double Simulation::joint_energy_j() const {
    const JointTable& t = joints_;
    if (t.size() == 0) return 0.0;
    return deterministic_sum(t.size(), [&](std::size_t k) {
        if (!t.active[k]) return 0.0;
        const double radius = t.radius_m[k];
        const double kn = t.normal_stiffness[k];
        const double ks = kn / joint_params_.stiffness_ratio;
        const double a = -t.bend_rad[k].y * radius, c = t.bend_rad[k].x * radius;  // as in flat_joint_step
        double energy = 0.0;
        for (int e = 0; e < t.elements_per_joint; ++e) {
            const std::size_t slot = t.element(k, e);
            const FlatJointElement& u = t.unit_elements[static_cast<std::size_t>(e)];
            const double area = u.area_m2 * radius * radius;
            energy += 0.5 * norm2(t.element_shear_n[slot]) / (ks * area);
            const bool bonded = t.element_state[slot] == ElementState::Bonded;
            const ClosedGapIntegral part = bonded ? ClosedGapIntegral{} : closed_gap_integral(t.surface_gap_m[k], a, c, u);
            const double closed = bonded ? u.area_m2 : part.closed_area_m2;
            if (closed >= u.area_m2 * (1.0 - 1e-14)) {  // bonded, or unbonded and fully closed: exact
                energy += 0.5 * kn * radius * radius * flat_joint_gap_squared_integral(t.surface_gap_m[k], a, c, u);
            } else if (closed > 0.0) {
                const double nf = kn * part.gap_area_m3 * (radius * radius);  // element_normal_force
                energy += 0.5 * nf * nf / (kn * closed * radius * radius);
            }
        }
        return energy;
    });
}

}  // namespace crushlab
