#include "lab/lab_procedure.hpp"

#include "core/binary_archive.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/parallel.hpp"
#include "lab/curves.hpp"

namespace crushlab {
namespace {

// Kinetic energy allowed beyond twice the platen work before a run is stopped as unstable [J]: start-up
// rounding, far below any specimen's work at failure.
constexpr double kEnergyToleranceJ = 1e-9;
constexpr const char* kUnstable = "the time step is too large for the stiffness (lower [simulation] time_step_factor, "
                                  "or time_step_s), or the closing speed is too high";

// Sample columns, in order; the radial strains are measured by the UCS only (zero otherwise).
const std::vector<std::string> kColumns = {
    "step", "time_s", "displacement_m", "axial_strain", "force_n", "stress_pa", "force_top_n", "force_bottom_n",
    "radial_strain", "radial_strain_surface", "axial_strain_spheres", "cracks_tension", "cracks_shear",
    "kinetic_energy_j"};

/// Solves A·x = b for a symmetric 3×3 A (Cramer); false if A is singular.
bool solve3(const double a[3][3], const double b[3], double x[3]) {
    auto det = [](const double m[3][3]) {
        return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    };
    const double d = det(a);
    if (!(std::abs(d) > 0.0)) return false;
    for (int c = 0; c < 3; ++c) {
        double m[3][3];
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) m[r][k] = k == c ? b[r] : a[r][k];
        x[c] = det(m) / d;
    }
    return true;
}

std::string level_label(const char* prefix, double value) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%.6g%s", prefix, value, prefix[0] == 'f' ? "_n" : "");
    return buf;
}

}  // namespace

const char* lab_test_name(LabTestKind kind) {
    switch (kind) {
        case LabTestKind::Ucs: return "ucs";
        case LabTestKind::Brazilian: return "brazilian";
        case LabTestKind::BallPlane: return "ball_plane";
    }
    return "?";
}

VesselSpec::Shape lab_test_vessel(LabTestKind kind) {
    return kind == LabTestKind::BallPlane ? VesselSpec::Shape::Sphere : VesselSpec::Shape::Cylinder;
}

const char* lab_test_vessel_name(LabTestKind kind) { return kind == LabTestKind::BallPlane ? "sphere" : "cylinder"; }

double default_closing_speed(LabTestKind kind) {
    switch (kind) {
        case LabTestKind::Ucs: return 0.1;
        case LabTestKind::Brazilian: return 0.025;
        case LabTestKind::BallPlane: return 0.01;
    }
    return 0.1;
}

double default_stop_fraction(LabTestKind kind) { return kind == LabTestKind::BallPlane ? 0.3 : 0.8; }

LabTest::LabTest(const LabTestSpec& spec, const VesselSpec& shape)
    : spec_(spec), shape_(shape),
      rule_(spec.stop_fraction > 0.0 ? spec.stop_fraction : default_stop_fraction(spec.kind)),
      columns_(kColumns) {
    speed_ = spec.speed_m_per_s > 0.0 ? spec.speed_m_per_s : default_closing_speed(spec.kind);
    axis_ = spec.kind == LabTestKind::Brazilian ? Vec3{1, 0, 0} : Vec3{0, 0, 1};
    level_taken_.assign(spec.force_levels_n.size(), false);
}

