#include "lab/curves.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace crushlab {

std::size_t peak_index(const std::vector<double>& y) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < y.size(); ++i)
        if (y[i] > y[best]) best = i;
    return best;
}

std::optional<std::size_t> first_index_at_or_above(const std::vector<double>& y, double level, std::size_t last) {
    for (std::size_t i = 0; i <= last && i < y.size(); ++i)
        if (y[i] >= level) return i;
    return std::nullopt;
}

std::optional<double> value_at_first_crossing(const std::vector<double>& y, double level, std::size_t last,
                                              const std::vector<double>& v) {
    const auto i = first_index_at_or_above(y, level, last);
    if (!i) return std::nullopt;
    if (*i == 0 || y[*i] == y[*i - 1]) return v[*i];
    const double t = (level - y[*i - 1]) / (y[*i] - y[*i - 1]);
    return v[*i - 1] + t * (v[*i] - v[*i - 1]);
}

std::optional<double> first_crossing(const std::vector<double>& x, const std::vector<double>& y, double level,
                                     std::size_t last) {
    return value_at_first_crossing(y, level, last, x);
}

std::optional<double> slope_in_band(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& key, double lo, double hi, std::size_t last) {
    std::size_t n = 0;
    double sx = 0, sy = 0;
    for (std::size_t i = 0; i <= last && i < x.size(); ++i)
        if (key[i] >= lo && key[i] <= hi) {
            ++n;
            sx += x[i];
            sy += y[i];
        }
    if (n < 2) return std::nullopt;
    const double mx = sx / static_cast<double>(n), my = sy / static_cast<double>(n);
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i <= last && i < x.size(); ++i)
        if (key[i] >= lo && key[i] <= hi) {
            sxx += (x[i] - mx) * (x[i] - mx);
            sxy += (x[i] - mx) * (y[i] - my);
        }
    if (!(sxx > 0.0)) return std::nullopt;
    return sxy / sxx;
}

UcsAnalysis analyse_ucs(const std::vector<double>& axial_strain, const std::vector<double>& stress_pa,
                        const std::vector<double>& radial_strain) {
    UcsAnalysis a;
    if (stress_pa.empty()) return a;
    const std::size_t p = peak_index(stress_pa);
    a.ucs_pa = stress_pa[p];
    a.axial_strain_at_peak = axial_strain[p];
    const auto e50 = first_crossing(axial_strain, stress_pa, 0.5 * a.ucs_pa, p);
    if (e50 && *e50 > 0.0) {
        a.young_modulus_pa = 0.5 * a.ucs_pa / *e50;
        a.poisson_ratio = value_at_first_crossing(stress_pa, 0.5 * a.ucs_pa, p, radial_strain).value_or(0.0) / *e50;
    }
    const double lo = 0.25 * a.ucs_pa, hi = 0.5 * a.ucs_pa;
    a.young_modulus_tangent_pa = slope_in_band(axial_strain, stress_pa, stress_pa, lo, hi, p).value_or(0.0);
    a.poisson_ratio_chord = slope_in_band(axial_strain, radial_strain, stress_pa, lo, hi, p).value_or(0.0);
    return a;
}

double brazilian_tensile_strength(double peak_force_n, double diameter_m, double thickness_m) {
    return 2.0 * peak_force_n / (std::numbers::pi * diameter_m * thickness_m);
}

BallPlaneAnalysis analyse_ball_plane(const std::vector<double>& displacement_m, const std::vector<double>& force_n,
                                     const std::vector<double>& sample_steps, const std::vector<double>& crack_steps,
                                     const std::vector<double>& crack_forces_n) {
    BallPlaneAnalysis a;
    if (force_n.empty()) return a;
    const std::size_t p = peak_index(force_n);
    a.peak_force_n = force_n[p];
    a.displacement_at_peak_m = displacement_m[p];
    const double f = a.peak_force_n;
    a.stiffness_n_per_m = slope_in_band(displacement_m, force_n, force_n, 0.3 * f, 0.8 * f, p).value_or(0.0);
    if (a.displacement_at_peak_m > 0.0) a.secant_stiffness_n_per_m = f / a.displacement_at_peak_m;
    a.initial_stiffness_n_per_m = slope_in_band(displacement_m, force_n, force_n, 0.0, 0.3 * f, p).value_or(0.0);
    if (!crack_forces_n.empty()) a.first_crack_force_n = crack_forces_n.front();
    const double peak_step = sample_steps[p];
    a.cracks_at_peak = static_cast<std::size_t>(
        std::upper_bound(crack_steps.begin(), crack_steps.end(), peak_step) - crack_steps.begin());
    auto onset = [&](double share) {
        if (a.cracks_at_peak == 0) return 0.0;
        // The crack whose arrival makes the count reach share × the count at the peak (at least the first).
        const auto k = static_cast<std::size_t>(std::ceil(share * static_cast<double>(a.cracks_at_peak)));
        return crack_forces_n[std::max<std::size_t>(k, 1) - 1];
    };
    a.crack_onset_1pct_force_n = onset(0.01);
    a.crack_onset_10pct_force_n = onset(0.10);
    return a;
}

double hertz_sphere_between_plates_n(double young_modulus_pa, double poisson_ratio, double diameter_m, double approach_m) {
    if (!(approach_m > 0.0)) return 0.0;
    return std::sqrt(2.0) / 3.0 * young_modulus_pa / (1.0 - poisson_ratio * poisson_ratio) * std::sqrt(0.5 * diameter_m) *
           std::pow(approach_m, 1.5);
}

bool PostPeakRule::update(double value, bool cracked) {
    if (fired_) return true;
    peak_ = std::max(peak_, value);
    if (cracked && peak_ > 0.0 && value < fraction_ * peak_) fired_ = true;
    return fired_;
}

}  // namespace crushlab
