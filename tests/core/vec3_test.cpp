#include "core/vec3.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "core/rng.hpp"

namespace crushlab {
namespace {

TEST(Vec3, RotateByVectorQuarterTurnAboutZTakesXToY) {
    const Vec3 r = rotate_by_vector({1, 0, 0}, {0, 0, std::numbers::pi / 2});
    EXPECT_NEAR(r.x, 0.0, 1e-15);
    EXPECT_NEAR(r.y, 1.0, 1e-15);
    EXPECT_NEAR(r.z, 0.0, 1e-15);
}

TEST(Vec3, MinimalRotationTakesFromOntoToAndKeepsTheAxis) {
    Rng rng(7);
    for (int k = 0; k < 100; ++k) {
        const Vec3 from = normalized({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
        const Vec3 to = normalized({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
        const Vec3 mapped = rotate_minimal(from, from, to);
        EXPECT_NEAR(norm(mapped - to), 0.0, 1e-13);
        const Vec3 axis = normalized(cross(from, to));
        EXPECT_NEAR(norm(rotate_minimal(axis, from, to) - axis), 0.0, 1e-13);
    }
}

TEST(Vec3, FollowContactFrameKeepsMagnitudeAndTangency) {
    Rng rng(11);
    Vec3 n{0, 0, 1};
    Vec3 v{0.3, -0.2, 0.0};
    const double magnitude = norm(v);
    for (int k = 0; k < 1000; ++k) {
        const Vec3 spin{rng.uniform(-1e-2, 1e-2), rng.uniform(-1e-2, 1e-2), rng.uniform(-1e-2, 1e-2)};
        const Vec3 new_n = normalized(n + Vec3{rng.uniform(-1e-2, 1e-2), rng.uniform(-1e-2, 1e-2), rng.uniform(-1e-2, 1e-2)});
        v = follow_contact_frame(v, n, new_n, spin);
        n = new_n;
    }
    EXPECT_NEAR(norm(v), magnitude, 1e-13);
    EXPECT_NEAR(dot(v, n), 0.0, 1e-13);
}

TEST(Rng, SameSeedSameSequenceAndUniformInRange) {
    Rng a(42), b(42);
    double sum = 0.0;
    for (int k = 0; k < 100000; ++k) {
        const double x = a.uniform();
        ASSERT_EQ(x, b.uniform());
        ASSERT_GE(x, 0.0);
        ASSERT_LT(x, 1.0);
        sum += x;
    }
    EXPECT_NEAR(sum / 100000, 0.5, 0.005);  // mean of U(0,1); 5 sigma = 0.0046
}

}  // namespace
}  // namespace crushlab