void LabTest::setup(Simulation& sim) {
    const BallStore& b = sim.balls();
    double hi = -1e300, lo = 1e300;
    for (std::size_t i = 0; i < b.size(); ++i) {
        const double s = dot(b.position[i], axis_);
        hi = std::max(hi, s + b.radius[i]);
        lo = std::min(lo, s - b.radius[i]);
    }
    initial_length_m_ = hi - lo;
    const bool ball_plane = spec_.kind == LabTestKind::BallPlane;
    Wall top;
    top.name = "top";
    top.point_m = axis_ * hi;
    top.normal = axis_ * -1.0;
    top.velocity_m_per_s = axis_ * -(ball_plane ? speed_ : 0.5 * speed_);
    top.friction = spec_.platen_friction;
    if (spec_.platen_modulus_pa > 0.0) top.effective_modulus_pa = spec_.platen_modulus_pa;
    Wall bottom = top;
    bottom.name = "bottom";
    bottom.point_m = axis_ * lo;
    bottom.normal = axis_;
    bottom.velocity_m_per_s = ball_plane ? Vec3{} : axis_ * (0.5 * speed_);
    top_ = sim.add_wall(top);
    bottom_ = sim.add_wall(bottom);
    area_m2_ = 0.25 * std::numbers::pi * shape_.diameter_m * shape_.diameter_m;

    initial_positions_.assign(b.position.begin(), b.position.end());
    // The domain: the specimen's box grown by twice its largest size on every side.
    domain_lo_ = {1e300, 1e300, 1e300};
    domain_hi_ = domain_lo_ * -1.0;
    for (std::size_t i = 0; i < b.size(); ++i)
        for (int a = 0; a < 3; ++a) {
            domain_lo_[a] = std::min(domain_lo_[a], b.position[i][a] - b.radius[i]);
            domain_hi_[a] = std::max(domain_hi_[a], b.position[i][a] + b.radius[i]);
        }
    const Vec3 size = domain_hi_ - domain_lo_;
    const double grow = 2.0 * std::max({size.x, size.y, size.z});
    domain_lo_ -= Vec3{grow, grow, grow};
    domain_hi_ += Vec3{grow, grow, grow};
    if (spec_.kind == LabTestKind::Ucs) {
        // Three measurement spheres of radius D/4 on the axis at the middle and ±H/8 (inside the middle
        // third), and the lateral-surface balls of the middle third.
        const double r = 0.25 * shape_.diameter_m, h = shape_.height_m;
        for (double z : {-h / 8.0, 0.0, h / 8.0}) {
            Region g{{0, 0, z}, r, {}};
            for (std::size_t i = 0; i < b.size(); ++i)
                if (norm(b.position[i] - g.centre) <= r) g.balls.push_back(static_cast<std::uint32_t>(i));
            spheres_.push_back(std::move(g));
        }
        double d_max = 0;
        for (std::size_t i = 0; i < b.size(); ++i) d_max = std::max(d_max, 2.0 * b.radius[i]);
        const double big_r = 0.5 * shape_.diameter_m;
        for (std::size_t i = 0; i < b.size(); ++i) {
            const Vec3& x = b.position[i];
            if (std::abs(x.z) < h / 6.0 && std::hypot(x.x, x.y) + b.radius[i] >= big_r - d_max)
                surface_.push_back(static_cast<std::uint32_t>(i));
        }
    }
    take_sample(sim);
}

double LabTest::load_force(const Simulation& sim) const {
    const double top = sim.walls()[top_].normal_force_n(), bottom = sim.walls()[bottom_].normal_force_n();
    return spec_.kind == LabTestKind::BallPlane ? top : 0.5 * (top + bottom);
}

std::pair<double, double> LabTest::current_load(const Simulation& sim) const {
    const double travel = dot(sim.walls()[bottom_].point_m - sim.walls()[top_].point_m, axis_) + initial_length_m_;
    return {load_force(sim), travel};
}

LabTest::SphereStrain LabTest::sphere_strain(const Simulation& sim) const {
    // Per sphere, the least-squares displacement gradient G of u = x − x0 against x0 (small strain, the
    // same as integrating the strain rate); ε_r = (G_xx + G_yy)/2 and ε_a = −G_zz (compression
    // positive), averaged over the spheres.
    SphereStrain out;
    int used = 0;
    for (const Region& g : spheres_) {
        if (g.balls.size() < 4) continue;
        Vec3 mx, mu;
        for (std::uint32_t i : g.balls) {
            mx += initial_positions_[i];
            mu += sim.balls().position[i] - initial_positions_[i];
        }
        const double n = static_cast<double>(g.balls.size());
        mx *= 1.0 / n;
        mu *= 1.0 / n;
        double xx[3][3] = {}, ux[3][3] = {};  // Σ X'X'ᵀ and Σ u'X'ᵀ
        for (std::uint32_t i : g.balls) {
            const Vec3 x = initial_positions_[i] - mx;
            const Vec3 u = sim.balls().position[i] - initial_positions_[i] - mu;
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) {
                    xx[r][c] += x[r] * x[c];
                    ux[r][c] += u[r] * x[c];
                }
        }
        // Row r of G solves G_r · XX = UX_r (XX symmetric).
        double gx[3], gy[3], gz[3];
        if (!solve3(xx, ux[0], gx) || !solve3(xx, ux[1], gy) || !solve3(xx, ux[2], gz)) continue;
        out.radial += 0.5 * (gx[0] + gy[1]);
        out.axial -= gz[2];
        ++used;
    }
    if (used) {
        out.radial /= used;
        out.axial /= used;
    }
    return out;
}

