// The cone core on a synthetic sphere of balls: a cone that moves with the plate, two halves moving apart,
// joints broken only on the cone's surface (shear) and on the splitting plane (tension).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>
#include <numbers>

#include "analysis/cone_core.hpp"

namespace crushlab {
namespace {

TEST(ConeCore, FindsTheConeThatMovesWithThePlateAndNotTheHalves) {
    const double r = 0.5e-3, R = 10e-3, flat = 7.5e-3;  // sphere of radius R, its top cut flat: the top layer touches z = flat
    const double D = 6e-3, H = 6e-3;                      // the cone: diameter at the plate, depth
    const double v = 0.05;
    ConeCoreInput in;
    std::vector<int> kind;  // 0 cone, 1 right half, 2 left half
    std::map<std::tuple<int, int, int>, std::uint32_t> at;
    const int m = static_cast<int>(R / (2 * r));
    for (int i = -m; i <= m; ++i)
        for (int j = -m; j <= m; ++j)
            for (int k = -m; k <= m; ++k) {
                const Vec3 x{2 * r * i, 2 * r * j, 2 * r * k};
                if (norm(x) > R - r || x.z > flat - r + 1e-12) continue;
                const double depth = flat - x.z, rho = std::hypot(x.x, x.y);  // depth of the centre below the plate... minus r
                const bool cone = depth <= H && rho <= D / 2 * (1 - (depth - r) / H) + 1e-12;
                kind.push_back(cone ? 0 : x.x >= 0 ? 1 : 2);
                at[{i, j, k}] = static_cast<std::uint32_t>(in.position_m.size());
                in.position_m.push_back(x);
                in.radius_m.push_back(r);
                in.velocity_m_per_s.push_back(cone ? Vec3{0, 0, -v} : Vec3{kind.back() == 1 ? 0.8 * v : -0.8 * v, 0, -0.3 * v});
            }
    std::size_t cone_balls = 0, shear_cracks = 0;
    for (int k : kind) cone_balls += k == 0;
    for (const auto& [ijk, a] : at) {
        const auto [i, j, k] = ijk;
        for (const auto& d : {std::tuple{1, 0, 0}, std::tuple{0, 1, 0}, std::tuple{0, 0, 1}}) {
            const auto it = at.find({i + std::get<0>(d), j + std::get<1>(d), k + std::get<2>(d)});
            if (it == at.end()) continue;
            const std::uint32_t b = it->second;
            if (kind[a] == kind[b]) in.intact_joints.push_back({a, b});
            else if (kind[a] == 0 || kind[b] == 0) in.cracks.push_back({a, b, true}), ++shear_cracks;
            else in.cracks.push_back({a, b, false});
        }
    }
    in.plate_point_m = {0, 0, flat};
    in.plate_normal = {0, 0, -1};
    in.plate_velocity_m_per_s = {0, 0, -v};
    ASSERT_GT(cone_balls, 50u);

    const ConeCore c = find_cone_core(in);
    ASSERT_TRUE(c.found) << c.note;
    EXPECT_EQ(c.balls, cone_balls);  // not a ball of the halves, though every half is held together by bonds
    for (std::size_t i = 0; i < kind.size(); ++i) EXPECT_EQ(c.member[i], kind[i] == 0 ? 1 : 0) << i;
    EXPECT_NEAR(c.diameter_m, D, 2 * r);
    EXPECT_NEAR(c.depth_m, H, 2 * r);
    EXPECT_NEAR(c.apex_angle_deg, 2 * std::atan(D / 2 / H) * 180 / std::numbers::pi, 10.0);
    EXPECT_EQ(c.boundary_cracks, shear_cracks);
    EXPECT_DOUBLE_EQ(c.boundary_shear_share, 1.0);
    // The core moves down at v, the rest down at 0.3 v with the lateral parts cancelling (nearly: the
    // halves differ by a column of balls at x = 0).
    EXPECT_NEAR(c.relative_velocity_m_per_s, 0.7 * v, 0.1 * v);
}

TEST(ConeCore, SaysWhyWhenNothingMovesWithThePlate) {
    ConeCoreInput in;
    in.position_m = {{0, 0, 0}};
    in.radius_m = {1e-3};
    in.velocity_m_per_s = {{0, 0, 0}};
    in.plate_point_m = {0, 0, 1e-3};
    in.plate_normal = {0, 0, -1};
    in.plate_velocity_m_per_s = {0, 0, -0.05};
    const ConeCore c = find_cone_core(in);
    EXPECT_FALSE(c.found);
    EXPECT_NE(c.note.find("moves with it"), std::string::npos) << c.note;
}

}  // namespace
}  // namespace crushlab
