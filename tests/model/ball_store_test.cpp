#include "model/ball_store.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

namespace crushlab {
namespace {

BallSpec ball(std::uint64_t id, double r) {
    BallSpec b;
    b.id = id;
    b.radius_m = r;
    b.density_kg_per_m3 = 2000.0;
    return b;
}

TEST(BallStore, MassAndInertiaOfASolidSphere) {
    BallStore s;
    s.add(ball(5, 0.01));
    const double m = 2000.0 * 4.0 / 3.0 * std::numbers::pi * 1e-6;
    EXPECT_DOUBLE_EQ(s.mass[0], m);
    EXPECT_DOUBLE_EQ(s.inertia[0], 0.4 * m * 1e-4);
    s.set_radius(0, 0.02);
    EXPECT_DOUBLE_EQ(s.mass[0], 8.0 * m);
}

TEST(BallStore, StableIdsIndependentOfInsertionOrder) {
    BallStore s;
    s.add(ball(30, 1));
    s.add(ball(10, 1));
    s.add(ball(20, 1));
    EXPECT_EQ(*s.index_of(10), 1u);
    EXPECT_FALSE(s.index_of(11).has_value());
    const std::vector<std::uint32_t> expected{1, 2, 0};
    EXPECT_EQ(s.by_id(), expected);
}

TEST(BallStore, RejectsDuplicateIdsAndNonPositiveRadius) {
    BallStore s;
    s.add(ball(1, 1));
    EXPECT_THROW(s.add(ball(1, 1)), std::invalid_argument);
    EXPECT_THROW(s.add(ball(2, 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace crushlab
