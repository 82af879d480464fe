// The cone core on a synthetic sphere of balls: a cone that moves with the plate, two halves moving apart,
// joints broken only on the cone's surface (shear) and on the splitting plane (tension).
#include <gtest/gtest.h>

#include <algorithm>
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

// The bonded rule on a synthetic sphere: a lattice of balls cut flat under the plate, with a joint between
// lattice neighbours. `kind` of each ball: 0 cone, 1 and 2 the halves, 3 the crushed rim (the cone's
// neighbours and the rest of the contact area), whose joints are broken but for some still whole.
struct Lattice {
    BondedConeInput in;
    std::vector<int> kind;
    std::vector<std::tuple<std::uint32_t, std::uint32_t>> pairs;
    std::size_t count(int k) const { return static_cast<std::size_t>(std::count(kind.begin(), kind.end(), k)); }
};

constexpr double kR = 10e-3, kBall = 0.5e-3, kTop = 8.5e-3;  // sphere radius, ball radius, the plate's plane
constexpr double kD = 6e-3, kH = 6e-3;                      // the cone: diameter at the plate, depth

// region(x, depth below the plate of the centre, distance from the axis) → 0 cone, 1/2 halves.
template <class Region>
Lattice lattice(Region region) {
    Lattice l;
    std::map<std::tuple<int, int, int>, std::uint32_t> at;
    const int m = static_cast<int>(kR / (2 * kBall)) + 1;
    for (int i = -m; i <= m; ++i)
        for (int j = -m; j <= m; ++j)
            for (int k = -m; k <= m; ++k) {
                const Vec3 x{2 * kBall * i, 2 * kBall * j, 2 * kBall * k};
                if (norm(x) > kR - kBall || x.z > kTop - kBall + 1e-12) continue;
                at[{i, j, k}] = static_cast<std::uint32_t>(l.in.position_m.size());
                l.kind.push_back(region(x, kTop - x.z, std::hypot(x.x, x.y)));
                l.in.position_m.push_back(x);
                l.in.velocity_m_per_s.push_back({});
                l.in.radius_m.push_back(kBall);
                l.in.mass_kg.push_back(2650 * 4.0 / 3.0 * std::numbers::pi * std::pow(kBall, 3));
            }
    for (const auto& [ijk, a] : at) {
        const auto [i, j, k] = ijk;
        for (const auto& d : {std::tuple{1, 0, 0}, std::tuple{0, 1, 0}, std::tuple{0, 0, 1}}) {
            const auto it = at.find({i + std::get<0>(d), j + std::get<1>(d), k + std::get<2>(d)});
            if (it != at.end()) l.pairs.push_back({a, it->second});
        }
    }
    l.in.plate_point_m = {0, 0, kTop};
    l.in.plate_normal = {0, 0, -1};
    return l;
}

bool in_cone(double depth, double rho) { return depth <= kH && rho <= kD / 2 * (1 - (depth - kBall) / kH) + 1e-12; }

