// A carved shape's genesis stopped in the packing of its box and resumed builds the specimen an uninterrupted
// one builds, bit for bit (docs/genesis.md, "Interrupted genesis"; the box of even a small carved sphere
// holds thousands of balls, hence the slow tier).
#include "genesis/genesis.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "core/binary_archive.hpp"
#include "core/parallel.hpp"
#include "io/specimen_file.hpp"

namespace crushlab {
namespace {

TEST(GenesisCheckpoint, ACarvedShapeResumesInItsBoxPacking) {
    set_thread_count(2);
    GenesisSpec spec;
    spec.vessel.shape = VesselSpec::Shape::Sphere;
    spec.vessel.diameter_m = 0.008;
    spec.vessel.carved = true;
    spec.flat_joint.effective_modulus_pa = 8e9;
    spec.flat_joint.stiffness_ratio = 3.0;
    spec.flat_joint.installation_gap_m = 2e-4;
    Specimen reference = run_genesis(spec);
    reference.report.wall_time_s = 0.0;

    std::string state;
    GenesisControl stop;
    stop.stop = [](std::uint64_t step) { return step >= 3000; };
    stop.save = [&](const BinaryWriter& w, std::uint64_t) { state = w.bytes; };
    ASSERT_FALSE(run_genesis(spec, {}, stop).has_value());
    ASSERT_FALSE(state.empty());

    BinaryReader r(state, 0, state.size(), "state", "is not a genesis state");
    GenesisControl resume;
    resume.resume = &r;
    std::optional<Specimen> again = run_genesis(spec, {}, resume);
    ASSERT_TRUE(again.has_value());
    again->report.wall_time_s = 0.0;
    EXPECT_EQ(specimen_bytes(*again), specimen_bytes(reference));
}

}  // namespace
}  // namespace crushlab
