#include "contact/flat_joint_geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace crushlab {
namespace {

constexpr double pi = std::numbers::pi;
const std::array<int, 4> kSectorCounts = {1, 3, 4, 8};

// ---------------------------------------------------------------------------------------------------------
// Element layout

TEST(FlatJointElements, IndexRadiiAndAnglesFollowTheLayout) {
    const auto els = flat_joint_elements(2.0, 3, 4);
    ASSERT_EQ(els.size(), 12u);
    for (int ring = 0; ring < 3; ++ring)
        for (int j = 0; j < 4; ++j) {
            const FlatJointElement& e = els[static_cast<std::size_t>(ring * 4 + j)];
            EXPECT_NEAR(e.r_in_m, 2.0 * ring / 3.0, 1e-15);
            EXPECT_NEAR(e.r_out_m, 2.0 * (ring + 1) / 3.0, 1e-15);
            EXPECT_NEAR(e.angle_lo_rad, j * pi / 2.0, 1e-15);
            EXPECT_NEAR(e.angle_hi_rad, (j + 1) * pi / 2.0, 1e-15);
        }
    EXPECT_EQ(els[0].r_in_m, 0.0);
    EXPECT_EQ(els[11].r_out_m, 2.0);
    EXPECT_EQ(els[3].angle_hi_rad, 2.0 * pi);
    // Sector 0 spans 0..90°: its centroid is in the first quadrant, on the diagonal.
    EXPECT_GT(els[0].centroid_x_m, 0.0);
    EXPECT_NEAR(els[0].centroid_x_m, els[0].centroid_y_m, 1e-15);
}

TEST(FlatJointElements, RejectsBadArguments) {
    EXPECT_THROW(flat_joint_elements(0.0, 1, 3), std::invalid_argument);
    EXPECT_THROW(flat_joint_elements(-1.0, 1, 3), std::invalid_argument);
    EXPECT_THROW(flat_joint_elements(1.0, 0, 3), std::invalid_argument);
    EXPECT_THROW(flat_joint_elements(1.0, 1, 0), std::invalid_argument);
}

// The paper's layout, N_r = 1, N_α = 3, R̄ = 2. By hand, h = π/3, sin h = √3/2, sin 2h = √3/2:
//   A_e  = πR̄²/3 = 1.047198·R̄²
//   ρ_e  = (2/3)·R̄·(√3/2)/(π/3) = (2/3)·0.866025·0.954930·R̄ = 0.551329·R̄
//   I_ww = R̄⁴/4·(π/3 − √3/4) = 0.25·(1.047198 − 0.433013)·R̄⁴ = 0.153546·R̄⁴
//   I_uu = R̄⁴/4·(π/3 + √3/4) − A_e ρ_e² = 0.370053·R̄⁴ − (1/π)·R̄⁴ = 0.370053 − 0.318310 = 0.051743·R̄⁴
// (A_e ρ_e² = (π/3)·(4/9)·(3/4)·(9/π²) = 1/π exactly.)
TEST(FlatJointElements, PaperLayoutOneRingThreeSectors) {
    const double R = 2.0, R4 = R * R * R * R;
    const auto els = flat_joint_elements(R, 1, 3);
    ASSERT_EQ(els.size(), 3u);
    for (std::size_t j = 0; j < 3; ++j) {
        const FlatJointElement& e = els[j];
        EXPECT_NEAR(e.area_m2 / (R * R), 1.047198, 1e-6);
        EXPECT_NEAR(e.centroid_radius_m / R, 0.5513, 5e-5);
        EXPECT_NEAR(e.i_ww_m4 / R4, 0.154, 5e-4);
        EXPECT_NEAR(e.i_uu_m4 / R4, 0.0517, 5e-5);
        const double mid = (2.0 * static_cast<double>(j) + 1.0) * pi / 3.0;  // 60°, 180°, 300°
        EXPECT_NEAR(e.centroid_x_m, 0.551329 * R * std::cos(mid), 2e-6);
        EXPECT_NEAR(e.centroid_y_m, 0.551329 * R * std::sin(mid), 2e-6);
    }
}

TEST(FlatJointElements, FullRingHasItsCentroidAtTheCentre) {
    const auto els = flat_joint_elements(1.5, 3, 1);
    for (const FlatJointElement& e : els) {
        EXPECT_EQ(e.centroid_radius_m, 0.0);
        EXPECT_EQ(e.centroid_x_m, 0.0);
        EXPECT_EQ(e.centroid_y_m, 0.0);
        const double ring_area = pi * (e.r_out_m * e.r_out_m - e.r_in_m * e.r_in_m);
        const double ring_i = pi / 4.0 * (std::pow(e.r_out_m, 4) - std::pow(e.r_in_m, 4));
        EXPECT_NEAR(e.area_m2, ring_area, 1e-14 * ring_area);
        EXPECT_NEAR(e.i_uu_m4, ring_i, 1e-14 * ring_i);
        EXPECT_NEAR(e.i_ww_m4, ring_i, 1e-14 * ring_i);
    }
}

/// Second moments of an annular sector about the interface centre, straight from the polar integrals
/// (∫x² dA = (r_out⁴ − r_in⁴)/4·[α/2 + sin 2α/4], ...): a route independent of I_uu, I_ww.
struct SectorMoments { double x, y, xx, yy, xy; };
SectorMoments polar_moments(const FlatJointElement& e) {
    const double r3 = (std::pow(e.r_out_m, 3) - std::pow(e.r_in_m, 3)) / 3.0;
    const double r4 = (std::pow(e.r_out_m, 4) - std::pow(e.r_in_m, 4)) / 4.0;
    const double lo = e.angle_lo_rad, hi = e.angle_hi_rad;
    const double dsin2 = std::sin(2 * hi) - std::sin(2 * lo);
    return {r3 * (std::sin(hi) - std::sin(lo)), r3 * (std::cos(lo) - std::cos(hi)),
            r4 * ((hi - lo) / 2 + dsin2 / 4), r4 * ((hi - lo) / 2 - dsin2 / 4),
            r4 * (std::cos(2 * lo) - std::cos(2 * hi)) / 4};
}

/// Element second moments about the centre from its own (u, w) moments rotated into (x, y) plus the
/// parallel-axis terms.
SectorMoments rotated_moments(const FlatJointElement& e) {
    const double mid = 0.5 * (e.angle_lo_rad + e.angle_hi_rad);
    const double cu = std::cos(mid), su = std::sin(mid);
    const double a = e.area_m2, cx = e.centroid_x_m, cy = e.centroid_y_m;
    return {a * cx, a * cy, e.i_uu_m4 * cu * cu + e.i_ww_m4 * su * su + a * cx * cx,
            e.i_uu_m4 * su * su + e.i_ww_m4 * cu * cu + a * cy * cy,
            (e.i_uu_m4 - e.i_ww_m4) * cu * su + a * cx * cy};
}

TEST(FlatJointElements, AreasAndSecondMomentsSumToTheDisk) {
    const double R = 0.7;
    for (int rings = 1; rings <= 3; ++rings)
        for (const int sectors : kSectorCounts) {
            SCOPED_TRACE(::testing::Message() << rings << " rings x " << sectors << " sectors");
            double area = 0, ixx = 0, iyy = 0, ixy = 0;
            for (const FlatJointElement& e : flat_joint_elements(R, rings, sectors)) {
                const SectorMoments m = rotated_moments(e);
                area += e.area_m2;
                ixx += m.xx;
                iyy += m.yy;
                ixy += m.xy;
            }
            const double disk_i = pi * std::pow(R, 4) / 4.0;
            EXPECT_NEAR(area, pi * R * R, 1e-12 * pi * R * R);
            EXPECT_NEAR(ixx, disk_i, 1e-12 * disk_i);  // ∫x² dA: about the y axis
            EXPECT_NEAR(iyy, disk_i, 1e-12 * disk_i);  // ∫y² dA: about the x axis
            EXPECT_NEAR(ixy, 0.0, 1e-12 * disk_i);
        }
}

// The disk sum cannot tell I_uu from I_ww; each element's own moments, rotated, must match its polar
// second moments (this fails if the two are swapped, for N_α = 3, 4, 8).
TEST(FlatJointElements, OwnMomentsRotatedMatchEachSectorsPolarMoments) {
    for (int rings = 1; rings <= 3; ++rings)
        for (const int sectors : kSectorCounts)
            for (const FlatJointElement& e : flat_joint_elements(1.3, rings, sectors)) {
                const SectorMoments p = polar_moments(e), q = rotated_moments(e);
                const double s = std::pow(e.r_out_m, 4);
                EXPECT_NEAR(q.x, p.x, 1e-13 * s / e.r_out_m);
                EXPECT_NEAR(q.y, p.y, 1e-13 * s / e.r_out_m);
                EXPECT_NEAR(q.xx, p.xx, 1e-13 * s);
                EXPECT_NEAR(q.yy, p.yy, 1e-13 * s);
                EXPECT_NEAR(q.xy, p.xy, 1e-13 * s);
            }
}

// ---------------------------------------------------------------------------------------------------------
// Reference: nested adaptive Gauss–Kronrod, angle outside, radius inside. The four integrands share one
// quadrature as a small vector (Boost's rule only needs +, ×, abs).

struct Q4 {
    std::array<double, 4> v{};
    Q4() = default;
    Q4(double x) { v.fill(x); }  // NOLINT: Boost's rule builds K from 0
};
Q4 operator+(Q4 l, const Q4& r) { for (int i = 0; i < 4; ++i) l.v[i] += r.v[i]; return l; }
Q4 operator-(Q4 l, const Q4& r) { for (int i = 0; i < 4; ++i) l.v[i] -= r.v[i]; return l; }
Q4 operator-(Q4 l) { for (double& x : l.v) x = -x; return l; }
Q4& operator+=(Q4& l, const Q4& r) { return l = l + r; }
Q4 operator*(Q4 l, double s) { for (double& x : l.v) x *= s; return l; }
Q4 operator*(double s, Q4 l) { return l * s; }
double abs(const Q4& q) {
    double m = 0;
    for (const double x : q.v) m = std::max(m, std::abs(x));
    return m;
}

/// Adaptive bisection with Boost's Gauss–Kronrod rule: each sub-interval is mapped to [−1, 1] and
/// integrated by gauss_kronrod<double, N> (max_depth 0 there), then bisected while its error estimate
/// exceeds max(1e-13·|result|, abs_tol), to depth 15. (Boost 1.74's own recursion compares the error
/// estimate of the [−1, 1] rule with a tolerance scaled to the interval, so on intervals much shorter
/// than 1 it bisects to the maximum depth whatever the integrand; mapping first avoids that.)
template <unsigned N, class F>
Q4 adaptive_gk(const F& f, double lo, double hi, double abs_tol, int depth) {
    using boost::math::quadrature::gauss_kronrod;
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    double err = 0;
    const auto mapped = [&](double t) { return f(mid + half * t); };
    const Q4 r = half * gauss_kronrod<double, N>::integrate(mapped, -1.0, 1.0, 0, 1e-13, &err);
    err *= half;
    if (depth == 0 || err <= std::max(1e-13 * abs(r), abs_tol)) return r;
    return adaptive_gk<N>(f, lo, mid, 0.5 * abs_tol, depth - 1) +
           adaptive_gk<N>(f, mid, hi, 0.5 * abs_tol, depth - 1);
}

/// ∫min(g,0) dA, ∫min(g,0)x dA, ∫min(g,0)y dA and the closed area over e by nested quadrature, angle
/// outside and radius inside. For each angle the radial range is cut to its closed part at
/// ρ* = −g_s/s(α), s = a cos α + c sin α (the integrand is then a polynomial there). The angular range is
/// split where ρ* crosses r_in or r_out and where s(α) = 0, and, near a hinge (small d = g_s/|∇g|), at
/// angles geometrically spaced away from the zeros of s, where ρ* varies on the scale d/r_out (down to
/// 1e-17 rad: finer features are below the spacing of the doubles in α); so each outer piece is smooth.
/// The split points only help convergence: the integrand is evaluated directly.
ClosedGapIntegral quadrature_integral(double g_s, double a, double c, const FlatJointElement& e) {
    const double r_in = e.r_in_m, r_out = e.r_out_m;
    const double b = std::hypot(a, c);
    // Normalise the four integrands to O(1) per radian; each angular piece then gets an absolute tolerance
    // of 1e-15 (near a hinge through the centre the integrand varies on the scale of the spacing of the
    // doubles in α, so a relative tolerance alone is out of reach on the thinnest pieces).
    const double n_area = r_out * r_out;
    double n_gap = (b * r_out + std::abs(g_s)) * r_out * r_out;
    if (n_gap == 0) n_gap = 1;
    const double n_mom = n_gap * r_out;
    const auto radial = [&](double alpha) -> Q4 {
        const double ca = std::cos(alpha), sa = std::sin(alpha);
        const double s = a * ca + c * sa;
        double lo = r_in, hi = r_out;
        if (s > 0) hi = std::min(hi, -g_s / s);        // closed for ρ < ρ*
        else if (s < 0) lo = std::max(lo, -g_s / s);   // closed for ρ > ρ*
        else if (!(g_s < 0)) hi = lo;                  // uniform along the ray
        if (!(hi > lo)) return Q4(0.0);
        const auto f = [&](double rho) -> Q4 {
            const double g = g_s + rho * s;
            Q4 q;
            q.v = {g * rho / n_gap, g * rho * rho * ca / n_mom, g * rho * rho * sa / n_mom, rho / n_area};
            return q;
        };
        return adaptive_gk<15>(f, lo, hi, 0.0, 15);
    };
    std::vector<double> cuts = {e.angle_lo_rad, e.angle_hi_rad};
    const auto add_cut = [&](double t) {
        for (int k = -3; k <= 3; ++k) {
            const double u = t + 2.0 * pi * k;
            if (u > e.angle_lo_rad && u < e.angle_hi_rad) cuts.push_back(u);
        }
    };
    if (b > 0) {
        const double phi = std::atan2(c, a);
        const double d = std::abs(g_s) / b;
        for (const double zero : {phi + pi / 2, phi - pi / 2}) {
            add_cut(zero);
            if (d > 0 && d < r_out)
                for (double x = std::max(0.5 * d / r_out, 1e-17); x < pi / 2; x *= 2) {
                    add_cut(zero + x);
                    add_cut(zero - x);
                }
        }
        for (const double r : {r_in, r_out}) {
            if (r <= 0) continue;
            const double k = -g_s / (b * r);
            if (std::abs(k) > 1) continue;
            add_cut(phi + std::acos(k));
            add_cut(phi - std::acos(k));
        }
    }
    std::sort(cuts.begin(), cuts.end());
    Q4 sum(0.0);
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k)
        if (cuts[k + 1] > cuts[k])
            sum += adaptive_gk<61>(radial, cuts[k], cuts[k + 1], 1e-15, 15);
    return {sum.v[0] * n_gap, sum.v[1] * n_mom, sum.v[2] * n_mom, sum.v[3] * n_area};
}

