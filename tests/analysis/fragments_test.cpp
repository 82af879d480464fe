// Fragments on hand-built joint graphs: two clusters, a bridge, isolated balls.
#include <gtest/gtest.h>

#include <numbers>

#include "analysis/fragments.hpp"

namespace crushlab {
namespace {

/// Seven unit-density balls on the x axis; ball i has radius r_i (masses 4/3·π·r³).
BallStore seven_balls() {
    BallStore b;
    const double radii[7] = {1.0, 1.0, 1.0, 2.0, 2.0, 0.5, 0.5};
    for (int i = 0; i < 7; ++i) {
        BallSpec s;
        s.id = static_cast<std::uint64_t>(10 + i);
        s.position_m = {10.0 * i, 0, 0};
        s.radius_m = radii[i];
        s.density_kg_per_m3 = 1.0;
        b.add(s);
    }
    return b;
}

/// Joints 0–1, 1–2 (cluster A), 3–4 (cluster B), the bridge 2–3 and 0–6, all bonded at first (3 elements
/// each, as the paper's layout).
BondedPairs joints() {
    BondedPairs t;
    t.elements = 3;
    for (auto [i, j] : {std::pair{0u, 1u}, {1u, 2u}, {3u, 4u}, {2u, 3u}, {0u, 6u}}) {
        t.ball1.push_back(i);
        t.ball2.push_back(j);
        t.active.push_back(1);
        t.bonded_elements.push_back(3);
    }
    return t;
}

TEST(Fragments, TwoClustersABrokenBridgeAndIsolatedBalls) {
    const BallStore b = seven_balls();
    BondedPairs t = joints();
    t.bonded_elements[3] = 0;  // the bridge has no bonded element left
    t.active[4] = 0;           // 0–6 was deleted (its bonded elements no longer count)
    const FragmentAnalysis f = find_fragments(b, t);
    // B = {3, 4}: 2·(4/3·π·8); A = {0, 1, 2}: 3·(4/3·π); then {5} and {6}, equal, in index order.
    ASSERT_EQ(f.fragments.size(), 4u);
    const double unit = 4.0 / 3.0 * std::numbers::pi;
    EXPECT_EQ(f.fragments[0].balls, 2u);
    EXPECT_NEAR(f.fragments[0].mass_kg, 16 * unit, 1e-12);
    EXPECT_EQ(f.fragments[1].balls, 3u);
    EXPECT_NEAR(f.fragments[1].mass_kg, 3 * unit, 1e-12);
    EXPECT_EQ(f.fragments[2].first_ball, 5u);
    EXPECT_EQ(f.fragments[3].first_ball, 6u);
    EXPECT_EQ(f.ball_fragment, (std::vector<std::int32_t>{1, 1, 1, 0, 0, 2, 3}));
    // Centre of A at x = 10 (balls at 0, 10, 20), extent from −1 to 21; B at x = 35, from 28 to 42.
    EXPECT_NEAR(f.fragments[1].centre_m.x, 10.0, 1e-12);
    EXPECT_NEAR(f.fragments[1].extent_m.x, 22.0, 1e-12);
    EXPECT_NEAR(f.fragments[0].centre_m.x, 35.0, 1e-12);
    EXPECT_NEAR(f.fragments[0].extent_m.x, 14.0, 1e-12);
    EXPECT_NEAR(f.fragments[0].extent_m.y, 4.0, 1e-12);
    const double total = (16 + 3 + 2 * 0.125) * unit;
    EXPECT_NEAR(f.total_mass_kg, total, 1e-12);
    EXPECT_NEAR(f.mass_fraction(1), 3 * unit / total, 1e-12);
    EXPECT_EQ(f.count_above(0.1), 2u);
    EXPECT_EQ(f.count_above(0.0), 4u);
}

TEST(Fragments, OneBondedElementKeepsTheBridge) {
    const BallStore b = seven_balls();
    BondedPairs t = joints();
    t.bonded_elements[3] = 1;  // two of three elements broken: still linked
    const FragmentAnalysis f = find_fragments(b, t);
    ASSERT_EQ(f.fragments.size(), 2u);  // {0, 1, 2, 3, 4, 6} and {5}
    EXPECT_EQ(f.fragments[0].balls, 6u);
    EXPECT_EQ(f.ball_fragment[5], 1);
    EXPECT_EQ(f.count_above(0.01), 1u);   // {5} holds 0.125/19.25 = 0.65 % of the mass
    EXPECT_EQ(f.count_above(0.006), 2u);
}

}  // namespace
}  // namespace crushlab
