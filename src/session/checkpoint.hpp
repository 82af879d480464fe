#pragma once
/// \file What the run commands share for checkpoints (docs/reliability.md): the checkpoint container
/// (magic CRUSHCLC, version, the case text's hash, a kind, the payload), when one is due, and the
/// SIGINT/SIGTERM flag the run loops check between steps.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/binary_archive.hpp"
#include "io/run_directory.hpp"

namespace crushlab {

inline constexpr const char* kCheckpointFile = "checkpoint.clc";

/// Seals payload (written after the header by the caller's BinaryWriter) as a checkpoint of a case text
/// and writes it atomically. kind: "lab" or "run" (a checkpoint of one kind is refused by the other).
void write_checkpoint_file(const std::string& path, std::uint64_t text_hash, const std::string& kind, const BinaryWriter& payload);

/// Opens a checkpoint (bytes, which the reader views: keep them alive) for reading past its header. Throws std::runtime_error saying what is wrong: not a
/// checkpoint, damaged, a newer version, another kind, or another case text (then give --force).
BinaryReader open_checkpoint(const std::string& bytes, const std::string& path, std::uint64_t text_hash,
                             const std::string& kind, const std::string& case_path);

/// How a run begins in its directory.
enum class RunStart { Complete, Resume, Fresh };

/// Before any work: an occupied directory is refused (InputError) unless Replace or Resume; with Resume, a
/// complete run has nothing to do, and a directory with a checkpoint resumes (else, said when progress,
/// it starts again). Nothing is written yet.
RunStart check_run_directory(const std::string& out_dir, ExistingRun existing, bool progress);

/// Readies the directory of a run that starts from the beginning (an incomplete one is emptied).
void prepare_fresh_run(const std::string& out_dir, ExistingRun existing);

/// What a checkpoint is read for, which its refusal names: resuming its run (the fault, then "give --force to
/// start the run again") or starting a benchmark window from it (`crushlab bench --from-run`).
enum class CheckpointUse { Resume, BenchWindow };

/// Opens out_dir's checkpoint and hands its reader to read (which must consume it all); any fault becomes
/// an InputError naming the checkpoint and saying what was refused for the use.
void read_checkpoint(const std::string& out_dir, std::uint64_t text_hash, const std::string& kind, const std::string& case_path,
                     const std::function<void(BinaryReader&)>& read, CheckpointUse use = CheckpointUse::Resume);

/// A VTK series' entries (time, file) in a checkpoint: a count, then the entries. Reading validates the
/// count against what the checkpoint holds (a damaged one is an InputError, exit 2).
void put_series(BinaryWriter& w, const std::vector<std::pair<double, std::string>>& entries);
std::vector<std::pair<double, std::string>> get_series(BinaryReader& r);

/// Checkpoint cadence: every `every_s` of wall time (checked every 64 steps) and every `every_steps`.
class CheckpointSchedule {
public:
    CheckpointSchedule(double every_s, std::uint64_t every_steps)
        : every_s_(every_s), every_steps_(every_steps), last_(std::chrono::steady_clock::now()) {}
    bool due(std::uint64_t step) const {
        if (every_steps_ > 0 && step % every_steps_ == 0) return true;
        return every_s_ > 0.0 && step % 64 == 0 &&
               std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count() >= every_s_;
    }
    void written() { last_ = std::chrono::steady_clock::now(); }

private:
    double every_s_;
    std::uint64_t every_steps_;
    std::chrono::steady_clock::time_point last_;
};

/// While alive, SIGINT and SIGTERM are noted instead of ending the process; pending() says which came
/// (0: none). The previous handlers come back when it goes.
class SignalGuard {
public:
    SignalGuard();
    ~SignalGuard();
    SignalGuard(const SignalGuard&) = delete;
    SignalGuard& operator=(const SignalGuard&) = delete;
    static int pending();

private:
    void (*old_int_)(int);
    void (*old_term_)(int);
};

}  // namespace crushlab