/// Worst errors seen: relative (where the reference is at least 1e-3 of the element's scale) and absolute
/// in units of that scale.
struct ErrorLog {
    double worst_rel = 0, worst_abs_scaled = 0;
    int checked = 0, partial = 0, split = 0;
};

/// Compares got with ref: |got − ref| ≤ max(1e-9·|ref|, 1e-12·scale) per component, where the scale is
/// the fully closed element's A_e·R̄·|∇g| (A_e for the area, ×R̄ for the moments); for a gap whose
/// uniform part exceeds R̄|∇g| (fully open or closed elements, uniform gaps) |g_s|/R̄ stands in for |∇g|.
void expect_close(const ClosedGapIntegral& got, const ClosedGapIntegral& ref, double g_s, double a,
                  double c, double radius, const FlatJointElement& e, int index, ErrorLog& log) {
    const double grad = std::max(std::hypot(a, c), std::abs(g_s) / radius);
    const double scale_gap = e.area_m2 * radius * grad;
    const double g[4] = {got.gap_area_m3, got.gap_moment_x_m4, got.gap_moment_y_m4, got.closed_area_m2};
    const double r[4] = {ref.gap_area_m3, ref.gap_moment_x_m4, ref.gap_moment_y_m4, ref.closed_area_m2};
    const double scale[4] = {scale_gap, scale_gap * radius, scale_gap * radius, e.area_m2};
    const char* names[4] = {"gap_area", "gap_moment_x", "gap_moment_y", "closed_area"};
    for (int i = 0; i < 4; ++i) {
        const double err = std::abs(g[i] - r[i]);
        const double floor = 1e-12 * scale[i];
        if (scale[i] > 0) log.worst_abs_scaled = std::max(log.worst_abs_scaled, err / scale[i]);
        if (std::abs(r[i]) > 1e-3 * scale[i]) log.worst_rel = std::max(log.worst_rel, err / std::abs(r[i]));
        if (!(err <= std::max(1e-9 * std::abs(r[i]), floor)))
            ADD_FAILURE() << names[i] << ": got " << g[i] << " want " << r[i] << " (err " << err
                          << ", scale " << scale[i] << ") for g_s=" << g_s << " a=" << a << " c=" << c
                          << " R=" << radius << " element " << index << " [" << e.r_in_m << ", "
                          << e.r_out_m << "] x [" << e.angle_lo_rad << ", " << e.angle_hi_rad << "]";
    }
    ++log.checked;
}

