// `crushlab paper`'s report over several genesis seeds: each seed's figure and their mean, the deviation
// from the paper taken on the mean, and every run's folder linked.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "session/paper.hpp"
#include "support/command.hpp"

namespace crushlab {
namespace {

/// A complete summary of one test with the figures the report reads.
nlohmann::json summary(const char* test, double figure) {
    nlohmann::json j = {{"test", test}, {"balls", 1000}, {"joints", 4000}, {"steps", 5000}, {"threads", 1},
                        {"time_step_s", 1e-7}, {"wall_seconds", 60.0}, {"ball_steps_per_second", 1e5},
                        {"stop_reason", "post_peak"}, {"closing_speed_m_per_s", 0.1}, {"force_imbalance_to_peak", 0.01},
                        {"specimen", {{"l_over_d", 12.5}}}, {"cracks", {{"tension", 90}, {"shear", 10}}}};
    if (std::string(test) == "ucs") {
        j["ucs_pa"] = figure;
        j["young_modulus_pa"] = 7e9;
        j["poisson_ratio"] = 0.3;
    } else if (std::string(test) == "brazilian") {
        j["tensile_strength_pa"] = figure;
    } else {
        j["peak_force_n"] = figure;
        j["stiffness_n_per_m"] = 8e6;
    }
    return j;
}

PaperSeedRun seed_run(int seed, double ucs, double sigma_t, double peak) {
    return {"seed " + std::to_string(seed), "seed-" + std::to_string(seed) + "/",
            {{"ucs", summary("ucs", ucs)}, {"brazilian", summary("brazilian", sigma_t)}, {"ball_plane", summary("ball_plane", peak)}}};
}

/// The cells of the first markdown row after `from` that starts with "| name |".
std::vector<std::string> row_cells(const std::string& report, const std::string& from, const std::string& name) {
    const auto section = report.find(from);
    const auto at = report.find("| " + name + " |", section);
    if (section == std::string::npos || at == std::string::npos) return {};
    const std::string line = report.substr(at, report.find('\n', at) - at);
    std::vector<std::string> cells;
    std::stringstream s(line.substr(1));
    for (std::string cell; std::getline(s, cell, '|');) cells.push_back(cell.substr(1, cell.size() - 2));
    return cells;
}

nlohmann::json targets() {
    return nlohmann::json::parse(test::slurp(std::string(CRUSHLAB_SOURCE_DIR) + "/data/reference/targets.json"));
}

TEST(PaperReport, SeveralSeedsGiveEachSeedsFigureTheirMeanAndTheMeansDeviation) {
    const std::string r = paper_report({seed_run(1, 40e6, 2.0e6, 7000.0), seed_run(2, 44e6, 2.4e6, 7400.0)}, targets(),
                                       false, true);
    // Table 4: UCS 40 and 44 MPa, mean 42 MPa, against the paper's 40.97 MPa: +2.5 %.
    const auto ucs = row_cells(r, "## Table 4", "UCS");
    ASSERT_EQ(ucs.size(), 6u) << r;
    EXPECT_EQ(ucs[1], "40.97 MPa");
    EXPECT_EQ(ucs[2], "40 MPa");
    EXPECT_EQ(ucs[3], "44 MPa");
    EXPECT_EQ(ucs[4], "42 MPa");
    EXPECT_EQ(ucs[5], "+2.5 %");
    // σ_t 2.0 and 2.4 MPa: mean 2.2 MPa, against 2.87 MPa: −23.3 %.
    const auto sigma_t = row_cells(r, "## Table 4", "tensile strength σ_t (Brazilian)");
    ASSERT_EQ(sigma_t.size(), 6u);
    EXPECT_EQ(sigma_t[4], "2.2 MPa");
    EXPECT_EQ(sigma_t[5], "-23.3 %");
    // The ball–plane peak 7.0 and 7.4 kN: mean 7.2 kN, against the paper's 6.989 kN: +3.0 %.
    const auto peak = row_cells(r, "## Ball–plane", "peak force");
    ASSERT_EQ(peak.size(), 7u);
    EXPECT_EQ(peak[5], "7.2 kN");
    EXPECT_EQ(peak[6], "+3.0 %");
    // Every run is listed, and its plots are linked in its seed's folder.
    for (const char* name : {"| ucs, seed 1 |", "| brazilian, seed 2 |", "| ball_plane, seed 2 |"})
        EXPECT_NE(r.find(name), std::string::npos) << name;
    EXPECT_NE(r.find("](seed-2/ball_plane/plots/curve.png)"), std::string::npos);
    EXPECT_NE(r.find("](seed-1/ucs/plots/sections.png)"), std::string::npos);
}

TEST(PaperReport, OneSeedKeepsOneValueColumn) {
    const PaperSeedRun run = seed_run(1, 40e6, 2.0e6, 7000.0);
    const std::string r = paper_report(run.summaries, targets(), false, true);
    const auto ucs = row_cells(r, "## Table 4", "UCS");
    ASSERT_EQ(ucs.size(), 4u) << r;
    EXPECT_EQ(ucs[2], "40 MPa");
    EXPECT_EQ(ucs[3], "-2.4 %");
    EXPECT_NE(r.find("](ball_plane/plots/curve.png)"), std::string::npos);
}

TEST(PaperReport, SaysWhichModelRan) {
    PaperSeedRun run = seed_run(1, 40e6, 2.0e6, 7000.0);
    const std::string flat = paper_report(run.summaries, targets(), false, false);
    EXPECT_NE(flat.find("on its calibrated gypsum"), std::string::npos);
    EXPECT_NE(flat.find("Material: the paper's Table 3"), std::string::npos);
    for (const char* test : {"ucs", "brazilian", "ball_plane"}) run.summaries[test]["bonded_model"] = "parallel_bond";
    const std::string bonded = paper_report(run.summaries, targets(), false, false);
    EXPECT_NE(bonded.find("on a parallel-bonded gypsum"), std::string::npos) << bonded.substr(0, 400);
    EXPECT_NE(bonded.find("Material: parallel bonds"), std::string::npos);
    EXPECT_EQ(bonded.find("Table 3 (E* 8 GPa"), std::string::npos);
}

// The full-size ball–plane case is the example's; the quick sphere keeps 0.05 m/s, the speed at which its
// force imbalance reaches its floor (docs/validation.md), a fifth of the full-size case's steps.
TEST(PaperCases, TheQuickSphereKeepsItsOwnSpeed) {
    const std::string example = test::slurp(std::string(CRUSHLAB_SOURCE_DIR) + "/examples/gypsum/ball_plane.toml");
    const auto line = [](const std::string& text) {
        const auto at = text.find("\nclosing_speed_m_per_s = ");
        return at == std::string::npos ? std::string() : text.substr(at + 1, text.find('\n', at + 1) - at - 1);
    };
    ASSERT_FALSE(line(example).empty());
    EXPECT_EQ(line(paper_case_text("ball_plane", false)), line(example));
    EXPECT_EQ(line(paper_case_text("ball_plane", true)), "closing_speed_m_per_s = 0.05");
    EXPECT_EQ(line(paper_case_text("ucs", true)), line(paper_case_text("ucs", false)));
}

class PaperResume : public test::FolderTest {
protected:
    PaperResume() : FolderTest("crushlab_paper_resume_") {}
};

// A published report's folder (summaries and plots only, as docs/paper/ keeps them): --resume runs nothing,
// writes the report from the kept summaries and links the kept plots.
TEST_F(PaperResume, APublishedFolderKeepsItsRunsAndTheirPlots) {
    namespace fs = std::filesystem;
    const fs::path out = dir_ / "out";
    const PaperSeedRun run = seed_run(1, 40e6, 2.0e6, 7000.0);
    for (const char* name : {"ucs", "brazilian", "ball_plane"}) {
        fs::create_directories(out / name / "plots");
        nlohmann::json s = run.summaries[name];
        s["status"] = "complete";
        std::ofstream(out / name / "summary.json") << s.dump(2);
        std::ofstream(out / name / "plots" / "curve.png") << "png";
    }
    const test::Result r = test::crushlab("paper --quick --resume --quiet --out " + out.string(), dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string report = test::slurp(out / "report.md");
    EXPECT_EQ(row_cells(report, "## Table 4", "UCS").at(2), "40 MPa") << report;
    EXPECT_NE(report.find("](ucs/plots/curve.png)"), std::string::npos) << report;
    EXPECT_FALSE(fs::exists(out / "ucs" / "history.csv"));  // nothing ran
    // Without a kept run's plots the report has none.
    fs::remove(out / "brazilian" / "plots" / "curve.png");
    ASSERT_EQ(test::crushlab("paper --quick --resume --quiet --out " + out.string(), dir_).status, 0);
    EXPECT_EQ(test::slurp(out / "report.md").find("plots/curve.png"), std::string::npos);
}

}  // namespace
}  // namespace crushlab
