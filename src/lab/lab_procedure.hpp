#pragma once
/// \file The laboratory tests (docs/lab-tests.md): UCS, Brazilian and ball–plane harnesses that compose a
/// Simulation, own its platens, measure the specimen and apply the stop rule. They know nothing of
/// files: the runner reads the samples, crack records and snapshot requests and writes them.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/simulation.hpp"
#include "genesis/genesis.hpp"
#include "lab/curves.hpp"
#include "analysis/fragments.hpp"

namespace crushlab {

enum class LabTestKind { Ucs, Brazilian, BallPlane };
/// "ucs", "brazilian", "ball_plane" (the summary's `test`).
const char* lab_test_name(LabTestKind kind);

/// The specimen shape a test needs (sphere for the ball–plane test, cylinder otherwise) and its name
/// as the genesis case spells it ("sphere", "cylinder").
VesselSpec::Shape lab_test_vessel(LabTestKind kind);
const char* lab_test_vessel_name(LabTestKind kind);

/// Default closing speeds [m/s], the fastest that passed both quasi-static checks (docs/validation.md).
double default_closing_speed(LabTestKind kind);
/// Default post-peak stop fractions: 0.8 of the peak (UCS, Brazilian; docs/lab-tests.md), 0.3 (ball–plane, to see
/// the split). The case reader and LabTest (for a spec that leaves it 0) both take it from here.
double default_stop_fraction(LabTestKind kind);

/// What the test does. Zeros mean the test's default.
struct LabTestSpec {
    LabTestKind kind = LabTestKind::BallPlane;
    double speed_m_per_s = 0.0;             ///< closing speed of the platens (UCS, Brazilian: half each side)
    double stop_fraction = 0.0;             ///< post-peak fraction (0.8 UCS and Brazilian, 0.3 ball–plane)
    /// The drop counts only once the load has exceeded this [N] (0: from the first crack): a faceted sphere's
    /// tip ball, crushed and pushed aside, drops the load to nothing long before the sphere fails.
    double stop_min_peak_force_n = 0.0;
    double split_mass_fraction = 0.1;       ///< ball–plane: split once the 2nd largest fragment holds this share
    double split_travel_fraction = 2.0;     ///< ball–plane: at most this plate travel after the drop, × displacement at peak
    double max_travel_fraction = 0.1;       ///< stop when the closing displacement reaches this × the loaded size
    double platen_friction = 0.0;           ///< ball–platen friction coefficient
    double platen_modulus_pa = 0.0;         ///< E* of the ball–platen contacts (k_n = π·r·E*); 0: the material's
    double hertz_young_modulus_pa = 0.0;    ///< ball–plane: E of the Hertz comparison curve (0: none)
    double hertz_poisson_ratio = 0.0;       ///< ball–plane: its ν
    double cone_joint_fraction = 0.5;       ///< ball–plane, bonded cone: a ball joins keeping this share of its joints whole
    double cone_max_mass_share = 0.2;       ///< ball–plane, bonded cone: a larger region has leaked into a half
    std::vector<double> force_levels_n;     ///< ball–plane: snapshot when the force first reaches each level
    std::vector<double> peak_fractions;     ///< ball–plane: stages reported at these fractions of the peak
    std::uint64_t sample_every_steps = 20;  ///< curve sampling interval [steps]
};

/// One crack as the test records it (for onset forces, bands and stages).
struct LabCrack {
    std::uint64_t step = 0;
    double force_n = 0;      ///< the test's load force when it broke
    double displacement_m = 0;
    Vec3 position_m;
    bool shear = false;
};

/// A load stage of the ball–plane test (an absolute force level or a fraction of the peak).
struct LabStage {
    std::string label;          ///< "force_2015.7_n" or "peak_0.288"
    double level_n = 0;         ///< the force level [N]
    bool reached = false;       ///< the force reached the level before the peak
    std::uint64_t step = 0;
    double displacement_m = 0;
    std::size_t cracks_tension = 0, cracks_shear = 0;
};

class LabTest {
public:
    /// shape: the specimen's vessel (its size gives areas and lengths).
    LabTest(const LabTestSpec& spec, const VesselSpec& shape);