TEST(ClosedGapIntegral, MatchesNestedAdaptiveQuadrature) {
    std::mt19937_64 gen(20240613);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(gen); };
    const auto pick = [&](int n) { return static_cast<int>(gen() % static_cast<unsigned>(n)); };
    ErrorLog log;
    constexpr int kCases = 3000;
    for (int i = 0; i < kCases; ++i) {
        const int rings = 1 + pick(3);
        const int sectors = kSectorCounts[static_cast<std::size_t>(pick(4))];
        const double radius = std::pow(10.0, uniform(-4, 0));
        const auto els = flat_joint_elements(radius, rings, sectors);
        const int index = pick(static_cast<int>(els.size()));
        const FlatJointElement& e = els[static_cast<std::size_t>(index)];
        double b = std::pow(10.0, uniform(-5, 0));
        double phi = uniform(-pi, pi);
        double g_s = 0;
        const double sign = pick(2) == 0 ? 1.0 : -1.0;
        switch (i % 10) {
            case 0: case 1: g_s = b * radius * uniform(-1.2, 1.2); break;  // mostly partly closed
            case 2:  // near hinge, down to underflow
                g_s = sign * b * radius * std::pow(10.0, uniform(-15, -3));
                if (pick(8) == 0) g_s = sign * (pick(2) == 0 ? 1e-300 : 5e-324);
                break;
            case 3: g_s = 0; if (pick(3) == 0) phi = std::round(phi / (pi / 4)) * (pi / 4); break;
            case 4:  // uniform gap, either sign or zero
                b = 0;
                g_s = pick(5) == 0 ? 0.0 : sign * radius * std::pow(10.0, uniform(-6, -1));
                break;
            case 5: g_s = b * radius * uniform(1.0, 3.0); break;     // open on the whole disk
            case 6: g_s = -b * radius * uniform(1.0, 3.0); break;    // closed on the whole disk
            case 7: {  // sign change exactly at a sector boundary, at r_in or r_out
                const double r = (e.r_in_m > 0 && pick(2) == 0) ? e.r_in_m : e.r_out_m;
                const double d = r * uniform(-1, 1);
                const double edge = pick(2) == 0 ? e.angle_lo_rad : e.angle_hi_rad;
                phi = edge + sign * std::acos(-d / r);
                g_s = b * d;
                break;
            }
            case 8: {  // hinge line tangent to a circle, or along a sector boundary through the centre
                const int kind = pick(3);
                if (kind == 0) g_s = sign * b * e.r_out_m;
                else if (kind == 1) {  // nearly tangent to r_in or r_out
                    const double r = (e.r_in_m > 0 && pick(2) == 0) ? e.r_in_m : e.r_out_m;
                    g_s = sign * b * r * (1 - std::pow(10.0, uniform(-15, -6)));
                }
                else {
                    phi = e.angle_lo_rad + pi / 2 * sign;
                    g_s = pick(2) == 0 ? 0.0 : sign * b * radius * 1e-13;
                }
                break;
            }
            default:  // small gradients with the hinge inside: both terms tiny
                b = std::pow(10.0, uniform(-14, -9));
                g_s = b * radius * uniform(-1, 1);
                break;
        }
        const double a = b * std::cos(phi), c = b * std::sin(phi);
        if (std::abs(g_s) < b * e.r_out_m) ++log.partial;
        const ClosedGapIntegral got = closed_gap_integral(g_s, a, c, e);
        EXPECT_LE(got.gap_area_m3, 0.0);
        EXPECT_GE(got.closed_area_m2, 0.0);
        EXPECT_LE(got.closed_area_m2, e.area_m2);
        const ClosedGapIntegral ref = quadrature_integral(g_s, a, c, e);
        if (ref.closed_area_m2 > 1e-9 * e.area_m2 && ref.closed_area_m2 < (1 - 1e-9) * e.area_m2) ++log.split;
        expect_close(got, ref, g_s, a, c, radius, e, index, log);
    }
    std::printf("closed_gap_integral vs quadrature: %d cases (%d with the hinge line in the disk, %d with "
                "the gap changing sign inside the element), worst "
                "relative error %.3g (results >= 1e-3 of the element scale), worst absolute error %.3g "
                "of the element scale\n",
                log.checked, log.partial, log.split, log.worst_rel, log.worst_abs_scaled);
    EXPECT_GT(log.partial, kCases / 2);
    EXPECT_GT(log.split, kCases / 3);
}

