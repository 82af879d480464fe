#include "contact/flat_joint_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace crushlab {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2.0 * std::numbers::pi;

/// sin(π·x), exactly 0 at integer x and exactly ±1 at half-integers (so a full ring, h = π, has
/// sin h = sin 2h = 0 and its centroid at the centre).
double sin_pi(double x) {
    x = std::remainder(x, 2.0);  // [−1, 1]
    const double sign = x < 0.0 ? -1.0 : 1.0;
    x = std::abs(x);
    if (x > 0.5) x = 1.0 - x;    // sin(π(1 − x)) = sin(πx)
    return sign * std::sin(pi * x);
}

/// cos(π·x) = sin(π(x + ½)), with the same exact zeros and unit values.
double cos_pi(double x) { return sin_pi(x + 0.5); }

/// Angular sums of the circular fans of one radius r, each fan the sector 0 ≤ ρ ≤ r, θa ≤ θ ≤ θb of the
/// gradient frame (p along ∇g, q = n × p). Over one fan:
///   ∫1 = r²/2·Δθ, ∫p = r³/3·Δsinθ, ∫q = −r³/3·Δcosθ, ∫p² = r⁴/8·(Δθ + Δ(sinθ cosθ)), ∫pq = r⁴/8·Δsin²θ.
struct ArcSums {
    double dtheta = 0.0, dsin = 0.0, dcos = 0.0, dsincos = 0.0, dsin2 = 0.0;

    void add(double ta, double sa, double ca, double tb, double sb, double cb) {
        dtheta += tb - ta;
        dsin += sb - sa;
        dcos += ca - cb;
        dsincos += sb * cb - sa * ca;
        dsin2 += (sb - sa) * (sb + sa);
    }
};

/// Integrals ∫1, ∫g, ∫g·p, ∫g·q over a region of the gradient frame, where g = g_s + |∇g|·p.
struct Moments {
    double area = 0.0, gap = 0.0, gap_p = 0.0, gap_q = 0.0;
};

/// Adds sign × (the fans of radius r summed in s) to m, for the gap g = g_s + b·p.
void add_arcs(Moments& m, const ArcSums& s, double r, double g_s, double b, double sign) {
    const double r2 = r * r, r3 = r2 * r, r4 = r2 * r2;
    const double f1 = 0.5 * r2 * s.dtheta;
    const double fp = r3 / 3.0 * s.dsin;
    const double fq = r3 / 3.0 * s.dcos;
    const double fpp = 0.125 * r4 * (s.dtheta + s.dsincos);
    const double fpq = 0.125 * r4 * s.dsin2;
    m.area += sign * f1;
    m.gap += sign * (g_s * f1 + b * fp);
    m.gap_p += sign * (g_s * fp + b * fpp);
    m.gap_q += sign * (g_s * fq + b * fpq);
}

}  // namespace

namespace {

// Second moments about the interface centre: the element's own moments rotated into (x, y), plus the
// parallel-axis terms. A full ring (ρ_e = 0) has I_uu = I_ww, so any radial axis will do there.
void set_centre_moments(FlatJointElement& e) {
    const double area = e.area_m2;
    const double cx = e.centroid_x_m, cy = e.centroid_y_m;
    double cu = 1.0, su = 0.0;
    if (e.centroid_radius_m > 0.0) {
        cu = cx / e.centroid_radius_m;
        su = cy / e.centroid_radius_m;
    }
    const double iuu = e.i_uu_m4, iww = e.i_ww_m4;
    e.i_xx_m4 = iuu * cu * cu + iww * su * su + area * cx * cx;
    e.i_yy_m4 = iuu * su * su + iww * cu * cu + area * cy * cy;
    e.i_xy_m4 = (iuu - iww) * cu * su + area * cx * cy;
}

}  // namespace

