// BallContacts::insert against the table it must give: the union of the pairs in (id1, id2) order, every
// present entry with its state and results, the new ones empty.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace crushlab