// Summed over all elements, the closed part of the disk is the circular segment p < −d (p along ∇g,
// d = g_s/|∇g|), whose integrals are classical:
//   A = R² acos(d/R) − d√(R² − d²),  ∫p dA = −(2/3)(R² − d²)^{3/2},
//   ∫p² dA = ¼[d(R² − 2d²)√(R² − d²) + R⁴ acos(d/R)],  ∫q dA = ∫pq dA = 0.
TEST(ClosedGapIntegral, ElementsSumToTheCircularSegment) {
    const double R = 0.02, b = 3e-3;
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<double> angle(-pi, pi);
    for (int rings = 1; rings <= 3; ++rings)
        for (const int sectors : kSectorCounts)
            for (const double t : {-0.999999, -0.5, -1e-9, 0.0, 1e-12, 0.3, 0.9, 0.99999}) {
                const double phi = angle(gen);
                const double a = b * std::cos(phi), c = b * std::sin(phi), d = t * R, g_s = b * d;
                const double w = std::sqrt(R * R - d * d);
                const double seg_a = R * R * std::acos(d / R) - d * w;
                const double seg_p = -2.0 / 3.0 * w * w * w;
                const double seg_pp =
                    0.25 * (d * (R * R - 2 * d * d) * w + std::pow(R, 4) * std::acos(d / R));
                const double gap = b * (seg_p + d * seg_a), gap_p = b * (seg_pp + d * seg_p);
                ClosedGapIntegral sum;
                for (const FlatJointElement& e : flat_joint_elements(R, rings, sectors)) {
                    const ClosedGapIntegral r = closed_gap_integral(g_s, a, c, e);
                    sum.gap_area_m3 += r.gap_area_m3;
                    sum.gap_moment_x_m4 += r.gap_moment_x_m4;
                    sum.gap_moment_y_m4 += r.gap_moment_y_m4;
                    sum.closed_area_m2 += r.closed_area_m2;
                }
                const double scale = pi * R * R * R * b;
                SCOPED_TRACE(::testing::Message() << rings << "x" << sectors << " d/R=" << t);
                EXPECT_NEAR(sum.closed_area_m2, seg_a, 1e-13 * pi * R * R);
                EXPECT_NEAR(sum.gap_area_m3, gap, 1e-13 * scale);
                EXPECT_NEAR(sum.gap_moment_x_m4, std::cos(phi) * gap_p, 1e-13 * scale * R);
                EXPECT_NEAR(sum.gap_moment_y_m4, std::sin(phi) * gap_p, 1e-13 * scale * R);
            }
}

