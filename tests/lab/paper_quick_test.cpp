// `crushlab paper --quick`: the three tests on small specimens and a report with every field filled
// (slow tier: about 4 minutes on two cores).
#include <unistd.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "support/command.hpp"

namespace {

using crushlab::test::slurp;

namespace fs = std::filesystem;


/// The cells of the markdown table row that starts with "| name |".
std::vector<std::string> row_cells(const std::string& report, const std::string& name) {
    const auto at = report.find("| " + name + " |");
    if (at == std::string::npos) return {};
    const std::string line = report.substr(at, report.find('\n', at) - at);
    std::vector<std::string> cells;
    std::stringstream s(line.substr(1));
    for (std::string cell; std::getline(s, cell, '|');) cells.push_back(cell.substr(1, cell.size() - 2));
    return cells;
}

TEST(Paper, QuickRunWritesAReportWithEveryFieldFilled) {
    const fs::path dir = fs::temp_directory_path() / ("crushlab_paper_quick_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const std::string cmd = std::string(CRUSHLAB_EXE) + " paper --quick --seed 2 --quiet --out " + (dir / "out").string() +
                            " --cache " + (dir / "cache").string() + " 2>" + (dir.string() + ".err");
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << slurp(dir.string() + ".err");
    const std::map<std::string, std::vector<std::string>> keys = {
        {"ucs", {"ucs_pa", "young_modulus_pa", "young_modulus_tangent_pa", "poisson_ratio", "poisson_ratio_chord",
                 "young_modulus_platens_pa", "axial_strain_at_peak"}},
        {"brazilian", {"tensile_strength_pa", "peak_force_n"}},
        {"ball_plane", {"peak_force_n", "stiffness_n_per_m", "secant_stiffness_n_per_m", "initial_stiffness_n_per_m",
                        "displacement_at_peak_m", "hertz_young_modulus_pa", "hertz_force_at_peak_displacement_n",
                        "first_crack_force_n", "crack_onset_1pct_force_n", "crack_onset_10pct_force_n"}}};
    for (const auto& [test, names] : keys) {
        const nlohmann::json s = nlohmann::json::parse(slurp(dir / "out" / test / "summary.json"));
        EXPECT_EQ(s["test"], test);
        EXPECT_EQ(s["status"], "complete");
        for (const char* k : {"balls", "joints", "steps", "time_step_s", "wall_seconds", "ball_steps_per_second", "threads"})
            EXPECT_GT(s[k].get<double>(), 0.0) << test << "." << k;
        EXPECT_GT(s["cracks"]["tension"].get<double>() + s["cracks"]["shear"].get<double>(), 0.0) << test;
        for (const std::string& k : names) EXPECT_GT(s[k].get<double>(), 0.0) << test << "." << k;
        EXPECT_FALSE(s["crushlab_version"].get<std::string>().empty());
        EXPECT_EQ(s["specimen"]["seed"].get<int>(), 2) << test;  // --seed reaches every genesis
        EXPECT_GT(fs::file_size(dir / "out" / test / "plots" / "curve.png"), 1000u) << test;
    }
    // The ball–plane Hertz curve takes the UCS run's own E and ν.
    const nlohmann::json ucs = nlohmann::json::parse(slurp(dir / "out" / "ucs" / "summary.json"));
    const nlohmann::json bp = nlohmann::json::parse(slurp(dir / "out" / "ball_plane" / "summary.json"));
    EXPECT_NEAR(bp["hertz_young_modulus_pa"].get<double>() / ucs["young_modulus_pa"].get<double>(), 1.0, 1e-5);
    EXPECT_NEAR(bp["hertz_poisson_ratio"].get<double>(), ucs["poisson_ratio"].get<double>(), 1e-4);
    EXPECT_TRUE(bp.contains("bonded_cone"));
    const std::string report = slurp(dir / "out" / "report.md");
    EXPECT_NE(report.find("QUICK RUN"), std::string::npos);
    EXPECT_NE(report.find("](ball_plane/plots/curve.png)"), std::string::npos);
    EXPECT_NE(report.find("Fragments at the end: "), std::string::npos);
    EXPECT_NE(report.find("Where the time went"), std::string::npos);
    for (const char* test : {"| ucs | ", "| brazilian | ", "| ball_plane | "})  // the run table's row and the time's
        EXPECT_NE(report.find(test, report.find(test) + 1), std::string::npos) << test;
    for (const char* bad : {"nan", "inf"}) EXPECT_EQ(report.find(bad), std::string::npos) << bad;
    for (const char* name : {"UCS", "Young's modulus E", "Poisson's ratio ν", "tensile strength σ_t"}) {
        const auto cells = row_cells(report.substr(report.find("## Table 1")), name);
        ASSERT_EQ(cells.size(), 4u) << name;
        EXPECT_FALSE(cells[2].empty() || cells[3].empty()) << name;
    }
    for (const char* name : {"peak force", "main-stage stiffness (30–80 % of peak)", "displacement at peak",
                             "force at 10 % of the cracks at peak"}) {
        const auto cells = row_cells(report, name);
        ASSERT_EQ(cells.size(), 5u) << name;
        EXPECT_NE(cells[3], "—") << name;
    }
    fs::remove_all(dir);
}

}  // namespace
