#pragma once
/// \file VTK XML output for ParaView: balls as .vtu (binary appended data) and .pvd time series.
#include <cstdint>
#include <string>
#include <vector>

namespace crushlab {

class BallStore;

/// Writes the balls as an unstructured grid of vertices with point data id, radius_m, velocity_m_per_s,
/// spin_rad_per_s, displacement_m and force_n (rename-atomic); with fragment, also fragment_id per ball.
void write_balls_vtu(const std::string& path, const BallStore& balls,
                     const std::vector<std::int32_t>* fragment = nullptr);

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