    /// Places the platens touching the specimen's extreme balls and records the reference state.
    void setup(Simulation& sim);
    /// One engine step, then the measurements, the crack records and the stop rule.
    void step(Simulation& sim);
    bool done() const { return done_; }
    /// Writes the test's running state (samples, cracks, peak, snapshots taken, stop rule) for a
    /// checkpoint; what setup() derives from the specimen is not written.
    void save_state(BinaryWriter& w) const;
    /// Restores it into a test set up on the same specimen (throws InputError through the reader).
    void load_state(BinaryReader& r);
    /// Why it stopped: "post_peak" (UCS, Brazilian), "split" or "split_travel" (ball–plane), "max_travel".
    const std::string& stop_reason() const { return stop_reason_; }
    /// Set when the run stopped because the physics went wrong (stop reason "fault"): what happened, at
    /// which step, to which ball, and the likely cause (docs/reliability.md, guarded physics).
    const std::optional<std::string>& fault() const { return fault_; }
    /// Work the platens have done on the specimen so far [J] (Σ −F_wall·v_wall·Δt).
    double platen_work_j() const { return work_j_; }

    /// The columns of a curve sample, and whether the last step took one (then `sample()` is it).
    const std::vector<std::string>& columns() const { return columns_; }
    bool sampled() const { return sampled_; }
    const std::vector<double>& sample() const { return rows_.back(); }
    /// The load when a crack forms now (force on the load platen, closing displacement).
    std::pair<double, double> current_load(const Simulation& sim) const;

    /// A snapshot the runner should write after this step (label), if any.
    std::optional<std::string> snapshot_request() const { return snapshot_; }

    /// A one-line state for progress output.
    std::string describe() const;

    /// The results: (summary key, value) in a fixed order; valid at any time, final after done().
    std::vector<std::pair<std::string, double>> results() const;
    /// Ball–plane stages (absolute levels, then peak fractions).
    std::vector<LabStage> stages() const;
    const std::vector<LabCrack>& cracks() const { return cracks_; }
    double closing_speed_m_per_s() const { return speed_; }
    /// The largest load force sampled so far [N].
    double peak_force_n() const { return peak_; }
    LabTestKind kind() const { return spec_.kind; }

private:
    struct Region {
        Vec3 centre;
        double radius = 0;
        std::vector<std::uint32_t> balls;
    };
    void take_sample(Simulation& sim);
    struct SphereStrain {
        double radial = 0, axial = 0;  ///< ε_r (extension positive), ε_a (compression positive)
    };
    SphereStrain sphere_strain(const Simulation& sim) const;
    double radial_strain_surface(const Simulation& sim) const;
    double load_force(const Simulation& sim) const;
    std::size_t column(const char* name) const;
    std::vector<double> curve(const char* name) const;

    LabTestSpec spec_;
    VesselSpec shape_;
    PostPeakRule rule_;
    double speed_ = 0;
    Vec3 axis_;                      ///< loading direction (the top platen moves along −axis)
    std::size_t top_ = 0, bottom_ = 0;  ///< wall indices
    double initial_length_m_ = 0;    ///< platen separation at the start
    double area_m2_ = 0;             ///< UCS cross-section
    std::vector<Vec3> initial_positions_;
    std::vector<Region> spheres_;
    std::vector<std::uint32_t> surface_;
    std::vector<std::string> columns_;
    std::vector<std::vector<double>> rows_;
    std::vector<LabCrack> cracks_;
    std::size_t tension_ = 0, shear_ = 0;
    double peak_ = 0;
    bool sampled_ = false, done_ = false;
    std::optional<std::string> snapshot_;
    std::vector<bool> level_taken_;
    double drop_travel_m_ = -1;      ///< ball–plane: travel when the post-peak rule fired
    double peak_travel_m_ = 0;
    std::uint64_t split_checks_ = 0;  ///< samples since the drop (fragments are counted every 10th)
    std::string stop_reason_;
    std::optional<std::string> fault_;
    double work_j_ = 0;              ///< platen work so far [J]
    Vec3 domain_lo_, domain_hi_;     ///< balls beyond this box have left the domain
    double first_time_step_s_ = 0;   ///< the first step's Δt (a collapse is measured against it)
    /// Checks the state for the faults of docs/reliability.md; sets fault_ and stops the test.
    void check_physics(Simulation& sim);
    void check_finite(const Simulation& sim);
};

}  // namespace crushlab
