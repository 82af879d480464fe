#pragma once
/// \file The breakage analysis of a lab-test run directory, from its files only (docs/lab-tests.md,
/// "Breakage analysis"): crack statistics and crack_history.csv from cracks.csv, the fragments and (ball–
/// plane) the cone core from the final snapshot (snapshots/balls_final.csv, snapshots/joints_final.csv and
/// the plate recorded with it). A run does this when it ends; `crushlab analyze RUN_DIR` does it again.
#include <cstdint>
#include <string>
#include <vector>

#include <map>

#include <nlohmann/json_fwd.hpp>

#include "analysis/cone_core.hpp"
#include "contact/flat_joint.hpp"
#include "model/ball_store.hpp"

namespace crushlab {

/// The cone core grows into balls whose velocity differs from the plate's by less than this × its speed.
inline constexpr double kConeVelocityFraction = 0.25;

/// A snapshot's state as read back from snapshots/balls_<label>.csv and joints_<label>.csv: the balls
/// (positions, radii, masses, velocities), the joints (ball indices, bonded elements) and the whole ones.
struct SnapshotState {
    BallStore balls;
    JointTable joints;
    std::map<std::uint64_t, std::uint32_t> index;  ///< ball id → index
    std::vector<std::pair<std::uint32_t, std::uint32_t>> intact;
};
SnapshotState load_snapshot_state(const std::string& dir, const std::string& label);

/// The cone core of a snapshot (its entry in summary.json's outputs.snapshots, with the plates), from its
/// files and the cracks up to its step.
ConeCore cone_core_from_files(const std::string& dir, const nlohmann::json& snapshot);

struct RunAnalysis {
    std::vector<std::int32_t> ball_fragment;  ///< per ball of balls_final.csv (in its order)
    std::vector<std::int32_t> cone_core;      ///< per ball of balls_failure.csv: 1 in the cone core (empty: none)
};

/// Writes crack_history.csv, fragments.csv and (ball–plane) cone_core.csv into dir (rename-atomic) and sets
/// summary's crack_statistics, fragments and cone_core objects. Throws InputError naming a missing or
/// malformed input file.
RunAnalysis analyze_run_directory(const std::string& dir, nlohmann::json& summary);

/// `crushlab analyze RUN_DIR`: the analysis again, summary.json rewritten (only those objects replaced),
/// and the plots of tools/plot_lab.py.
void analyze_command(const std::string& dir, bool progress);

/// Runs tools/<script_name> with args under /usr/bin/python3 (matplotlib); false when the source tree's
/// script or the interpreter is missing or it failed.
bool run_plot_script(const std::string& script_name, const std::vector<std::string>& args, bool progress);

/// Runs tools/plot_lab.py on the run directories (matplotlib under /usr/bin/python3); false when the
/// script or matplotlib is missing or it failed.
bool plot_lab_runs(const std::vector<std::string>& dirs, bool progress);

}  // namespace crushlab