std::vector<FlatJointElement> flat_joint_elements(double radius_m, int rings, int sectors) {
    if (!(radius_m > 0.0) || !std::isfinite(radius_m))
        throw std::invalid_argument("flat-joint interface radius must be finite and > 0");
    if (rings < 1 || sectors < 1)
        throw std::invalid_argument("flat-joint interface needs at least one ring and one sector");
    const double n_r = static_cast<double>(rings);
    const double n_a = static_cast<double>(sectors);
    const double h = pi / n_a;
    const double sin_h = sin_pi(1.0 / n_a);
    const double sin_2h = sin_pi(2.0 / n_a);
    std::vector<FlatJointElement> out;
    out.reserve(static_cast<std::size_t>(rings) * static_cast<std::size_t>(sectors));
    for (int i = 0; i < rings; ++i) {
        const double r_in = radius_m * (static_cast<double>(i) / n_r);
        const double r_out = radius_m * (static_cast<double>(i + 1) / n_r);
        const double dr2 = (r_out - r_in) * (r_out + r_in);  // r_out² − r_in²
        const double dr4 = dr2 * (r_out * r_out + r_in * r_in);
        const double area = h * dr2;
        // (r_out³ − r_in³)/(r_out² − r_in²) without the cancellation.
        const double rho = 2.0 / 3.0 * (r_out * r_out + r_out * r_in + r_in * r_in) / (r_out + r_in) *
                           (sin_h / h);
        const double i_ww = 0.25 * dr4 * (h - 0.5 * sin_2h);
        const double i_uu = 0.25 * dr4 * (h + 0.5 * sin_2h) - area * rho * rho;
        for (int j = 0; j < sectors; ++j) {
            FlatJointElement e;
            e.r_in_m = r_in;
            e.r_out_m = r_out;
            e.angle_lo_rad = two_pi * (static_cast<double>(j) / n_a);
            e.angle_hi_rad = two_pi * (static_cast<double>(j + 1) / n_a);
            e.cos_lo = cos_pi(2.0 * (static_cast<double>(j) / n_a));
            e.sin_lo = sin_pi(2.0 * (static_cast<double>(j) / n_a));
            e.cos_hi = cos_pi(2.0 * (static_cast<double>(j + 1) / n_a));
            e.sin_hi = sin_pi(2.0 * (static_cast<double>(j + 1) / n_a));
            e.area_m2 = area;
            e.centroid_radius_m = rho;
            const double mid = static_cast<double>(2 * j + 1) / n_a;  // mid-angle / π
            e.centroid_x_m = rho * cos_pi(mid);
            e.centroid_y_m = rho * sin_pi(mid);
            e.i_uu_m4 = i_uu;
            e.i_ww_m4 = i_ww;
            set_centre_moments(e);
            out.push_back(e);
        }
    }
    return out;
}