TEST(BondedCone, FindsAConeStillPartlyBondedToTheHalves) {
    Lattice l = lattice([](const Vec3& x, double depth, double rho) { return in_cone(depth, rho) ? 0 : x.x >= 0 ? 1 : 2; });
    // The rim: balls next to the cone, and every other ball of the contact layer (under the plate).
    std::vector<int> kind = l.kind;
    for (const auto& [a, b] : l.pairs)
        for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, a}})
            if (l.kind[u] == 0 && l.kind[v] != 0) kind[v] = 3;
    for (std::size_t i = 0; i < kind.size(); ++i)
        if (kind[i] != 0 && kTop - l.in.position_m[i].z <= 1.05 * kBall) kind[i] = 3;
    l.kind = kind;
    // Whole within the cone and within each half; the rim's joints broken, but a rim ball with five or six
    // joints keeps two of them whole towards the cone or a half (so that whole joints lead from the cone
    // through the rim into the halves); the halves split.
    std::vector<int> joints(kind.size(), 0), kept(kind.size(), 0);
    for (const auto& [a, b] : l.pairs) ++joints[a], ++joints[b];
    std::size_t shear = 0, boundary = 0;
    for (const auto& [a, b] : l.pairs) {
        const int ka = l.kind[a], kb = l.kind[b];
        bool whole = ka == kb && ka != 3;
        if ((ka == 3) != (kb == 3)) {
            const std::uint32_t rim = ka == 3 ? a : b;
            whole = joints[rim] >= 5 && kept[rim] < 2;
            kept[rim] += whole;
        }
        l.in.joints.push_back({a, b, whole});
        if (whole) continue;
        const bool rim = ka == 3 || kb == 3;
        l.in.cracks.push_back({a, b, rim});
        if ((ka == 0) != (kb == 0)) ++boundary, shear += rim;
    }
    ASSERT_GT(l.count(0), 40u);
    ASSERT_GT(l.count(1), 500u);
    const ConeCore c = find_bonded_cone(l.in);
    ASSERT_TRUE(c.found) << c.note;
    for (std::size_t i = 0; i < l.kind.size(); ++i)
        if (c.member[i]) {
            EXPECT_EQ(l.kind[i], 0) << "ball " << i << " is not in the cone";
        }
    EXPECT_GE(c.balls, l.count(0) * 8 / 10);
    EXPECT_NEAR(c.diameter_m, kD, 2 * kBall);  // size within one ball
    EXPECT_NEAR(c.depth_m, kH, 2 * kBall);
    EXPECT_GT(c.apex_angle_deg, 0.0);
    EXPECT_GT(c.boundary_cracks, 0u);
    // Every broken joint between the cone and the rest is a rim joint, marked shear.
    EXPECT_EQ(c.boundary_cracks, boundary);
    EXPECT_DOUBLE_EQ(c.boundary_shear_share, static_cast<double>(shear) / static_cast<double>(boundary));
}

TEST(BondedCone, ACrushedColumnUnderThePlateIsNotACone) {
    // Every joint of a ball within 6 mm of the axis and 8 mm of the plate is broken: the contact area
    // (about 5.1 mm in radius) lies inside it.
    Lattice l = lattice([](const Vec3& x, double depth, double rho) { return depth <= 8e-3 && rho <= 6e-3 ? 0 : x.x >= 0 ? 1 : 2; });
    for (const auto& [a, b] : l.pairs) l.in.joints.push_back({a, b, l.kind[a] != 0 && l.kind[b] != 0});
    const ConeCore c = find_bonded_cone(l.in);
    EXPECT_FALSE(c.found);
    EXPECT_NE(c.note.find("crushed"), std::string::npos) << c.note;
    EXPECT_EQ(c.balls, 0u);
}

TEST(BondedCone, AnUnbrokenSphereIsNotACone) {
    Lattice l = lattice([](const Vec3&, double, double) { return 1; });
    for (const auto& [a, b] : l.pairs) l.in.joints.push_back({a, b, true});
    const ConeCore c = find_bonded_cone(l.in);
    EXPECT_FALSE(c.found);
    EXPECT_EQ(c.balls, l.kind.size());  // grown through the whole sphere: leaked
    EXPECT_NE(c.note.find("leaked"), std::string::npos) << c.note;
}

TEST(BondedCone, BallsStuckToThePlateAreNotACore) {
    // Only the contact layer keeps its joints (among its own balls); everything under it is cut off.
    Lattice l = lattice([](const Vec3& x, double depth, double) { return depth <= 1.05 * kBall ? 0 : x.x >= 0 ? 1 : 2; });
    for (const auto& [a, b] : l.pairs) l.in.joints.push_back({a, b, l.kind[a] == l.kind[b]});
    const ConeCore c = find_bonded_cone(l.in);
    EXPECT_FALSE(c.found);
    EXPECT_NE(c.note.find("two ball diameters"), std::string::npos) << c.note;
}

}  // namespace
}  // namespace crushlab
