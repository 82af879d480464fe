#pragma once
/// \file The breakage analysis's computations on objects (docs/lab-tests.md, "Breakage analysis"): the
/// crack statistics and their history against the load, and both cone rules in a snapshot's state. Reading
/// and writing a run directory's files is `io/run_files.hpp`; `session/run_analysis.hpp` puts them together.
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "analysis/cone_core.hpp"
#include "contact/bonded_model.hpp"
#include "core/vec3.hpp"
#include "model/ball_store.hpp"

namespace crushlab {

/// One element break as the analysis reads it (a row of cracks.csv).
struct CrackRecord {
    std::uint64_t step = 0;
    std::uint64_t ball1 = 0, ball2 = 0;  ///< ids
    bool shear = false;
    Vec3 position_m, normal;
    double size_m = 0, load_force_n = 0, load_displacement_m = 0;
    double sigma_pa = 0, sigma_bending_pa = 0;  ///< 0 where the log predates the bending column [Pa]
};

/// Counts by mode, the first break, and one row per step with breaks: the cumulative counts against the load.
struct CrackStatistics {
    struct Row {
        std::uint64_t step = 0;
        double displacement_m = 0, force_n = 0;
        std::size_t tension = 0, shear = 0;
    };
    std::size_t tension = 0, shear = 0;
    std::vector<Row> history;
    double tension_share() const { return tension + shear ? static_cast<double>(tension) / static_cast<double>(tension + shear) : 0.0; }
    double shear_share() const { return tension + shear ? static_cast<double>(shear) / static_cast<double>(tension + shear) : 0.0; }
};
/// cracks in step order (as the log holds them).
CrackStatistics crack_statistics(const std::vector<CrackRecord>& cracks);

/// A snapshot's state: the balls (positions, radii, masses, velocities), the joints (ball indices, bonded
/// elements, active) and which are whole.
struct SnapshotState {
    BallStore balls;
    BondedPairs joints;
    std::map<std::uint64_t, std::uint32_t> index;  ///< ball id → index
    std::vector<std::pair<std::uint32_t, std::uint32_t>> intact;
    std::vector<std::uint8_t> whole;  ///< per joint row: 1 when active with every element bonded
};

/// The cone core grows into balls whose velocity differs from the plate's by less than this × its speed.
inline constexpr double kConeVelocityFraction = 0.25;

/// The bonded rule's parameters (the ball–plane case's cone_joint_fraction and cone_max_mass_share).
struct BondedConeParams {
    double joint_fraction = 0.5;
    double max_mass_share = 0.2;
};

/// The top plate in a snapshot.
struct PlateState {
    Vec3 point_m, normal, velocity_m_per_s;
};

/// Both rules' regions in a snapshot.
struct ConeRegions {
    ConeCore kinematic, bonded;
};
/// Both rules in the state st taken at step, with the run's cracks (those up to step count).
ConeRegions cone_regions(const SnapshotState& st, const PlateState& plate, std::uint64_t step,
                         const std::vector<CrackRecord>& cracks, const BondedConeParams& params);
/// Per ball: bit 0 in the kinematic core, bit 1 in the bonded cone (the VTK `cone_core` array).
std::vector<std::int32_t> cone_flags(const ConeRegions& cones);

}  // namespace crushlab
