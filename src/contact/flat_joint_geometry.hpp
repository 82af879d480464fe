#pragma once
/// \file Geometry of a flat-joint interface (flat-joint.md §1): its elements (annular sectors) and the
/// exact integrals of the linear gap field over an element, whole (bonded elements) or over its closed
/// part only (unbonded, compression-only elements, §3).
///
/// Frame: the interface lies in the contact plane, centred on the contact point; x is along t1, y along
/// t2 (t1 × t2 = n), both in metres. Angles are measured from t1 towards t2. The gap field is
/// g(x, y) = g_s + a·x + c·y [m], g > 0 open, g < 0 closed; with θ_b = θ1·t1 + θ2·t2 (§2),
/// a = −θ2 and c = θ1.
#include <vector>

namespace crushlab {

/// One element of a flat-joint interface: the annular sector r_in ≤ ρ ≤ r_out,
/// angle_lo ≤ α ≤ angle_hi, with half-angle h = (angle_hi − angle_lo)/2 = π/N_α.
struct FlatJointElement {
    double r_in_m = 0.0, r_out_m = 0.0;             ///< ring radii [m], 0 ≤ r_in < r_out
    double angle_lo_rad = 0.0, angle_hi_rad = 0.0;  ///< sector angles from t1 towards t2 [rad]
    double cos_lo = 1.0, sin_lo = 0.0, cos_hi = 1.0, sin_hi = 0.0;  ///< their cosines and sines (exact layout values)
    double area_m2 = 0.0;            ///< A_e = h (r_out² − r_in²) [m²]
    double centroid_radius_m = 0.0;  ///< ρ_e = (2/3)(r_out³ − r_in³)/(r_out² − r_in²)·sin h/h [m]
    double centroid_x_m = 0.0, centroid_y_m = 0.0;  ///< centroid in the (t1, t2) plane [m]
    double i_uu_m4 = 0.0;  ///< ∫(u − ρ_e)² dA about its own centroid, u radial along the mid-angle [m⁴]
    double i_ww_m4 = 0.0;  ///< ∫w² dA, w tangential (u × w = n) [m⁴]
    double i_xx_m4 = 0.0, i_yy_m4 = 0.0, i_xy_m4 = 0.0;  ///< ∫x² dA, ∫y² dA, ∫xy dA about the interface centre [m⁴]
};

/// The elements of an interface of radius radius_m [m] > 0 cut into `rings` ≥ 1 rings of equal width and
/// `sectors` ≥ 1 equal sectors. Element e = ring·sectors + sector; ring 0 is innermost (r_in = 0), sector j
/// spans [j·2h, (j+1)·2h), h = π/sectors. sectors = 1 gives full rings (h = π, centroid at the centre).
/// Throws std::invalid_argument on a bad argument (set-up code, not the hot loop).
std::vector<FlatJointElement> flat_joint_elements(double radius_m, int rings, int sectors);

/// Integrals of the gap field over (part of) one element. With k_n [Pa/m] they give the element's
/// normal force k_n·gap_area (tension-positive) and its moments about the interface centre.
struct ClosedGapIntegral {
    double gap_area_m3 = 0.0;      ///< ∫ min(g, 0) dA [m³] (≤ 0); full_gap_integral: ∫ g dA, any sign
    double gap_moment_x_m4 = 0.0;  ///< ∫ min(g, 0)·x dA [m⁴] (x along t1); full: ∫ g·x dA
    double gap_moment_y_m4 = 0.0;  ///< ∫ min(g, 0)·y dA [m⁴] (y along t2); full: ∫ g·y dA
    double closed_area_m2 = 0.0;   ///< area where g < 0 [m²]; full_gap_integral: A_e
};

/// The zero line of a gap field g = g_s + a·x + c·y against the circles of one ring r_in ≤ ρ ≤ r_out: the
/// part of closed_gap_integral that depends on the gap and the ring but not on the sector, so that a
/// joint computes it once per ring rather than once per element (gap_hinge; the results are the same).
struct GapHinge {
    enum class Side : unsigned char { Open, Closed, Crossing, Invalid };  ///< g ≥ 0, g ≤ 0 on the ring; NaN input
    struct Point {
        double angle = 0.0, sin = 0.0, cos = 1.0;
    };
    Side side = Side::Open;
    double g_s = 0.0, a = 0.0, c = 0.0, r_in = 0.0, r_out = 0.0;
    double b = 0.0, d = 0.0, cos_phi = 1.0, sin_phi = 0.0, phi = 0.0;  ///< |∇g|, g_s/|∇g|, ∇g's direction
    double q_in = 0.0, q_out = 0.0, t1 = 0.0, t2 = 0.0;                 ///< the line on the circles
    Point bases[4];                                                     ///< ±t1, ±t2 with their sines, cosines
};
GapHinge gap_hinge(double g_s, double a, double c, double r_in, double r_out) noexcept;

/// closed_gap_integral below, for an element of the ring `h` was computed for.
ClosedGapIntegral closed_gap_integral(const GapHinge& h, const FlatJointElement& e) noexcept;

/// Exact compression-only integral over element e of the gap g = g_s + a·x + c·y (g_s [m] the gap at the
/// interface centre, a and c [m/m] its in-plane gradient): only the closed part (g < 0) counts. Closed
/// form (no quadrature), accurate to rounding, about 1e-15 of the fully closed element's scale
/// A_e·r_out·|∇g|; correct for a uniform gap, g_s = 0, hinge lines through or tangent to the element,
/// sector boundaries on the zero line, full rings (N_α = 1) and the innermost ring (r_in = 0).
/// Never allocates, throws or logs; NaN input gives NaN output.
inline ClosedGapIntegral closed_gap_integral(double g_s, double a, double c, const FlatJointElement& e) noexcept {
    return closed_gap_integral(gap_hinge(g_s, a, c, e.r_in_m, e.r_out_m), e);
}

/// Integral of the same gap over the whole element (bonded elements, both signs carry load):
/// ∫g dA = A_e·g(centroid), ∫g·x dA, ∫g·y dA from the element's own moments and the parallel-axis terms;
/// closed_area_m2 = A_e. Never allocates, throws or logs.
inline ClosedGapIntegral full_gap_integral(double g_s, double a, double c, const FlatJointElement& e) noexcept {
    const double area = e.area_m2;
    const double cx = e.centroid_x_m, cy = e.centroid_y_m;
    ClosedGapIntegral r;
    r.gap_area_m3 = area * (g_s + a * cx + c * cy);
    r.gap_moment_x_m4 = g_s * area * cx + a * e.i_xx_m4 + c * e.i_xy_m4;
    r.gap_moment_y_m4 = g_s * area * cy + a * e.i_xy_m4 + c * e.i_yy_m4;
    r.closed_area_m2 = area;
    return r;
}

}  // namespace crushlab