TEST(ClosedGapIntegral, UniformGapIsAllOrNothing) {
    for (const FlatJointElement& e : flat_joint_elements(0.5, 2, 3)) {
        const ClosedGapIntegral closed = closed_gap_integral(-2e-4, 0.0, 0.0, e);
        EXPECT_DOUBLE_EQ(closed.gap_area_m3, -2e-4 * e.area_m2);
        EXPECT_DOUBLE_EQ(closed.gap_moment_x_m4, -2e-4 * e.area_m2 * e.centroid_x_m);
        EXPECT_DOUBLE_EQ(closed.gap_moment_y_m4, -2e-4 * e.area_m2 * e.centroid_y_m);
        EXPECT_DOUBLE_EQ(closed.closed_area_m2, e.area_m2);
        for (const double g_s : {2e-4, 0.0, -0.0}) {
            const ClosedGapIntegral open = closed_gap_integral(g_s, 0.0, 0.0, e);
            EXPECT_EQ(open.gap_area_m3, 0.0);
            EXPECT_EQ(open.gap_moment_x_m4, 0.0);
            EXPECT_EQ(open.gap_moment_y_m4, 0.0);
            EXPECT_EQ(open.closed_area_m2, 0.0);
        }
    }
}

// A hinge through the centre along t1 (g = c·y, c > 0) closes exactly the lower half-disk: with four
// sectors it falls on the sector boundaries, so sectors 0, 1 are open and 2, 3 fully closed.
TEST(ClosedGapIntegral, HingeAlongSectorBoundaries) {
    const double R = 1.0, c = 1e-3;
    const auto els = flat_joint_elements(R, 1, 4);
    for (int j = 0; j < 4; ++j) {
        const ClosedGapIntegral r = closed_gap_integral(0.0, 0.0, c, els[static_cast<std::size_t>(j)]);
        if (j < 2) {
            EXPECT_NEAR(r.closed_area_m2, 0.0, 1e-15);
            EXPECT_NEAR(r.gap_area_m3, 0.0, 1e-18);
        } else {
            // Quarter disk: ∫y dA = ∓R³/3, ∫y² dA = πR⁴/16, ∫xy dA = ±R⁴/8 (sign by quadrant).
            EXPECT_NEAR(r.closed_area_m2, pi / 4, 1e-15);
            EXPECT_NEAR(r.gap_area_m3, -c / 3.0, 1e-17);
            EXPECT_NEAR(r.gap_moment_y_m4, c * pi / 16, 1e-17);
            EXPECT_NEAR(r.gap_moment_x_m4, c * (j == 2 ? 1.0 : -1.0) / 8.0, 1e-17);
        }
    }
}

