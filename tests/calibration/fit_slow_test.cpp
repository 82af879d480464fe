// The automatic fit on small real specimens: two micro-parameters (E*, c) to two macro-properties of the
// UCS test (E, UCS), ending within tolerance after a bounded number of runs. Slow tier: a minute or two.
#include <unistd.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/command.hpp"

namespace {

namespace fs = std::filesystem;

TEST(FitSlow, FitsTwoParametersOfSmallUcsSpecimensWithinABoundedNumberOfRuns) {
    const fs::path dir = fs::temp_directory_path() / ("crushlab_fit_slow_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // With Table 3 the 16 x 32 mm quick cylinder gives E 6.5 GPa (secant at 50 %, measurement spheres) and UCS
    // 40 MPa; ask the 8 x 16 mm one for softer and weaker, within the design's E* levels.
    std::ofstream(dir / "fit.toml") << R"(title = "fit two parameters"
[design]
tests = ["ucs"]
[specimen]
ucs_diameter_m = 0.008
ucs_height_m = 0.016
[[factor]]
key = "flat_joint.effective_modulus_pa"
levels = [6e9, 8e9, 10e9]
[[factor]]
key = "flat_joint.bond_cohesion_pa"
levels = [18e6, 23e6, 28e6]
[targets]
young_modulus_pa = 5.2e9
ucs_pa = 33.0e6
young_modulus_tolerance = 0.03
ucs_tolerance = 0.03
[fit]
max_runs = 10
confirm_seeds = [1]
)";
    const auto r = crushlab::test::crushlab("fit " + (dir / "fit.toml").string() + " --out " + (dir / "out").string() + " --cache " +
                                                (dir / "cache").string(), dir);
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(crushlab::test::slurp(dir / "out" / "fit.json"));
    EXPECT_EQ(j["status"], "fitted");
    EXPECT_LE(j["simulations"].get<int>(), 12);
    const auto& e = j["responses"]["young_modulus_pa"];
    const auto& u = j["responses"]["ucs_pa"];
    EXPECT_NEAR(e["seed_mean"].get<double>(), 5.2e9, 0.03 * 5.2e9);
    EXPECT_NEAR(u["seed_mean"].get<double>(), 33.0e6, 0.03 * 33.0e6);
    // The material moved the way the physics says: softer joints for a softer rock, less cohesion for a weaker one.
    EXPECT_LT(j["parameters"]["flat_joint.effective_modulus_pa"]["fitted"].get<double>(), 8e9);
    EXPECT_LT(j["parameters"]["flat_joint.bond_cohesion_pa"]["fitted"].get<double>(), 23e6);
    fs::remove_all(dir);
}

}  // namespace