double LabTest::radial_strain_surface(const Simulation& sim) const {
    if (surface_.empty()) return 0.0;
    double sum = 0;
    for (std::uint32_t i : surface_) {
        const Vec3& x0 = initial_positions_[i];
        const Vec3& x = sim.balls().position[i];
        sum += std::hypot(x.x, x.y) - std::hypot(x0.x, x0.y);
    }
    return sum / static_cast<double>(surface_.size()) / (0.5 * shape_.diameter_m);
}

void LabTest::take_sample(Simulation& sim) {
    const auto [force, travel] = current_load(sim);
    const double top = sim.walls()[top_].normal_force_n(), bottom = sim.walls()[bottom_].normal_force_n();
    const bool ucs = spec_.kind == LabTestKind::Ucs;
    double stress = 0;
    if (ucs) stress = force / area_m2_;
    else if (spec_.kind == LabTestKind::Brazilian)
        stress = brazilian_tensile_strength(force, shape_.diameter_m, shape_.height_m);
    const SphereStrain local = ucs ? sphere_strain(sim) : SphereStrain{};
    rows_.push_back({static_cast<double>(sim.step_count()), sim.time_s(), travel, travel / initial_length_m_, force,
                     stress, top, bottom, local.radial, ucs ? radial_strain_surface(sim) : 0.0, local.axial,
                     static_cast<double>(tension_),
                     static_cast<double>(shear_), sim.kinetic_energy_j()});
    if (force > peak_) {
        peak_ = force;
        peak_travel_m_ = travel;
    }
}

void LabTest::step(Simulation& sim) {
    if (done_) return;
    const double t0 = sim.time_s();
    sim.step();
    if (first_time_step_s_ == 0.0) first_time_step_s_ = sim.time_s() - t0;
    snapshot_.reset();
    check_finite(sim);
    if (done_) return;
    // Platen work: the walls push the balls with −force_n.
    const double dt = sim.time_s() - t0;
    for (std::size_t w : {top_, bottom_})
        work_j_ -= dot(sim.walls()[w].force_n, sim.walls()[w].velocity_m_per_s) * dt;
    const auto [force, travel] = current_load(sim);
    for (const CrackEvent& e : sim.step_cracks()) {
        const bool shear = e.mode == CrackMode::Shear;
        cracks_.push_back({sim.step_count(), force, travel, e.position_m, shear});
        ++(shear ? shear_ : tension_);
    }
    for (std::size_t k = 0; k < spec_.force_levels_n.size(); ++k)
        if (!level_taken_[k] && !rule_.fired() && force >= spec_.force_levels_n[k]) {
            level_taken_[k] = true;
            snapshot_ = level_label("force_", spec_.force_levels_n[k]);
        }
    sampled_ = sim.step_count() % spec_.sample_every_steps == 0;
    if (!sampled_) return;
    take_sample(sim);
    check_physics(sim);
    if (done_) return;
    bool just_failed = false;
    if (!rule_.fired() && rule_.update(force, tension_ + shear_ > 0 && rule_.peak() >= spec_.stop_min_peak_force_n)) {
        drop_travel_m_ = travel;
        just_failed = spec_.kind == LabTestKind::BallPlane;
        if (just_failed) snapshot_ = "failure";  // the state just after failure (the cone core); the split checks start next sample
    }
    if (rule_.fired() && !just_failed) {
        if (spec_.kind != LabTestKind::BallPlane) {
            done_ = true;
            stop_reason_ = "post_peak";
        } else {
            // The split is complete once the second largest fragment holds split_mass_fraction of the mass
            // (counted every 10th sample after the drop); the travel limit stops a sphere that will not split.
            if (split_checks_++ % 10 == 0 &&
                find_fragments(sim.balls(), sim.bonded_pairs()).mass_fraction(1) >= spec_.split_mass_fraction) {
                done_ = true;
                stop_reason_ = "split";
            } else if (travel >= drop_travel_m_ + spec_.split_travel_fraction * peak_travel_m_) {
                done_ = true;
                stop_reason_ = "split_travel";
            }
        }
    }
    if (!done_ && travel >= spec_.max_travel_fraction * initial_length_m_) {
        done_ = true;
        stop_reason_ = "max_travel";
    }
    if (done_) snapshot_ = "final";
}

std::string LabTest::describe() const {
    const std::vector<double>& r = rows_.back();
    char buf[200];
    std::snprintf(buf, sizeof buf, "displacement %.4g mm, force %.4g kN (peak %.4g kN), cracks %zu tension / %zu shear%s",
                  r[2] * 1e3, r[4] * 1e-3, peak_ * 1e-3, tension_, shear_, rule_.fired() ? ", past the peak" : "");
    return buf;
}

