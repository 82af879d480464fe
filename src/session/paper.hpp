#pragma once
/// \file `crushlab paper`: the paper's three lab tests on its calibrated gypsum, and report.md beside the
/// paper's tables.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "session/calibrate.hpp"
#include "io/run_directory.hpp"

namespace crushlab {

struct PaperOptions {
    std::string out_dir;
    bool quick = false;          ///< small specimens (not comparable with the paper), for smoke tests
    /// Genesis seeds of the three specimens (none: the cases' own, 1). With several, each seed's runs go to
    /// out_dir/seed-N/ and out_dir/report.md covers them all.
    std::vector<std::uint64_t> seeds;
    int threads = 0;
    std::string cache_dir;
    ExistingRun existing = ExistingRun::Refuse;
    bool progress = true;
    /// local: the three runs in this process; slurm: as job array tasks (docs/calibration.md, "Running on a cluster")
    ExecutorOptions executor;
    /// A material file ([flat_joint], or [parallel_bond] with [linear]) in place of the paper's Table 3 in
    /// all three cases (e.g. examples/gypsum/parallel_bond.toml); empty: the paper's.
    std::string material_file;
};

/// Writes out_dir/cases/*.toml (what ran), out_dir/{ucs,brazilian,ball_plane}/ and out_dir/report.md; with
/// several seeds, those of each seed in out_dir/seed-N/ and out_dir/report.md over all of them.
void paper_command(const PaperOptions& o);

/// One genesis seed's three summaries (keyed by test name), as a multi-seed report names and links them.
struct PaperSeedRun {
    std::string label;        ///< "seed 2"
    std::string prefix;       ///< its folder under the report's, "seed-2/" ("" for a one-seed report)
    nlohmann::json summaries;
};

/// The report from the three summaries (keyed by test name) and the reference figures (targets.json);
/// with plots, it links each run's plots/curve.png and plots/cracks.png.
std::string paper_report(const nlohmann::json& summaries, const nlohmann::json& targets, bool quick, bool plots = false);
/// The same over several seeds: each figure per seed and as their mean; deviations are the mean's.
std::string paper_report(const std::vector<PaperSeedRun>& runs, const nlohmann::json& targets, bool quick, bool plots = false);

/// The case text of a paper test ("ucs", "brazilian", "ball_plane"), full size or quick.
std::string paper_case_text(const std::string& test, bool quick, std::uint64_t seed = 0);

}  // namespace crushlab
