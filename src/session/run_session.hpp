#pragma once
/// \file One run in its directory (docs/reliability.md): the lock, how it begins (fresh, resumed from its
/// checkpoint, or complete already), the wall time over all its processes, the checkpoint schedule,
/// SIGINT/SIGTERM between steps, the status summaries and the atomic summary.json at the end. Plain runs
/// (`run_case`) and lab runs (`run_lab`, and through it calibration points and `paper`) go through it; each
/// supplies its checkpoint's payload and its summary.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "session/checkpoint.hpp"

namespace crushlab {

/// Thrown between steps after a SIGINT or SIGTERM, once the checkpoint and an "interrupted" summary.json
/// are written; the command line turns it into exit status 128 + signal. Signal 0: the run reached the
/// step it was asked to stop at (SessionSpec::stop_at_step; a "stopped" summary), exit status 0.
/// `what` and `kept` say what stopped and what was kept where the defaults ("interrupted at step N",
/// "checkpoint written") would not (a genesis).
struct RunInterrupted : std::runtime_error {
    RunInterrupted(int sig, std::uint64_t at_step, const std::string& what = "", std::string what_was_kept = "checkpoint written")
        : std::runtime_error(what.empty() ? (sig == 0 ? "stopped at step " : "interrupted at step ") + std::to_string(at_step) : what),
          signal(sig), step(at_step), kept(std::move(what_was_kept)) {}
    int signal;
    std::uint64_t step;
    std::string kept;
};

/// Thrown by a run when the physics went wrong (LabTest::fault); "failed" summary.json written. The
/// command line turns it into exit status 3.
struct PhysicsFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// What a session needs to know of its run.
struct SessionSpec {
    std::string out_dir;
    ExistingRun existing = ExistingRun::Refuse;
    bool progress = true;                       ///< say on stderr how the run begins
    std::string kind;                           ///< the checkpoint's kind: "run" or "lab"
    std::uint64_t text_hash = 0;                ///< the case text's hash (a checkpoint of another text is refused)
    std::string case_path;
    double checkpoint_every_s = 300.0;          ///< wall-time cadence (0: none)
    std::uint64_t checkpoint_every_steps = 0;   ///< step cadence (0: none)
    /// Fields every status summary carries besides status, reason, step, time and wall time, e.g. {"case", …}.
    std::vector<std::pair<std::string, std::string>> identity;
    /// Checkpoint and stop once this step is done, as an interruption would (0: never; `run --stop-at-step`).
    std::uint64_t stop_at_step = 0;
};

class RunSession {
public:
    /// Takes the directory's lock (a second process on it waits) and decides how the run begins; nothing is
    /// written yet. An occupied directory is refused (InputError) unless the spec replaces or resumes it.
    explicit RunSession(SessionSpec spec);
    ~RunSession();
    RunSession(const RunSession&) = delete;
    RunSession& operator=(const RunSession&) = delete;

    bool complete() const { return begin_ == RunStart::Complete; }  ///< nothing to do (--resume of a complete run)
    bool resuming() const { return begin_ == RunStart::Resume; }
    const std::filesystem::path& dir() const { return dir_; }
    std::filesystem::path path(const std::string& name) const { return dir_ / name; }

    /// Readies the directory: when resuming, hands the checkpoint's payload to restore (which must read it
    /// all and returns the wall seconds the run had run before); else empties it. Then makes the
    /// sub-folders, removes a summary left by an earlier process, and starts noting SIGINT and SIGTERM.
    void open(const std::function<double(BinaryReader&)>& restore, const std::vector<std::string>& folders);

    double elapsed_s() const;  ///< the run's wall time, its earlier processes included
    double earlier_s() const { return earlier_s_; }  ///< the part before this process

    using Payload = std::function<void(BinaryWriter&)>;
    /// Between two steps: after a SIGINT or SIGTERM writes the checkpoint (payload) and an "interrupted"
    /// summary and throws RunInterrupted; at the spec's stop_at_step likewise, with a "stopped" summary and
    /// signal 0; writes the checkpoint when the schedule says so. Returns the seconds
    /// spent writing a checkpoint (0 when none was written).
    double between_steps(std::uint64_t step, double time_s, const Payload& payload);
    /// At or past the spec's stop_at_step: writes the checkpoint and a "stopped" summary and throws
    /// RunInterrupted with signal 0 (between_steps calls it; a resumed run, before its first step).
    void stop_if_reached(std::uint64_t step, double time_s, const Payload& payload);
    /// summary.json with a status ("interrupted", "failed") and its reason, the identity, step and times.
    void write_status(const std::string& status, const std::string& reason, std::uint64_t step, double time_s);
    /// The run is complete: summary.json written atomically, the checkpoint removed.
    void finish(const nlohmann::json& summary);

private:
    void write_checkpoint(const Payload& payload);

    SessionSpec spec_;
    std::filesystem::path dir_;
    RunDirectoryLock lock_;
    RunStart begin_;
    CheckpointSchedule schedule_;
    std::optional<SignalGuard> signals_;
    double earlier_s_ = 0.0;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace crushlab