std::size_t LabTest::column(const char* name) const {
    return static_cast<std::size_t>(std::find(columns_.begin(), columns_.end(), name) - columns_.begin());
}

std::vector<double> LabTest::curve(const char* name) const {
    const std::size_t c = column(name);
    std::vector<double> v;
    v.reserve(rows_.size());
    for (const auto& r : rows_) v.push_back(r[c]);
    return v;
}

std::vector<LabStage> LabTest::stages() const {
    std::vector<LabStage> out;
    if (spec_.kind != LabTestKind::BallPlane) return out;
    const std::vector<double> force = curve("force_n"), disp = curve("displacement_m"), steps = curve("step");
    const std::size_t p = peak_index(force);
    const double peak = force.empty() ? 0.0 : force[p];
    auto stage = [&](std::string label, double level) {
        LabStage s{std::move(label), level, false, 0, 0, 0, 0};
        if (const auto i = first_index_at_or_above(force, level, p); i && level <= peak) {
            s.reached = true;
            s.step = static_cast<std::uint64_t>(steps[*i]);
            s.displacement_m = disp[*i];
            for (const LabCrack& c : cracks_)
                if (c.step <= s.step) ++(c.shear ? s.cracks_shear : s.cracks_tension);
        }
        out.push_back(std::move(s));
    };
    for (double f : spec_.force_levels_n) stage(level_label("force_", f), f);
    for (double q : spec_.peak_fractions) stage(level_label("peak_", q), q * peak);
    return out;
}

std::vector<std::pair<std::string, double>> LabTest::results() const {
    std::vector<std::pair<std::string, double>> out;
    const std::vector<double> force = curve("force_n"), top = curve("force_top_n"), bottom = curve("force_bottom_n");
    const std::size_t p = peak_index(force);
    // Quasi-static check: the largest |F_top − F_bottom| up to the peak, as a share of the peak force.
    double imbalance = 0;
    for (std::size_t i = 0; i <= p && i < force.size(); ++i) imbalance = std::max(imbalance, std::abs(top[i] - bottom[i]));
    const double peak = force.empty() ? 0.0 : force[p];
    out.emplace_back("closing_speed_m_per_s", speed_);
    out.emplace_back("initial_length_m", initial_length_m_);
    out.emplace_back("force_imbalance_to_peak", peak > 0 ? imbalance / peak : 0.0);
    switch (spec_.kind) {
        case LabTestKind::Ucs: {
            // E and ν: secant values at 50 % of the peak, both strains from the measurement spheres (PFC's
            // material package); the platen-based and chord values are secondary figures.
            const UcsAnalysis l = analyse_ucs(curve("axial_strain_spheres"), curve("stress_pa"), curve("radial_strain"));
            const UcsAnalysis a = analyse_ucs(curve("axial_strain"), curve("stress_pa"), curve("radial_strain"));
            const UcsAnalysis s = analyse_ucs(curve("axial_strain_spheres"), curve("stress_pa"), curve("radial_strain_surface"));
            out.emplace_back("ucs_pa", a.ucs_pa);
            out.emplace_back("young_modulus_pa", l.young_modulus_pa);
            out.emplace_back("poisson_ratio", l.poisson_ratio);
            out.emplace_back("young_modulus_tangent_pa", l.young_modulus_tangent_pa);
            out.emplace_back("poisson_ratio_chord", l.poisson_ratio_chord);
            out.emplace_back("poisson_ratio_surface", s.poisson_ratio);
            out.emplace_back("young_modulus_platens_pa", a.young_modulus_pa);
            out.emplace_back("poisson_ratio_platens", a.poisson_ratio);
            out.emplace_back("axial_strain_at_peak", a.axial_strain_at_peak);
            out.emplace_back("peak_force_n", peak);
            break;
        }
        case LabTestKind::Brazilian: {
            out.emplace_back("tensile_strength_pa", brazilian_tensile_strength(peak, shape_.diameter_m, shape_.height_m));
            out.emplace_back("peak_force_n", peak);
            out.emplace_back("displacement_at_peak_m", force.empty() ? 0.0 : curve("displacement_m")[p]);
            // Where the cracks lie at the peak: the share within D/6 of the loading plane (y = 0).
            const double peak_step = force.empty() ? 0.0 : curve("step")[p];
            std::size_t at_peak = 0, central = 0;
            for (const LabCrack& c : cracks_)
                if (static_cast<double>(c.step) <= peak_step) {
                    ++at_peak;
                    if (std::abs(c.position_m.y) <= shape_.diameter_m / 6.0) ++central;
                }
            out.emplace_back("cracks_at_peak", static_cast<double>(at_peak));
            out.emplace_back("central_band_share_at_peak", at_peak ? static_cast<double>(central) / static_cast<double>(at_peak) : 0.0);
            break;
        }
        case LabTestKind::BallPlane: {
            std::vector<double> crack_steps, crack_forces;
            for (const LabCrack& c : cracks_) {
                crack_steps.push_back(static_cast<double>(c.step));
                crack_forces.push_back(c.force_n);
            }
            const BallPlaneAnalysis a =
                analyse_ball_plane(curve("displacement_m"), force, curve("step"), crack_steps, crack_forces);
            out.emplace_back("peak_force_n", a.peak_force_n);
            out.emplace_back("stiffness_n_per_m", a.stiffness_n_per_m);
            out.emplace_back("secant_stiffness_n_per_m", a.secant_stiffness_n_per_m);
            out.emplace_back("initial_stiffness_n_per_m", a.initial_stiffness_n_per_m);
            out.emplace_back("displacement_at_peak_m", a.displacement_at_peak_m);
            out.emplace_back("first_crack_force_n", a.first_crack_force_n);
            out.emplace_back("crack_onset_1pct_force_n", a.crack_onset_1pct_force_n);
            out.emplace_back("crack_onset_10pct_force_n", a.crack_onset_10pct_force_n);
            out.emplace_back("cracks_at_peak", static_cast<double>(a.cracks_at_peak));
            if (spec_.hertz_young_modulus_pa > 0.0) {
                // The elastic sphere of the material's own E and ν between rigid plates, at the same approach.
                out.emplace_back("hertz_young_modulus_pa", spec_.hertz_young_modulus_pa);
                out.emplace_back("hertz_poisson_ratio", spec_.hertz_poisson_ratio);
                out.emplace_back("hertz_force_at_peak_displacement_n",
                                 hertz_sphere_between_plates_n(spec_.hertz_young_modulus_pa, spec_.hertz_poisson_ratio,
                                                               shape_.diameter_m, a.displacement_at_peak_m));
            }
            break;
        }
    }
    return out;
}

