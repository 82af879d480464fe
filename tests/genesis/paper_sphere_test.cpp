// Slow: the paper's 50 mm gypsum sphere (examples/gypsum/sphere.toml) — its L/d, and the
// homogeneity and isotropy of its interior (procedures.md §1.7).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/parallel.hpp"
#include "io/genesis_case.hpp"

namespace crushlab {
namespace {

TEST(PaperSphere, LOverDAndAnIsotropicHomogeneousInterior) {
    set_thread_count(0);
    const GenesisSpec spec = load_genesis_case(std::string(CRUSHLAB_SOURCE_DIR) + "/examples/gypsum/sphere.toml");
    const Specimen s = run_genesis(spec);
    const GenesisReport& r = s.report;
    RecordProperty("balls", static_cast<int>(r.balls));
    EXPECT_NEAR(r.l_over_d, 38.5, 2.0);  // the paper's L/d with d = 1.0–1.6 mm
    ASSERT_GE(r.shell_porosity.size(), 4u);
    ASSERT_GE(r.layer_porosity.size(), 4u);
    for (double p : r.shell_porosity) EXPECT_NEAR(p / r.interior_porosity, 1.0, 0.03) << "shell";
    for (double p : r.layer_porosity) EXPECT_NEAR(p / r.interior_porosity, 1.0, 0.03) << "layer";
    EXPECT_LT(r.fabric_anisotropy, 0.02);  // largest eigenvalue of <n n> − 1/3
    EXPECT_EQ(r.escaped, 0u);
    EXPECT_NEAR(r.packing_pressure_pa / spec.material_pressure_pa, 1.0, 0.01);
}

}  // namespace
}  // namespace crushlab
