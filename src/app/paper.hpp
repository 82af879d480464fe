#pragma once
/// \file `crushlab paper`: the paper's three lab tests on its calibrated gypsum, and report.md beside the
/// paper's tables.
#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "io/run_directory.hpp"

namespace crushlab {

struct PaperOptions {
    std::string out_dir;
    bool quick = false;          ///< small specimens (not comparable with the paper), for smoke tests
    std::uint64_t seed = 0;      ///< genesis seed of the three specimens (0: the cases' own, 1)
    int threads = 0;
    std::string cache_dir;
    ExistingRun existing = ExistingRun::Refuse;
    bool progress = true;
};

/// Writes out_dir/cases/*.toml (what ran), out_dir/{ucs,brazilian,ball_plane}/ and out_dir/report.md.
void paper_command(const PaperOptions& o);

/// The report from the three summaries (keyed by test name) and the reference figures (targets.json);
/// with plots, it links each run's plots/curve.png and plots/cracks.png.
std::string paper_report(const nlohmann::json& summaries, const nlohmann::json& targets, bool quick, bool plots = false);

/// The case text of a paper test ("ucs", "brazilian", "ball_plane"), full size or quick.
std::string paper_case_text(const std::string& test, bool quick, std::uint64_t seed = 0);

}  // namespace crushlab
