// The lab-test arithmetic on synthetic curves whose answers are worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "lab/curves.hpp"

namespace crushlab {
namespace {

TEST(Curves, PeakCrossingAndSlope) {
    const std::vector<double> x = {0, 1, 2, 3, 4, 5}, y = {0, 2, 4, 6, 3, 1};
    EXPECT_EQ(peak_index(y), 3u);
    EXPECT_DOUBLE_EQ(*first_crossing(x, y, 5.0, 3), 2.5);  // between (2, 4) and (3, 6)
    EXPECT_FALSE(first_crossing(x, y, 7.0, 5).has_value());
    EXPECT_FALSE(first_crossing(x, y, 5.0, 1).has_value());  // not before index 1
    // y = 2x on the rising part: slope 2 over the points with y in [1, 5] (x = 1, 2).
    EXPECT_DOUBLE_EQ(*slope_in_band(x, y, y, 1.0, 5.0, 3), 2.0);
    EXPECT_FALSE(slope_in_band(x, y, y, 2.5, 3.5, 3).has_value());  // one point only
}

TEST(Curves, UcsOnAParabolicCurve) {
    // σ = E·ε·(1 − ε/(2ε_p)) peaks at ε_p with σ_p = E·ε_p/2, then falls linearly; ε_r = 0.27·ε.
    const double E = 8e9, ep = 0.005;
    std::vector<double> strain, stress, radial;
    const int n = 200000;
    for (int i = 0; i <= n; ++i) {
        const double e = 1.5 * ep * i / n;
        strain.push_back(e);
        stress.push_back(e <= ep ? E * e * (1 - e / (2 * ep)) : E * ep / 2 * (1 - 4 * (e - ep) / ep));
        radial.push_back(0.27 * e + 30.0 * e * e);  // lateral strain growing faster than linear
    }
    const UcsAnalysis a = analyse_ucs(strain, stress, radial);
    EXPECT_NEAR(a.ucs_pa, 20e6, 1.0);
    EXPECT_NEAR(a.axial_strain_at_peak, ep, 1e-7);
    // Secant at σ_p/2: ε_50 = ε_p(1 − 1/√2), so E_50 = (σ_p/2)/ε_50 = E/(4(1 − 1/√2)).
    EXPECT_NEAR(a.young_modulus_pa / (E / (4 * (1 - 1 / std::sqrt(2.0)))), 1.0, 1e-6);
    // Tangent over σ_p/4..σ_p/2: ε from ε_p(1 − √(3/4)) to ε_p(1 − √(1/2)); uniform samples of a quadratic
    // fit a line whose slope is the derivative at the middle, E(1 − ε_m/ε_p).
    const double em = ep * (2 - std::sqrt(0.75) - std::sqrt(0.5)) / 2;
    EXPECT_NEAR(a.young_modulus_tangent_pa / (E * (1 - em / ep)), 1.0, 1e-4);
    // Secant ν at σ_p/2: ε_r(ε_50)/ε_50 = 0.27 + 30·ε_50; the chord over σ_p/4..σ_p/2 is the derivative at the
    // band's middle, 0.27 + 60·ε_m.
    const double e50 = ep * (1 - 1 / std::sqrt(2.0));
    EXPECT_NEAR(a.poisson_ratio, 0.27 + 30.0 * e50, 1e-6);
    EXPECT_NEAR(a.poisson_ratio_chord, 0.27 + 60.0 * em, 1e-5);
}

TEST(Curves, HertzSphereBetweenPlates) {
    // Two sphere–plane contacts in series, each at δ/2: F = (4/3)·E/(1−ν²)·√R·(δ/2)^{3/2} (Johnson, Contact
    // Mechanics, eq. 4.22 with a rigid plane).
    const double E = 7.58e9, nu = 0.29, D = 0.05, delta = 4e-4;
    const double single = 4.0 / 3.0 * E / (1 - nu * nu) * std::sqrt(D / 2) * std::pow(delta / 2, 1.5);
    EXPECT_NEAR(hertz_sphere_between_plates_n(E, nu, D, delta) / single, 1.0, 1e-12);
    EXPECT_EQ(hertz_sphere_between_plates_n(E, nu, D, 0.0), 0.0);
}

TEST(Curves, BrazilianTensileStrength) {
    // 2·11270 N / (π · 0.05 m · 0.05 m) = 2.86988 MPa.
    EXPECT_NEAR(brazilian_tensile_strength(11270.0, 0.05, 0.05), 2.86988e6, 10.0);
}

TEST(Curves, BallPlaneStagesAndOnset) {
    // Force rises at 3 kN/mm to 2.1 kN (30 % of 7 kN), then at 8 kN/mm to the 7 kN peak, then drops.
    std::vector<double> d, f, steps;
    const double k1 = 3e6, k2 = 8e6, f1 = 2100.0, peak = 7000.0;
    const double d1 = f1 / k1, dp = d1 + (peak - f1) / k2;
    for (int i = 0; i <= 2000; ++i) {
        const double x = 1.2 * dp * i / 2000;
        d.push_back(x);
        f.push_back(x <= d1 ? k1 * x : x <= dp ? f1 + k2 * (x - d1) : 100.0);
        steps.push_back(10.0 * i);
    }
    // 200 cracks up to the peak step, the k-th at force 30·k N; 50 more after it.
    std::vector<double> crack_steps, crack_forces;
    const double peak_step = steps[peak_index(f)];
    for (int k = 1; k <= 200; ++k) {
        crack_steps.push_back(peak_step * k / 200.0);
        crack_forces.push_back(30.0 * k);
    }
    for (int k = 1; k <= 50; ++k) {
        crack_steps.push_back(peak_step + k);
        crack_forces.push_back(100.0);
    }
    const BallPlaneAnalysis a = analyse_ball_plane(d, f, steps, crack_steps, crack_forces);
    EXPECT_NEAR(a.peak_force_n, peak, 8e6 * 1.2 * dp / 2000);  // the peak sample lies within one step of it
    EXPECT_NEAR(a.stiffness_n_per_m / k2, 1.0, 1e-9);
    EXPECT_NEAR(a.initial_stiffness_n_per_m / k1, 1.0, 1e-9);
    EXPECT_NEAR(a.secant_stiffness_n_per_m * a.displacement_at_peak_m, a.peak_force_n, 1e-9);
    EXPECT_NEAR(a.secant_stiffness_n_per_m / (peak / dp), 1.0, 2e-3);  // the peak sample within a step of dp
    EXPECT_EQ(a.cracks_at_peak, 200u);
    EXPECT_DOUBLE_EQ(a.first_crack_force_n, 30.0);
    EXPECT_DOUBLE_EQ(a.crack_onset_1pct_force_n, 60.0);    // the 2nd of 200
    EXPECT_DOUBLE_EQ(a.crack_onset_10pct_force_n, 600.0);  // the 20th
}

TEST(Curves, PostPeakRuleWaitsForCracks) {
    PostPeakRule rule(0.8);
    EXPECT_FALSE(rule.update(10.0, false));
    EXPECT_FALSE(rule.update(5.0, false));  // a dip before any crack is a wave, not a failure
    EXPECT_FALSE(rule.update(12.0, true));
    EXPECT_FALSE(rule.update(9.7, true));   // 0.808 of the peak
    EXPECT_TRUE(rule.update(9.5, true));    // 0.79
    EXPECT_TRUE(rule.update(20.0, true));   // stays fired
    EXPECT_DOUBLE_EQ(rule.peak(), 12.0);
}

}  // namespace
}  // namespace crushlab