TEST(ClosedGapIntegral, ContinuousAtTheHingeAndAtFullClosure) {
    const double b = 2e-3, phi = 0.7, a = b * std::cos(phi), c = b * std::sin(phi);
    for (const FlatJointElement& e : flat_joint_elements(0.01, 3, 8)) {
        const double scale = e.area_m2 * 0.01 * b;
        const ClosedGapIntegral at = closed_gap_integral(0.0, a, c, e);
        for (const double g_s : {1e-300, -1e-300, 1e-20, -1e-20}) {
            const ClosedGapIntegral near = closed_gap_integral(g_s, a, c, e);
            EXPECT_NEAR(near.gap_area_m3, at.gap_area_m3, 1e-14 * scale);
            EXPECT_NEAR(near.gap_moment_x_m4, at.gap_moment_x_m4, 1e-14 * scale * 0.01);
            EXPECT_NEAR(near.closed_area_m2, at.closed_area_m2, 1e-14 * e.area_m2 + 1e-17 / b);
        }
        // Just inside and just outside the fully closed limit g_s = −b·r_out: partial and full paths agree.
        const double edge = -b * e.r_out_m;
        const ClosedGapIntegral in = closed_gap_integral(edge * (1 - 1e-15), a, c, e);
        const ClosedGapIntegral full = closed_gap_integral(edge * (1 + 1e-15), a, c, e);
        EXPECT_NEAR(in.gap_area_m3, full.gap_area_m3, 1e-13 * scale);
        EXPECT_NEAR(in.gap_moment_y_m4, full.gap_moment_y_m4, 1e-13 * scale * 0.01);
        EXPECT_NEAR(in.closed_area_m2, full.closed_area_m2, 1e-13 * e.area_m2);
    }
}

