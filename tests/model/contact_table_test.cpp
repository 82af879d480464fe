// BallContacts::insert against the table it must give: the union of the pairs in (id1, id2) order, every
// present entry with its state and results, the new ones empty; Adjacency::insert against a rebuild.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/rng.hpp"
#include "model/contact_table.hpp"

namespace crushlab {
namespace {

TEST(BallContacts, InsertMergesInIdOrderAndKeepsEveryEntrysState) {
    // Ball indices 0..3 with ids in another order: 0 → 40, 1 → 10, 2 → 30, 3 → 20.
    const std::vector<std::uint64_t> ids = {40, 10, 30, 20};
    BallContacts c;
    c.rebuild({{1, 3}, {1, 0}, {2, 0}}, ids);  // (10,20), (10,40), (30,40)
    for (std::size_t k = 0; k < c.size(); ++k) {
        const double v = 1.0 + static_cast<double>(k);
        c.shear_force[k] = {v, 0, 0};
        c.normal[k] = {0, v, 0};
        c.force[k] = {0, 0, v};
        c.moment1[k] = {v, v, 0};
        c.moment2[k] = {0, v, v};
        c.normal_force[k] = 10 * v;
        c.touching[k] = 1;
    }
    // (10,30) and (20,40) are new; (10,40) is already there.
    c.insert({{1, 2}, {1, 0}, {3, 0}}, ids);
    ASSERT_EQ(c.size(), 5u);
    const std::vector<std::pair<std::uint32_t, std::uint32_t>> order = {{1, 3}, {1, 2}, {1, 0}, {3, 0}, {2, 0}};
    // The old entries' values, by position in the merged table (0: new).
    const std::vector<double> was = {1, 0, 2, 0, 3};
    for (std::size_t k = 0; k < order.size(); ++k) {
        SCOPED_TRACE(k);
        EXPECT_EQ(c.ball1[k], order[k].first);
        EXPECT_EQ(c.ball2[k], order[k].second);
        const double v = was[k];
        EXPECT_EQ(c.shear_force[k], (Vec3{v, 0, 0}));
        EXPECT_EQ(c.normal[k], (Vec3{0, v, 0}));
        EXPECT_EQ(c.force[k], (Vec3{0, 0, v}));
        EXPECT_EQ(c.moment1[k], (Vec3{v, v, 0}));
        EXPECT_EQ(c.moment2[k], (Vec3{0, v, v}));
        EXPECT_EQ(c.normal_force[k], 10 * v);
        EXPECT_EQ(c.touching[k], v > 0 ? 1 : 0);
    }
    // A rebuild with the same pairs carries the same state (the table is the one a search would give).
    BallContacts rebuilt;
    rebuilt.rebuild({{1, 3}, {1, 0}, {2, 0}}, ids);
    rebuilt.rebuild({{1, 3}, {1, 2}, {1, 0}, {3, 0}, {2, 0}}, ids);
    EXPECT_EQ(rebuilt.ball1, c.ball1);
    EXPECT_EQ(rebuilt.ball2, c.ball2);
}

// Ids first, first + step, ... dealt to the balls in a random order (Fisher–Yates).
std::vector<std::uint64_t> shuffled_ids(Rng& rng, std::size_t balls, std::uint64_t first, std::uint64_t step) {
    std::vector<std::uint64_t> ids(balls);
    for (std::size_t i = 0; i < balls; ++i) ids[i] = first + step * i;
    for (std::size_t i = balls; i-- > 1;) std::swap(ids[i], ids[static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(i + 1))) % (i + 1)]);
    return ids;
}