void LabTest::check_finite(const Simulation& sim) {
    // Every step (a NaN spreads through the contacts within steps): the first ball in store order, so that
    // it is the ball where the fault began, on any thread count.
    const BallStore& b = sim.balls();
    auto finite = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    auto fault_of = [&](std::size_t i) -> const char* {
        return !finite(b.force[i])      ? "force"
               : !finite(b.position[i]) ? "position"
               : !finite(b.velocity[i]) ? "velocity"
               : !finite(b.spin[i])     ? "angular velocity"
                                        : nullptr;
    };
    // Shared among the threads (a serial pass was about 3 % of a full-size run on two threads); the
    // smallest index found is the first ball in store order whatever the thread count.
    const std::size_t n = b.size();
    std::size_t first = n;
#pragma omp parallel for schedule(static) reduction(min : first) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i)
        if (fault_of(i) != nullptr) first = std::min(first, i);
    if (first == n) return;
    fault_ = "step " + std::to_string(sim.step_count()) + ": ball " + std::to_string(b.id[first]) + " has a non-finite " +
             fault_of(first) + ". Likely cause: " + kUnstable;
    done_ = true;
    stop_reason_ = "fault";
}

void LabTest::check_physics(Simulation& sim) {
    const BallStore& b = sim.balls();
    const std::uint64_t step = sim.step_count();
    auto stop = [&](const std::string& what, const std::string& cause) {
        fault_ = "step " + std::to_string(step) + ": " + what + ". Likely cause: " + cause;
        done_ = true;
        stop_reason_ = "fault";
    };
    const char* unstable = kUnstable;
    auto finite = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    for (std::size_t i = 0; i < b.size(); ++i) {
        const char* bad = !finite(b.position[i]) ? "position" : !finite(b.velocity[i]) ? "velocity"
                          : !finite(b.force[i])  ? "force" : !finite(b.spin[i]) ? "angular velocity" : nullptr;
        if (bad) return stop("ball " + std::to_string(b.id[i]) + " has a non-finite " + bad, unstable);
    }
    for (std::size_t i = 0; i < b.size(); ++i)
        for (int a = 0; a < 3; ++a)
            if (b.position[i][a] < domain_lo_[a] || b.position[i][a] > domain_hi_[a]) {
                char where[120];
                std::snprintf(where, sizeof where, " left the domain at (%.4g, %.4g, %.4g) m", b.position[i].x,
                              b.position[i].y, b.position[i].z);
                return stop("ball " + std::to_string(b.id[i]) + where, std::string("it was ejected: ") + unstable);
            }
    const double dt = sim.time_step_s();
    if (first_time_step_s_ > 0.0 && !(dt >= 1e-3 * first_time_step_s_)) {
        char what[160];
        std::snprintf(what, sizeof what, "the time step collapsed to %.3g s (the first was %.3g s)", dt, first_time_step_s_);
        return stop(what, "a contact stiffness grew without bound (a ball pushed deep into another or into a platen)");
    }
    // Energy: the kinetic energy can never exceed the work the platens did (the rest is stored or dissipated).
    const double kinetic = sim.kinetic_energy_j();
    if (kinetic > 2.0 * std::max(work_j_, 0.0) + kEnergyToleranceJ) {
        char what[200];
        std::snprintf(what, sizeof what, "kinetic energy %.3g J exceeds twice the work the platens did (%.3g J): energy was created",
                      kinetic, work_j_);
        return stop(what, unstable);
    }
    const Vec3 gap = sim.walls()[top_].point_m - sim.walls()[bottom_].point_m;
    if (dot(gap, axis_) < 0.0)
        return stop("the top platen passed through the bottom one", "[test] max_travel_fraction is too large");
}