// Method. Work in the gradient frame: b = |∇g| = √(a² + c²), φ = atan2(c, a), p = x cos φ + y sin φ,
// q = −x sin φ + y cos φ, θ = α − φ, so g = g_s + b·p = g_s + b·ρ·cos θ (the polar s(α) = b cos(α − φ)).
// The zero line is p = −d, d = g_s/b (the signed distance from the centre to the hinge line); the closed
// side is p < −d. On the circle of radius r the gap is closed for |θ| > θ_r = acos(−d/r), clamped to
// [0, π] (θ_r = 0: the whole circle is closed; π: it is open). With t1 = min(θ_in, θ_out) and
// t2 = max(θ_in, θ_out), along each ray the closed part of [r_in, r_out] is
//   |θ| < t1: empty;
//   t1 ≤ |θ| < t2: [ρ*, r_out] if d > 0, [r_in, ρ*] if d < 0, ρ* = −d/cos θ on the hinge line;
//   |θ| ≥ t2: all of [r_in, r_out].
// The element's angular range is split at ±t1, ±t2 (mod 2π); on each piece the closed region lies between
// two curves ρ1(θ) ≤ ρ ≤ ρ2(θ), each an arc (r_in or r_out) or the hinge line, so its integral is the
// difference of two fans from the centre. A circular fan has the polynomial/trigonometric closed form in
// ArcSums. A fan to the hinge line is the triangle (0, P_a, P_b) with P = (−d, q): this is the closed form
// of the polar angular integrals, e.g. ∫ρ*²/2 dθ = (d²/2)·∫dθ/cos²θ = (d²/2)·Δtan θ = ½·d·(q_a − q_b)
// since q = −d tan θ on the line (the cot and 1/sin² forms, written in the end points so that they stay
// bounded whatever s does). With g = 0 at P_a and P_b, linear-integrand triangle rules give
//   ∫1 = A = ½·d·(q_a − q_b), ∫g = A·g_s/3, ∫g·p = −A·g_s·d/6, ∫g·q = A·g_s·(q_a + q_b)/12.
// Robustness: θ_r = atan2(q_r, −d), q_r = √((r − d)(r + d)), so that an arc ends where the line meets
// its circle to rounding even when the line is nearly tangent (acos loses half the digits there);
// q on a ray is clamped to the part of the line inside the annulus, so that |q| ≤ r_out even when cos θ
// rounds to zero near a hinge through the centre (d → 0). Each piece then contributes O(r_out²) area
// whatever the rounding, and the errors stay O(ε) of the element's scale A_e·r_out·b.
GapHinge gap_hinge(double g_s, double a, double c, double r_in, double r_out) noexcept {
    using Point = GapHinge::Point;
    GapHinge h;
    h.g_s = g_s, h.a = a, h.c = c, h.r_in = r_in, h.r_out = r_out;
    const double b = std::sqrt(a * a + c * c);
    const double reach = b * r_out;  // max |g − g_s| over the disk ρ ≤ r_out
    h.b = b;
    if (g_s >= reach) return h;      // g ≥ 0 on the whole ring (includes g ≡ 0)
    h.side = GapHinge::Side::Closed;
    if (g_s <= -reach) return h;     // g ≤ 0 everywhere, g < 0 but on a null set
    h.side = GapHinge::Side::Invalid;
    if (!(b > 0.0) || !std::isfinite(b)) return h;  // only NaN or infinite input
    h.side = GapHinge::Side::Crossing;
    // Now |g_s| < b·r_out: the hinge line crosses the open disk ρ < r_out.
    const double d = std::clamp(g_s / b, -r_out, r_out);
    h.d = d;
    h.cos_phi = a / b, h.sin_phi = c / b;
    h.phi = std::atan2(c, a);

    // |q| of the hinge line's points on the two circles (0 where the line misses the circle), and their
    // angles θ_r = atan2(q_r, −d) = acos(−d/r) (clamped).
    // (std::max(0.0, x) gives +0 for x = −0, e.g. an underflowed −d², so that atan2 sees q ≥ +0.)
    const double q_out = std::sqrt(std::max(0.0, (r_out - d) * (r_out + d)));
    const double q_in = std::sqrt(std::max(0.0, (r_in - d) * (r_in + d)));
    h.q_out = q_out, h.q_in = q_in;
    const double th_out = std::atan2(q_out, -d);
    double th_in = 0.5 * pi;  // r_in = 0, d = 0: closed for |θ| > π/2
    if (r_in > 0.0) th_in = std::atan2(q_in, -d);
    else if (d != 0.0) th_in = d < 0.0 ? 0.0 : pi;  // atan2(+0, −d): the innermost ring has q_in = +0
    h.t1 = std::min(th_in, th_out), h.t2 = std::max(th_in, th_out);

    // The split angles ±t1, ±t2 with their sines and cosines, which need no trigonometric call: ±θ_r has the
    // cosine −d/r and the sine ±q_r/r of the point (−d, ±q_r) where the line meets the circle r (the clamp
    // and the r = 0 cases give the angles atan2 gives there: 0, π or π/2).
    const auto on_circle = [d](double r, double q, double angle) {
        if (r > 0.0) return Point{angle, q / r, std::clamp(-d / r, -1.0, 1.0)};
        if (d != 0.0) return Point{angle, 0.0, d > 0.0 ? -1.0 : 1.0};
        return Point{angle, 1.0, 0.0};
    };
    const Point out_point = on_circle(r_out, q_out, th_out), in_point = on_circle(r_in, q_in, th_in);
    const Point& lo = th_in <= th_out ? in_point : out_point;
    const Point& hi = th_in <= th_out ? out_point : in_point;
    h.bases[0] = lo;
    h.bases[1] = {-lo.angle, -lo.sin, lo.cos};
    h.bases[2] = hi;
    h.bases[3] = {-hi.angle, -hi.sin, hi.cos};
    return h;
}

