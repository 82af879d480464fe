#pragma once
/// \file A streamed CSV table: header once, rows appended with full double precision.
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace crushlab {

/// Where a streamed file stood at a checkpoint: its size and its data rows.
struct StreamPosition {
    std::uint64_t bytes = 0, rows = 0;
};

/// Cuts the file at path back to at.bytes (a resumed run continues from there). Throws
/// std::runtime_error when the file is shorter or cannot be cut.
void cut_stream_back(const std::string& path, const StreamPosition& at);

class BallStore;

/// Writes a table of the balls (rename-atomic): id, x_m, y_m, z_m, radius_m, velocity components
/// vx/vy/vz_m_per_s, mass_kg, and with fragment a fragment column (-1: none), with cone_core a cone_core column. For the plotting tools, which read
/// CSV and JSON only.
void write_balls_csv(const std::string& path, const BallStore& balls, const std::vector<std::int32_t>* fragment = nullptr,
                     const std::vector<std::int32_t>* cone_core = nullptr);

class CsvWriter {
public:
    /// Opens path for writing and writes the header (column names carry their units). With resume, the
    /// file is instead cut back to that position and appended to.
    CsvWriter(const std::string& path, const std::vector<std::string>& columns, const StreamPosition* resume = nullptr);
    /// Appends one row; values.size() must equal the number of columns.
    void row(const std::vector<double>& values);
    void flush() { out_.flush(); }
    std::size_t rows() const { return rows_; }
    /// Flushes and returns the position (for a checkpoint).
    StreamPosition position();

private:
    std::ofstream out_;
    std::size_t columns_ = 0;
    std::size_t rows_ = 0;
};

}  // namespace crushlab