TEST(ClosedGapIntegral, NanInputGivesNan) {
    const auto els = flat_joint_elements(1.0, 1, 3);
    const double nan = std::nan("");
    EXPECT_TRUE(std::isnan(closed_gap_integral(nan, 1e-3, 0.0, els[0]).gap_area_m3));
    EXPECT_TRUE(std::isnan(closed_gap_integral(0.0, nan, 1e-3, els[0]).gap_moment_x_m4));
}

// ---------------------------------------------------------------------------------------------------------
// Bonded elements: the whole element.

TEST(FullGapIntegral, MatchesCentroidAndPolarMomentClosedForms) {
    std::mt19937_64 gen(99);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    ErrorLog log;
    for (int rings = 1; rings <= 3; ++rings)
        for (const int sectors : kSectorCounts)
            for (int k = 0; k < 4; ++k) {
                const double R = 0.003, g_s = 1e-5 * u(gen), a = 1e-2 * u(gen), c = 1e-2 * u(gen);
                const auto els = flat_joint_elements(R, rings, sectors);
                for (std::size_t i = 0; i < els.size(); ++i) {
                    const FlatJointElement& e = els[i];
                    const ClosedGapIntegral got = full_gap_integral(g_s, a, c, e);
                    const SectorMoments m = polar_moments(e);
                    const double scale = e.area_m2 * (std::abs(g_s) + R * std::hypot(a, c));
                    const double g_centroid = g_s + a * e.centroid_x_m + c * e.centroid_y_m;
                    EXPECT_NEAR(got.gap_area_m3, e.area_m2 * g_centroid, 1e-14 * scale);
                    EXPECT_NEAR(got.gap_area_m3, g_s * e.area_m2 + a * m.x + c * m.y, 1e-13 * scale);
                    EXPECT_NEAR(got.gap_moment_x_m4, g_s * m.x + a * m.xx + c * m.xy, 1e-13 * scale * R);
                    EXPECT_NEAR(got.gap_moment_y_m4, g_s * m.y + a * m.xy + c * m.yy, 1e-13 * scale * R);
                    EXPECT_EQ(got.closed_area_m2, e.area_m2);
                    // And by quadrature of g over the whole element: ∫g = ∫min(g,0) − ∫min(−g,0).
                    const ClosedGapIntegral neg = quadrature_integral(g_s, a, c, e);
                    const ClosedGapIntegral pos = quadrature_integral(-g_s, -a, -c, e);
                    const ClosedGapIntegral ref{neg.gap_area_m3 - pos.gap_area_m3,
                                                neg.gap_moment_x_m4 - pos.gap_moment_x_m4,
                                                neg.gap_moment_y_m4 - pos.gap_moment_y_m4,
                                                neg.closed_area_m2 + pos.closed_area_m2};
                    expect_close(got, ref, g_s, a, c, R, e, static_cast<int>(i), log);
                }
            }
}

}  // namespace
}  // namespace crushlab