ClosedGapIntegral closed_gap_integral(const GapHinge& h, const FlatJointElement& e) noexcept {
    using Point = GapHinge::Point;
    switch (h.side) {
        case GapHinge::Side::Open: return {};
        case GapHinge::Side::Closed: return full_gap_integral(h.g_s, h.a, h.c, e);
        case GapHinge::Side::Invalid: {
            constexpr double nan = std::numeric_limits<double>::quiet_NaN();
            return {nan, nan, nan, nan};
        }
        case GapHinge::Side::Crossing: break;
    }
    const double g_s = h.g_s, b = h.b, d = h.d, cos_phi = h.cos_phi, sin_phi = h.sin_phi, phi = h.phi;
    const double r_out = h.r_out, r_in = h.r_in, q_out = h.q_out, q_in = h.q_in, t1 = h.t1, t2 = h.t2;

    // Break points: the element's ends and ±t1, ±t2 + 2πk strictly inside it (at most 2 + 4·2), each with
    // its sine and cosine: the ends are the element's sides turned by −φ (angle differences of the
    // layout's exact values and cos φ = a/b, sin φ = c/b); ±t + 2πk has those of ±t.
    const double th_lo = e.angle_lo_rad - phi;
    const double th_hi = e.angle_hi_rad - phi;
    const double width = th_hi - th_lo;
    Point pts[12];
    int n = 0;
    pts[n++] = {th_lo, e.sin_lo * cos_phi - e.cos_lo * sin_phi, e.cos_lo * cos_phi + e.sin_lo * sin_phi};
    for (const Point& t : h.bases) {
        double u = t.angle - th_lo;
        u -= two_pi * std::floor(u / two_pi);  // [0, 2π]
        for (; u < width && n < 11; u += two_pi)
            if (u > 0.0) pts[n++] = {th_lo + u, t.sin, t.cos};
    }
    pts[n++] = {th_hi, e.sin_hi * cos_phi - e.cos_hi * sin_phi, e.cos_hi * cos_phi + e.sin_hi * sin_phi};
    for (int i = 2; i < n - 1; ++i)  // insertion sort of the interior points (the ends are the extremes)
        for (int j = i; j > 1 && pts[j - 1].angle > pts[j].angle; --j) std::swap(pts[j - 1], pts[j]);

    ArcSums outer, inner;
    Moments line;  // fans to the hinge line, signed
    for (int k = 0; k + 1 < n; ++k) {
        const double ta = pts[k].angle, tb = pts[k + 1].angle;
        const double sa = pts[k].sin, ca = pts[k].cos, sb = pts[k + 1].sin, cb = pts[k + 1].cos;
        if (!(tb > ta)) continue;
        // |mid| wrapped into [0, π]: the angles lie within (−2π, 4π), and each subtraction of 2π is exact
        // there (Sterbenz), so this is |remainder(mid, 2π)| without the library call.
        double mid = 0.5 * (ta + tb);
        while (mid > pi) mid -= two_pi;
        while (mid < -pi) mid += two_pi;
        mid = std::abs(mid);
        if (mid < t1) continue;  // open along the whole ray
        if (mid >= t2) {         // closed along the whole ray
            outer.add(ta, sa, ca, tb, sb, cb);
            inner.add(ta, sa, ca, tb, sb, cb);
            continue;
        }
        // Partly closed rays: one side of the region is the hinge line. Its points P = (−d, q) on the rays
        // θa, θb, q = −d·tan θ, with the sign of sin θ and |q| clamped to [q_in, q_out].
        const auto line_q = [&](double s, double co) {
            const double num = std::abs(d * s), den = std::abs(co);
            const double mag = num >= den * q_out ? q_out : std::max(num / den, q_in);
            return s < 0.0 ? -mag : mag;
        };
        const double qa = line_q(sa, ca), qb = line_q(sb, cb);
        const double tri = 0.5 * d * (qa - qb);  // area of the triangle (0, P_a, P_b), ≥ 0
        // d > 0: region = arc(r_out) − line; d < 0: region = line − arc(r_in).
        const double sign = d > 0.0 ? -1.0 : 1.0;
        line.area += sign * tri;
        line.gap += sign * tri * g_s / 3.0;
        line.gap_p -= sign * tri * g_s * d / 6.0;
        line.gap_q += sign * tri * g_s * (qa + qb) / 12.0;
        if (d > 0.0) outer.add(ta, sa, ca, tb, sb, cb);
        else inner.add(ta, sa, ca, tb, sb, cb);
    }

    Moments m = line;
    add_arcs(m, outer, r_out, g_s, b, 1.0);
    if (r_in > 0.0) add_arcs(m, inner, r_in, g_s, b, -1.0);

    ClosedGapIntegral r;
    r.gap_area_m3 = std::min(m.gap, 0.0);
    r.gap_moment_x_m4 = cos_phi * m.gap_p - sin_phi * m.gap_q;
    r.gap_moment_y_m4 = sin_phi * m.gap_p + cos_phi * m.gap_q;
    r.closed_area_m2 = std::clamp(m.area, 0.0, e.area_m2);
    return r;
}

}  // namespace crushlab
