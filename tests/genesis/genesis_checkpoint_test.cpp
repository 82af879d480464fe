// An interrupted genesis (docs/genesis.md, "Interrupted genesis"): stopped at a boundary of the packing and
// resumed from the state it saved there, it builds the specimen an uninterrupted genesis builds, bit for bit,
// at every stage of the packing, twice over and on another thread count (a carved shape: the slow tier's
// genesis_checkpoint_slow_test.cpp); the file layer continues a checkpoint of its own spec only and removes
// it once the specimen is written.
#include "genesis/genesis.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/binary_archive.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "io/run_directory.hpp"
#include "io/specimen_cache.hpp"
#include "io/specimen_file.hpp"
#include "support/paper_material.hpp"

namespace crushlab {
namespace {

GenesisSpec small_sphere(double diameter_m = 0.010, std::uint64_t seed = 1) {
    GenesisSpec s;
    s.vessel.shape = VesselSpec::Shape::Sphere;
    s.vessel.diameter_m = diameter_m;
    s.seed = seed;
    s.flat_joint = test::paper_flat_joint();
    s.flat_joint.seed = seed;
    return s;
}

/// The specimen's file bytes with its wall time, the one field allowed to differ, set to zero.
std::string bits(Specimen s) {
    s.report.wall_time_s = 0.0;
    return specimen_bytes(s);
}

/// A saved state: its bytes, the step it was saved at and its stage (the byte after the format's u32).
struct Saved {
    std::string bytes;
    std::uint64_t step = 0;
    int phase = 0;
};

Saved saved(const BinaryWriter& w, std::uint64_t step) {
    Saved s{w.bytes, step, 0};
    BinaryReader r(s.bytes, 0, s.bytes.size(), "state", "is not a genesis state");
    r.get<std::uint32_t>();
    s.phase = r.get<std::uint8_t>();
    return s;
}

/// Genesis stopped at the first boundary at or after `stop_at`, from `resume` if given: the state it saved.
Saved stopped(const GenesisSpec& spec, std::uint64_t stop_at, const Saved* resume = nullptr) {
    Saved out;
    GenesisControl c;
    c.stop = [&](std::uint64_t step) { return step >= stop_at; };
    c.save = [&](const BinaryWriter& w, std::uint64_t step) { out = saved(w, step); };
    std::optional<BinaryReader> r;
    if (resume) r.emplace(resume->bytes, 0, resume->bytes.size(), "state", "is not a genesis state");
    c.resume = r ? &*r : nullptr;
    EXPECT_FALSE(run_genesis(spec, {}, c).has_value());
    return out;
}

/// Genesis resumed from a saved state and run to the end; says whether it said it resumed.
Specimen resumed(const GenesisSpec& spec, const Saved& from, bool& said_resume) {
    BinaryReader r(from.bytes, 0, from.bytes.size(), "state", "is not a genesis state");
    GenesisControl c;
    c.resume = &r;
    said_resume = false;
    std::optional<Specimen> s = run_genesis(spec, [&](const std::string& stage, const std::string&) {
        said_resume = said_resume || stage == "resume";
    }, c);
    EXPECT_TRUE(s.has_value());
    return std::move(*s);
}

TEST(GenesisCheckpoint, EveryStageOfThePackingResumesToTheSameBits) {
    set_thread_count(2);
    // A stricter equilibrium than the default makes this sphere settle at the target pressure as well.
    GenesisSpec spec = small_sphere();
    spec.equilibrium_ratio = 3e-3;
    const std::string reference = bits(run_genesis(spec));
    // Every boundary, saved (a checkpoint due at each): the stages and steps there are.
    std::vector<Saved> all;
    GenesisControl every;
    every.checkpoint_every_s = 1e-12;
    every.save = [&](const BinaryWriter& w, std::uint64_t step) { all.push_back(saved(w, step)); };
    ASSERT_EQ(bits(*run_genesis(spec, {}, every)), reference);  // saving changes nothing
    std::map<int, std::vector<std::uint64_t>> steps_by_phase;
    for (const Saved& s : all) steps_by_phase[s.phase].push_back(s.step);
    // Packing (1), the first relaxation (2), radius scaling (3) and settling at the target (4) all happen here.
    ASSERT_EQ(steps_by_phase.size(), 4u);
    for (const auto& [phase, steps] : steps_by_phase) {
        // A boundary in the middle of the stage.
        const std::uint64_t at = steps[steps.size() / 2];
        const Saved s = stopped(spec, at);
        EXPECT_EQ(s.step, at);
        EXPECT_EQ(s.phase, phase);
        bool said = false;
        EXPECT_EQ(bits(resumed(spec, s, said)), reference) << "stage " << phase << ", step " << at;
        EXPECT_TRUE(said);
    }
    // Stopped twice (the second time from the first's state) and finished on one thread.
    const Saved first = stopped(spec, steps_by_phase[2].front());
    const Saved second = stopped(spec, steps_by_phase[3].back(), &first);
    EXPECT_EQ(second.phase, 3);
    set_thread_count(1);
    bool said = false;
    EXPECT_EQ(bits(resumed(spec, second, said)), reference);
}

TEST(GenesisCheckpoint, AStateThatDoesNotFitIsRefused) {
    set_thread_count(2);
    const GenesisSpec spec = small_sphere();
    const Saved s = stopped(spec, 2000);
    bool said = false;
    // Another sphere's cloud has another number of balls.
    EXPECT_THROW(resumed(small_sphere(0.012), s, said), InputError);
    // An imported packing is not packed, so it has no state to resume.
    GenesisSpec imported = spec;
    imported.vessel.shape = VesselSpec::Shape::Box;
    imported.vessel.box_size_m = {0.02, 0.02, 0.02};
    imported.imported = {{0.0, 0.0, 0.0, 0.5e-3}, {1.0e-3, 0.0, 0.0, 0.5e-3}};
    EXPECT_THROW(resumed(imported, s, said), InputError);
}

TEST(GenesisCheckpoint, TheFileLayerContinuesItsOwnSpecsCheckpointAndRemovesItWhenDone) {
    set_thread_count(2);
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("crushlab_genesis_checkpoint_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const std::string checkpoint = (dir / "a.genesis.clc").string(), specimen = (dir / "a.clb").string();
    const GenesisSpec spec = small_sphere(), other = small_sphere(0.010, 2);
    const std::string reference = bits(run_genesis(spec)), other_reference = bits(run_genesis(other));

    GenesisCheckpoints stop_at_4000;
    stop_at_4000.stop = [](std::uint64_t step) { return step >= 4000; };
    try {
        build_specimen_file(spec, specimen, checkpoint, {}, stop_at_4000);
        ADD_FAILURE() << "the genesis was not stopped";
    } catch (const GenesisInterrupted& e) {
        EXPECT_EQ(e.path, checkpoint);
        EXPECT_GE(e.step, 4000u);
    }
    EXPECT_TRUE(fs::exists(checkpoint));
    EXPECT_FALSE(fs::exists(specimen));

    // Another spec finds it, says so and starts afresh; its own stop leaves its own checkpoint there.
    std::vector<std::string> stages;
    const GenesisProgress note = [&](const std::string& stage, const std::string&) { stages.push_back(stage); };
    try {
        build_specimen_file(other, specimen, checkpoint, note, stop_at_4000);
        ADD_FAILURE() << "the genesis was not stopped";
    } catch (const GenesisInterrupted&) {
    }
    ASSERT_FALSE(stages.empty());
    EXPECT_EQ(stages.front(), "restart");
    // ... which the other spec continues, bit for bit, and removes once its specimen is written.
    stages.clear();
    EXPECT_EQ(bits(build_specimen_file(other, specimen, checkpoint, note)), other_reference);
    EXPECT_EQ(stages.front(), "resume");
    EXPECT_FALSE(fs::exists(checkpoint));
    EXPECT_EQ(bits(read_specimen(specimen)), other_reference);

    // A damaged checkpoint is said and set aside.
    write_file_atomic(checkpoint, "not a checkpoint");
    stages.clear();
    EXPECT_EQ(bits(build_specimen_file(spec, specimen, checkpoint, note)), reference);
    EXPECT_EQ(stages.front(), "restart");
    EXPECT_FALSE(fs::exists(checkpoint));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace crushlab
