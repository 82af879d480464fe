#pragma once
/// \file Persistent contact tables: flat arrays of contact state keyed by the ordered id pair, with the
/// per-ball adjacency used to gather forces in a canonical order.
#include <cstdint>
#include <utility>
#include <vector>

#include "core/vec3.hpp"

namespace crushlab {

/// A ball–ball candidate pair, as indices (first has the smaller id).
using BallPair = std::pair<std::uint32_t, std::uint32_t>;
/// A ball–wall candidate pair: (ball index, wall index).
using WallPair = std::pair<std::uint32_t, std::uint32_t>;

/// Ball–ball contacts (linear model), one entry per candidate pair of the neighbour list that no active flat
/// joint holds (a joint's pair enters the table at the rebuild that follows the joint's deletion).
/// Entries are sorted by (id of ball1, id of ball2) with id(ball1) < id(ball2).
struct BallContacts {
    std::vector<std::uint32_t> ball1, ball2;  ///< ball indices
    // State (survives neighbour rebuilds):
    std::vector<Vec3> shear_force;            ///< shear force on ball2 [N]
    std::vector<Vec3> normal;                 ///< last step's unit normal from ball1 to ball2
    // Per-step results:
    std::vector<Vec3> force;                  ///< force on ball2 [N] (ball1 gets −force)
    std::vector<Vec3> moment1, moment2;       ///< moments on ball1, ball2 about their centres [N·m]
    std::vector<double> normal_force;         ///< k_n·overlap [N] (the stored energy follows from it)
    std::vector<std::uint8_t> touching;       ///< 1 when in contact this step

    std::size_t size() const { return ball1.size(); }
    /// Replaces the entries by new_pairs (sorted like the table), carrying the state of every pair that
    /// was already present; new pairs start with no shear force. ids: the balls' ids.
    void rebuild(const std::vector<BallPair>& new_pairs, const std::vector<std::uint64_t>& ids);
    /// Adds the pairs `added` (sorted like the table; those already present are skipped) with no state and
    /// nothing touching, keeping every entry's state and per-step results: a pair whose flat joint was
    /// deleted joins the contacts without a neighbour search. Returns the positions of the added entries
    /// in the table (ascending), for Adjacency::insert.
    std::vector<std::uint32_t> insert(const std::vector<BallPair>& added, const std::vector<std::uint64_t>& ids);
};

/// Ball–wall contacts, sorted by (ball id, wall index).
struct WallContacts {
    std::vector<std::uint32_t> ball, wall;    ///< ball index, wall index
    std::vector<Vec3> shear_force;            ///< shear force on the ball [N]
    std::vector<Vec3> normal;                 ///< last unit normal from the wall to the ball
    std::vector<double> reference_overlap;    ///< overlap at which the force is zero [m]
    std::vector<Vec3> force;                  ///< force on the ball [N]
    std::vector<Vec3> moment;                 ///< moment on the ball about its centre [N·m]
    std::vector<double> energy;               ///< elastic energy [J]
    std::vector<std::uint8_t> touching;

    std::size_t size() const { return ball.size(); }
    void rebuild(const std::vector<WallPair>& new_pairs, const std::vector<std::uint64_t>& ids);
};

/// Compressed per-ball adjacency: for ball i, entries[offsets[i] .. offsets[i+1]) are contact indices
/// with the low bit telling the side (0: the ball is ball1, 1: ball2), sorted by partner id.
struct Adjacency {
    std::vector<std::uint32_t> offsets;
    std::vector<std::uint32_t> entries;
    /// Set by the build from two index arrays (flat joints, parallel bonds; the contact builds and insert
    /// leave it empty): for ball i, entries[offsets[i] .. firsts[i]) are those where it is the second
    /// ball, entries[firsts[i] .. offsets[i+1]) those where it is the first (the partner-id order puts
    /// them so), so that a sum over either side needs no test of the low bit.
    std::vector<std::uint32_t> firsts;
    /// Builds it from contacts sorted by the ordered id pair (the order is then the partner-id order).
    void build(const BallContacts& contacts, std::size_t ball_count);
    /// After contacts.insert returned `added`: the adjacency build(contacts) would give, in one pass over
    /// the entries instead of a rebuild.
    void insert(const BallContacts& contacts, const std::vector<std::uint32_t>& added, std::size_t ball_count);
    /// Builds it for wall contacts: entries are plain wall-contact indices in wall order.
    void build(const WallContacts& contacts, std::size_t ball_count);
    /// Builds it for pairs given as two index arrays sorted by the ordered id pair (flat joints, parallel
    /// bonds), with `firsts`; with `keep`, only the pairs k with keep[k] != 0 (the active joints).
    void build(const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
               std::size_t ball_count, const std::uint8_t* keep = nullptr);

private:
    // offsets and entries of pairs given as two index arrays (both pair builds).
    void fill_pairs(const std::vector<std::uint32_t>& first, const std::vector<std::uint32_t>& second,
                    std::size_t ball_count, const std::uint8_t* keep);
};

}  // namespace crushlab