void LabTest::save_state(BinaryWriter& w) const {
    w.put(static_cast<std::uint64_t>(rows_.size()));
    for (const auto& row : rows_) w.put_vector(row);
    w.put(static_cast<std::uint64_t>(cracks_.size()));
    for (const LabCrack& c : cracks_) {
        w.put(c.step); w.put(c.force_n); w.put(c.displacement_m); w.put(c.position_m); w.put(static_cast<std::uint8_t>(c.shear));
    }
    w.put(static_cast<std::uint64_t>(tension_)); w.put(static_cast<std::uint64_t>(shear_));
    w.put(peak_); w.put(rule_);
    w.put(static_cast<std::uint8_t>(sampled_)); w.put(static_cast<std::uint8_t>(done_));
    w.put(static_cast<std::uint8_t>(snapshot_.has_value())); w.put_string(snapshot_.value_or(""));
    std::vector<std::uint8_t> taken(level_taken_.begin(), level_taken_.end());
    w.put_vector(taken);
    w.put(drop_travel_m_); w.put(peak_travel_m_); w.put(split_checks_);
    w.put_string(stop_reason_);
    w.put(work_j_); w.put(first_time_step_s_);
}

void LabTest::load_state(BinaryReader& r) {
    rows_.resize(r.get<std::uint64_t>() & 0xffffffffu);
    for (auto& row : rows_) {
        r.get_vector(row);
        if (row.size() != columns_.size()) r.fail("a history sample has " + std::to_string(row.size()) + " values, the test " + std::to_string(columns_.size()));
    }
    cracks_.resize(r.get<std::uint64_t>() & 0xffffffffu);
    for (LabCrack& c : cracks_) {
        c.step = r.get<std::uint64_t>(); c.force_n = r.get<double>(); c.displacement_m = r.get<double>();
        c.position_m = r.vec3(); c.shear = r.get<std::uint8_t>() != 0;
    }
    tension_ = r.get<std::uint64_t>(); shear_ = r.get<std::uint64_t>();
    peak_ = r.get<double>(); r.get_into(rule_);
    sampled_ = r.get<std::uint8_t>() != 0; done_ = r.get<std::uint8_t>() != 0;
    const bool has_snapshot = r.get<std::uint8_t>() != 0;
    const std::string label = r.string();
    snapshot_ = has_snapshot ? std::optional<std::string>(label) : std::nullopt;
    std::vector<std::uint8_t> taken;
    r.get_vector(taken);
    if (taken.size() != level_taken_.size()) r.fail("its load stages differ from the test's");
    level_taken_.assign(taken.begin(), taken.end());
    drop_travel_m_ = r.get<double>(); peak_travel_m_ = r.get<double>(); split_checks_ = r.get<std::uint64_t>();
    stop_reason_ = r.string();
    work_j_ = r.get<double>(); first_time_step_s_ = r.get<double>();
}

}  // namespace crushlab