TEST(Adjacency, InsertGivesTheAdjacencyABuildWouldGive) {
    Rng rng(11);
    for (int trial = 0; trial < 200; ++trial) {
        SCOPED_TRACE(trial);
        // Balls with shuffled ids, random pairs, and random pairs to add (some already present, some at the
        // ends of the table, some on balls with no contact yet).
        const std::size_t balls = 2 + static_cast<std::size_t>(rng.uniform(0, 60));
        const std::vector<std::uint64_t> ids = shuffled_ids(rng, balls, 1000, 7);
        auto random_pairs = [&](int count) {
            std::set<std::pair<std::uint64_t, std::uint64_t>> keys;
            for (int k = 0; k < count; ++k) {
                const auto a = static_cast<std::uint32_t>(rng.uniform(0.0, static_cast<double>(balls))) % balls;
                const auto b = static_cast<std::uint32_t>(rng.uniform(0.0, static_cast<double>(balls))) % balls;
                if (a != b) keys.insert({std::min(ids[a], ids[b]), std::max(ids[a], ids[b])});
            }
            std::vector<BallPair> out;
            for (const auto& [x, y] : keys) {
                const auto i = static_cast<std::uint32_t>(std::find(ids.begin(), ids.end(), x) - ids.begin());
                const auto j = static_cast<std::uint32_t>(std::find(ids.begin(), ids.end(), y) - ids.begin());
                out.emplace_back(i, j);
            }
            return out;
        };
        const std::vector<BallPair> present = random_pairs(static_cast<int>(rng.uniform(0, 200)));
        const std::vector<BallPair> added = random_pairs(static_cast<int>(rng.uniform(1, 12)));
        BallContacts c;
        c.rebuild(present, ids);
        Adjacency adjacency;
        adjacency.build(c, balls);
        const std::vector<std::uint32_t> at = c.insert(added, ids);
        adjacency.insert(c, at, balls);
        // The positions returned hold the added pairs that were new.
        for (std::uint32_t q : at)
            EXPECT_EQ(std::count(present.begin(), present.end(), BallPair{c.ball1[q], c.ball2[q]}), 0);
        EXPECT_EQ(c.size(), present.size() + at.size());
        Adjacency rebuilt;
        rebuilt.build(c, balls);
        EXPECT_EQ(adjacency.offsets, rebuilt.offsets);
        EXPECT_EQ(adjacency.entries, rebuilt.entries);
    }
}

TEST(Adjacency, FirstsSplitEachBallsEntriesIntoItsSecondAndFirstSides) {
    Rng rng(5);
    for (int trial = 0; trial < 200; ++trial) {
        SCOPED_TRACE(trial);
        // Ball indices with shuffled ids; random pairs in (id1, id2) order as two index arrays (as the joint
        // table holds them), some of them left out.
        const std::size_t balls = 2 + static_cast<std::size_t>(rng.uniform(0, 40));
        const std::vector<std::uint64_t> ids = shuffled_ids(rng, balls, 500, 3);
        std::set<std::pair<std::uint64_t, std::uint64_t>> keys;
        const int count = static_cast<int>(rng.uniform(0, 150));
        for (int k = 0; k < count; ++k) {
            const auto a = static_cast<std::uint32_t>(rng.uniform(0.0, static_cast<double>(balls))) % balls;
            const auto b = static_cast<std::uint32_t>(rng.uniform(0.0, static_cast<double>(balls))) % balls;
            if (a != b) keys.insert({std::min(ids[a], ids[b]), std::max(ids[a], ids[b])});
        }
        std::vector<std::uint32_t> first, second;
        std::vector<std::uint8_t> keep;
        for (const auto& [x, y] : keys) {
            first.push_back(static_cast<std::uint32_t>(std::find(ids.begin(), ids.end(), x) - ids.begin()));
            second.push_back(static_cast<std::uint32_t>(std::find(ids.begin(), ids.end(), y) - ids.begin()));
            keep.push_back(rng.uniform(0.0, 1.0) < 0.8 ? 1 : 0);
        }
        Adjacency a;
        a.build(first, second, balls, keep.data());
        ASSERT_EQ(a.firsts.size(), balls);
        for (std::size_t i = 0; i < balls; ++i) {
            // Counted from the pairs themselves: the kept ones with this ball second.
            std::uint32_t as_second = 0, as_first = 0;
            for (std::size_t k = 0; k < first.size(); ++k) {
                as_second += keep[k] && second[k] == i;
                as_first += keep[k] && first[k] == i;
            }
            EXPECT_EQ(a.firsts[i], a.offsets[i] + as_second);
            EXPECT_EQ(a.offsets[i + 1], a.firsts[i] + as_first);
            for (std::uint32_t e = a.offsets[i]; e < a.offsets[i + 1]; ++e) {
                const std::uint32_t k = a.entries[e] >> 1;
                EXPECT_EQ(e < a.firsts[i] ? second[k] : first[k], i);
            }
        }
    }
}

}  // namespace
}  // namespace crushlab
