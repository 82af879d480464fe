#pragma once
/// \file VTK XML output for ParaView: balls as .vtu (binary appended data) and .pvd time series.
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace crushlab {

class BallStore;
struct BondedPairs;

/// Writes the balls as an unstructured grid of vertices with point data id, radius_m, velocity_m_per_s,
/// spin_rad_per_s, displacement_m and force_n (rename-atomic); with fragment, also fragment_id per ball,
/// with cone_core a cone_core flag (1: in the cone core).
void write_balls_vtu(const std::string& path, const BallStore& balls,
                     const std::vector<std::int32_t>* fragment = nullptr, const std::vector<std::int32_t>* cone_core = nullptr);

/// Writes the active bonded pairs (flat joints, parallel bonds; Simulation::bonded_pairs(true)) as line
/// cells between ball centres, with cell data bonded_elements, state (0 every element bonded, 1 partly
/// broken, 2 none bonded) and normal_force_n (tension-positive), and point data id and radius_m.
void write_joints_vtu(const std::string& path, const BallStore& balls, const BondedPairs& joints);

struct Wall;
/// Writes the plane, rectangle and disk walls as quads (a plane as a square size_m across, a disk as its
/// bounding square), with cell data normal_force_n and velocity_m_per_s.
void write_walls_vtu(const std::string& path, const std::vector<Wall>& walls, double size_m);

/// One crack (a broken element) for the crack files.
struct CrackPoint {
    Vec3 position_m, normal;
    bool shear = false;
    int stage = 0;             ///< the load stage it formed in (0: before the first snapshot, 1, 2, ...)
    std::uint64_t step = 0;
    double size_m = 0, load_force_n = 0;
};

/// Writes cracks as vertices with point data mode (0 tension, 1 shear), stage, step, size_m, normal and
/// load_force_n.
void write_cracks_vtu(const std::string& path, const std::vector<CrackPoint>& cracks);

/// A .pvd collection that links snapshot files with their times; rewritten atomically on each add.
class PvdSeries {
public:
    explicit PvdSeries(std::string path) : path_(std::move(path)) {}
    /// Adds a snapshot (file name relative to the .pvd) at time t and rewrites the .pvd.
    void add(double time_s, const std::string& file);
    std::size_t size() const { return entries_.size(); }
    const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
    /// Takes the entries of a checkpoint (the .pvd is rewritten at the next add).
    void restore(std::vector<std::pair<double, std::string>> entries) { entries_ = std::move(entries); }

private:
    std::string path_;
    std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace crushlab
