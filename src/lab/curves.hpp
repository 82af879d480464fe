#pragma once
/// \file The arithmetic of the lab tests on measured curves (docs/lab-tests.md): peaks, crossings,
/// least-squares slopes, the UCS moduli and Poisson's ratio, the ball–plane stiffnesses and crack onset,
/// the Brazilian tensile strength, and the post-peak stop rule. Plain functions of plain vectors, so that
/// they are tested on synthetic curves.
#include <cstddef>
#include <optional>
#include <vector>

namespace crushlab {

/// Index of the largest value (the first one if several are equal); 0 for an empty curve.
std::size_t peak_index(const std::vector<double>& y);

/// The x at which y first reaches `level` among points [0, last], linearly interpolated between the
/// two samples around the crossing; nullopt if y never reaches it there.
std::optional<double> first_crossing(const std::vector<double>& x, const std::vector<double>& y, double level,
                                     std::size_t last);
/// The value of `v` at that first crossing of y (interpolated with the same weights); nullopt if none.
std::optional<double> value_at_first_crossing(const std::vector<double>& y, double level, std::size_t last,
                                              const std::vector<double>& v);
/// The sample index of that first crossing (the first point with y ≥ level); nullopt if none.
std::optional<std::size_t> first_index_at_or_above(const std::vector<double>& y, double level, std::size_t last);

/// Least-squares slope of y against x over the points [0, last] whose `key` lies in [lo, hi]; nullopt
/// with fewer than two such points or no spread in x.
std::optional<double> slope_in_band(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& key, double lo, double hi, std::size_t last);

/// UCS results from the axial strain, axial stress and radial strain curves (same length, loading order).
/// E and ν are secant values at 50 % of the peak (procedures of docs/lab-tests.md): σ_a/ε_a and ε_r/ε_a at the
/// first point where σ_a reaches half the peak, strains from the start of loading; the 25–50 % chords are
/// secondary figures.
struct UcsAnalysis {
    double ucs_pa = 0;                   ///< peak axial stress
    double axial_strain_at_peak = 0;
    double young_modulus_pa = 0;         ///< secant at 50 % of the peak stress (before the peak)
    double young_modulus_tangent_pa = 0; ///< least-squares slope over 25–50 % of the peak stress
    double poisson_ratio = 0;            ///< secant ε_r/ε_a at 50 % of the peak stress
    double poisson_ratio_chord = 0;      ///< dε_r/dε_a over 25–50 % of the peak stress
};
/// Signs: axial strain and stress compression-positive, radial strain extension-positive, so that
/// ν = −Δε_r/Δε_a of the usual tension-positive convention is the plain slope dε_r/dε_a here.
UcsAnalysis analyse_ucs(const std::vector<double>& axial_strain, const std::vector<double>& stress_pa,
                        const std::vector<double>& radial_strain);

/// σ_t = 2F/(πDt) of the Brazilian test [Pa].
double brazilian_tensile_strength(double peak_force_n, double diameter_m, double thickness_m);

/// Ball–plane results from the force–displacement curve and the crack forces (the load force at each
/// element break, in order).
struct BallPlaneAnalysis {
    double peak_force_n = 0;
    double displacement_at_peak_m = 0;
    double stiffness_n_per_m = 0;          ///< least squares over 30–80 % of the peak force (before it)
    double secant_stiffness_n_per_m = 0;   ///< peak force / displacement at the peak
    double initial_stiffness_n_per_m = 0;  ///< least squares below 30 % of the peak force (before it)
    double first_crack_force_n = 0;        ///< load at the first break (0: none)
    double crack_onset_1pct_force_n = 0;   ///< load when the crack count reached 1 % of its value at the peak
    double crack_onset_10pct_force_n = 0;  ///< same, 10 %
    std::size_t cracks_at_peak = 0;
};
/// crack_steps: the step of each break; sample_steps: the step of each curve sample (so the cracks up to
/// the peak are those with step ≤ sample_steps[peak]).
BallPlaneAnalysis analyse_ball_plane(const std::vector<double>& displacement_m, const std::vector<double>& force_n,
                                     const std::vector<double>& sample_steps, const std::vector<double>& crack_steps,
                                     const std::vector<double>& crack_forces_n);

/// The Hertz force of an elastic sphere of diameter D, Young's modulus E and Poisson's ratio ν pressed
/// between two rigid plates at a plate approach δ (two contacts, each δ/2): F = (√2/3)·E/(1−ν²)·√(D/2)·δ^{3/2}.
double hertz_sphere_between_plates_n(double young_modulus_pa, double poisson_ratio, double diameter_m, double approach_m);

/// The post-peak stop rule: the run stops once the value has fallen below `fraction` of its largest
/// value so far, counted only after the first crack (before that a dip is a wave, not a failure).
class PostPeakRule {
public:
    explicit PostPeakRule(double fraction) : fraction_(fraction) {}
    /// Feeds one sample; returns true when the rule has fired (then and afterwards).
    bool update(double value, bool cracked);
    double peak() const { return peak_; }
    bool fired() const { return fired_; }

private:
    double fraction_;
    double peak_ = 0.0;
    bool fired_ = false;
};

}  // namespace crushlab
