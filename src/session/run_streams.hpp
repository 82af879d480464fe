#pragma once
/// \file The streamed files every run keeps (docs/architecture.md, "The run session"): history.csv and the
/// crack log, opened fresh or cut back to their checkpointed positions, fed as the run steps, and the first
/// part of every runner's checkpoint payload (the history's position, then the crack log's).
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/binary_archive.hpp"
#include "io/crack_log.hpp"
#include "io/csv_writer.hpp"

namespace crushlab {

class Simulation;

class RunStreams {
public:
    /// Where the streams stood at a checkpoint.
    struct Positions {
        StreamPosition history, cracks;
    };
    /// Reads the positions a checkpoint's payload starts with.
    static Positions load(BinaryReader& r);

    /// history.csv with these columns, and cracks.csv when crack_log (a run without bonds has none), in dir;
    /// with resume, each cut back to its position and appended to.
    RunStreams(const std::filesystem::path& dir, const std::vector<std::string>& columns, bool crack_log,
               const Positions* resume);

    /// Writes the positions (each stream flushed first).
    void save(BinaryWriter& w);
    /// Logs the last step's cracks, if any, with the load at that step (load is called only then). Returns
    /// whether it wrote.
    bool log_cracks(const Simulation& sim, const std::function<CrackLoad()>& load);
    /// One history row.
    void sample(const std::vector<double>& row) { history_.row(row); }
    void flush();
    std::size_t history_rows() const { return history_.rows(); }
    std::size_t crack_rows() const { return cracks_ ? cracks_->rows() : 0; }

private:
    CsvWriter history_;
    std::optional<CrackLogWriter> cracks_;
};

}  // namespace crushlab
