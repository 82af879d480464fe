// Lab-test case files: every key validated with file, line and key in the message; the paper's cases
// carry the material of Table 3; the specimen cache key follows the genesis inputs only.
#include <unistd.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>

#include "core/error.hpp"
#include "io/lab_case.hpp"
#include "io/run_directory.hpp"
#include "io/specimen_cache.hpp"
#include "support/paper_material.hpp"

namespace crushlab {
namespace {

const std::string kGenesis = std::string(R"(
[genesis]
vessel = "sphere"
diameter_m = 0.02
ball_diameter_min_m = 1.0e-3
ball_diameter_max_m = 1.6e-3
bulk_density_kg_per_m3 = 2650.0
seed = 3

)") + test::kPaperFlatJointToml;

/// The InputError message of parsing text, or "" when it parses.
std::string error_of(const std::string& text) {
    try {
        parse_lab_case(text, "case.toml");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(LabCase, ReadsABallPlaneCaseWithDefaults) {
    const LabCase c = parse_lab_case("[test]\nkind = \"ball_plane\"\n" + kGenesis, "case.toml");
    EXPECT_EQ(c.test.kind, LabTestKind::BallPlane);
    EXPECT_DOUBLE_EQ(c.test.speed_m_per_s, default_closing_speed(LabTestKind::BallPlane));
    EXPECT_DOUBLE_EQ(c.test.stop_fraction, 0.3);
    ASSERT_EQ(c.test.force_levels_n.size(), 3u);
    EXPECT_DOUBLE_EQ(c.test.force_levels_n[1], 4089.2);  // the paper's second snapshot force
    EXPECT_DOUBLE_EQ(c.settings.damping, 0.7);
    ASSERT_TRUE(c.genesis.has_value());
    EXPECT_DOUBLE_EQ(c.genesis->flat_joint.bond_cohesion_pa, 23e6);
    EXPECT_EQ(c.genesis->seed, 3u);
}

TEST(LabCase, BadKeysNameFileLineAndKey) {
    EXPECT_NE(error_of("[test]\nkind = \"triaxial\"\n" + kGenesis).find("case.toml:2: key 'test.kind'"), std::string::npos)
        << error_of("[test]\nkind = \"triaxial\"\n" + kGenesis);
    EXPECT_NE(error_of("[test]\nkind = \"ucs\"\nforce_levels_n = [1.0]\n" + kGenesis).find("test.force_levels_n"),
              std::string::npos);
    EXPECT_NE(error_of("[test]\nkind = \"ball_plane\"\nclosing_speed_m_per_s = -1\n" + kGenesis).find("closing_speed_m_per_s"),
              std::string::npos);
    EXPECT_NE(error_of("[test]\nkind = \"ball_plane\"\nspeed = 1\n" + kGenesis).find("test.speed"), std::string::npos);
    EXPECT_NE(error_of("[test]\nkind = \"ball_plane\"\n").find("genesis"), std::string::npos);
    // A UCS needs a cylinder; the message points at the vessel line.
    EXPECT_NE(error_of("[test]\nkind = \"ucs\"\n" + kGenesis).find("case.toml:5: key 'genesis.vessel': must be \"cylinder\""), std::string::npos)
        << error_of("[test]\nkind = \"ucs\"\n" + kGenesis);
    EXPECT_NE(error_of("[test]\nkind = \"ball_plane\"\nspecimen_file = \"s.clb\"\n" + kGenesis).find("cannot be given"),
              std::string::npos);
}

TEST(LabCase, BesideASpecimenFileFlatJointOverridesTheMaterialOnly) {
    const std::string head = "[test]\nkind = \"ucs\"\nspecimen_file = \"s.clb\"\n[flat_joint]\n";
    const LabCase c = parse_lab_case(head + "effective_modulus_pa = 6e9\nbond_friction_angle_deg = 35\n", "case.toml");
    EXPECT_TRUE(c.material.any());
    FlatJointParams stored = test::paper_flat_joint();
    const FlatJointParams used = c.material.applied_to(stored);
    EXPECT_EQ(used.effective_modulus_pa, 6e9);
    EXPECT_EQ(used.bond_friction_angle_deg, 35.0);
    EXPECT_EQ(used.bond_cohesion_pa, stored.bond_cohesion_pa);      // not given: kept
    EXPECT_EQ(used.installation_gap_m, stored.installation_gap_m);  // geometry: the specimen's
    const std::string e = error_of(head + "installation_gap_m = 1e-4\n");
    EXPECT_NE(e.find("case.toml:5: key 'flat_joint.installation_gap_m'"), std::string::npos) << e;
    EXPECT_NE(e.find("only override the material"), std::string::npos) << e;
    EXPECT_NE(error_of(head + "bond_friction_angle_deg = 90\n").find("flat_joint.bond_friction_angle_deg"), std::string::npos);
}

TEST(LabCase, TheRunsModellingChoicesAreKeysWithDefaultsAndLimits) {
    const LabCase d = parse_lab_case("[test]\nkind = \"ball_plane\"\n" + kGenesis, "case.toml");
    EXPECT_EQ(d.test.platen_modulus_pa, 0.0);  // the material's E*
    EXPECT_EQ(d.deletion_rule, DeletionRule::Gap);
    EXPECT_EQ(d.element_origin, ElementOrigin::Global);
    EXPECT_EQ(d.test.cone_joint_fraction, 0.5);
    EXPECT_EQ(d.test.cone_max_mass_share, 0.2);
    std::string fj = kGenesis;
    fj.replace(fj.find("[flat_joint]\n"), 13, "[flat_joint]\ndeletion_rule = \"pfc\"\nelement_origin = \"random\"\n");
    const LabCase c = parse_lab_case("[test]\nkind = \"ball_plane\"\nplaten_modulus_pa = 3e9\nhertz_young_modulus_pa = 7.58e9\n"
                                     "hertz_poisson_ratio = 0.29\ncone_joint_fraction = 0.6\n" + fj, "case.toml");
    EXPECT_EQ(c.test.platen_modulus_pa, 3e9);
    EXPECT_EQ(c.test.hertz_young_modulus_pa, 7.58e9);
    EXPECT_EQ(c.test.cone_joint_fraction, 0.6);
    EXPECT_EQ(c.deletion_rule, DeletionRule::Pfc);
    EXPECT_EQ(c.element_origin, ElementOrigin::Random);
    std::string bad = kGenesis;
    bad.replace(bad.find("[flat_joint]\n"), 13, "[flat_joint]\ndeletion_rule = \"never\"\n");
    const std::string e = error_of("[test]\nkind = \"ball_plane\"\n" + bad);
    EXPECT_NE(e.find("flat_joint.deletion_rule"), std::string::npos) << e;
    EXPECT_NE(e.find("pfc"), std::string::npos) << e;  // names what is allowed
    EXPECT_NE(error_of("[test]\nkind = \"ball_plane\"\nplaten_modulus_pa = 0\n" + kGenesis).find("test.platen_modulus_pa"),
              std::string::npos);
    EXPECT_NE(error_of("[test]\nkind = \"ucs\"\ncone_joint_fraction = 0.5\n" + kGenesis).find("ball_plane test only"),
              std::string::npos);
    // Beside a specimen file the run's choices may be given with the material.
    const LabCase s = parse_lab_case("[test]\nkind = \"ucs\"\nspecimen_file = \"s.clb\"\n[flat_joint]\ndeletion_rule = \"pfc\"\n",
                                     "case.toml");
    EXPECT_EQ(s.deletion_rule, DeletionRule::Pfc);
}

TEST(LabCase, ThePaperCasesCarryTable3) {
    for (const char* name : {"ucs", "brazilian", "ball_plane"}) {
        const LabCase c = load_lab_case(std::string(CRUSHLAB_SOURCE_DIR) + "/examples/gypsum/" + name + ".toml");
        ASSERT_TRUE(c.genesis.has_value()) << name;
        const FlatJointParams& p = c.genesis->flat_joint;
        EXPECT_EQ(p.effective_modulus_pa, 8.0e9);
        EXPECT_EQ(p.stiffness_ratio, 3.0);
        EXPECT_EQ(p.friction, 0.577);
        EXPECT_EQ(p.bond_tensile_strength_pa, 4.0e6);
        EXPECT_EQ(p.bond_cohesion_pa, 23.0e6);
        EXPECT_EQ(p.bond_friction_angle_deg, 30.0);
        EXPECT_EQ(p.installation_gap_m, 2.0e-4);
        EXPECT_EQ(c.genesis->ball_diameter_min_m, 1.0e-3);
        EXPECT_EQ(c.genesis->ball_diameter_max_m, 1.6e-3);
        EXPECT_EQ(c.genesis->bulk_density_kg_per_m3, 2650.0);
    }
}

TEST(SpecimenCache, KeyFollowsTheGenesisInputsOnly) {
    const LabCase a = parse_lab_case("[test]\nkind = \"ball_plane\"\n" + kGenesis, "a.toml");
    const LabCase b = parse_lab_case("title = \"other\"\n[test]\nkind = \"ball_plane\"\nclosing_speed_m_per_s = 0.01\n" + kGenesis,
                                     "elsewhere/b.toml");
    EXPECT_EQ(genesis_key(*a.genesis), genesis_key(*b.genesis));  // test settings do not change the specimen
    GenesisSpec choices = *a.genesis;  // nor do the run's joint choices (the specimen does not store them)
    choices.flat_joint.deletion_rule = DeletionRule::Pfc;
    choices.flat_joint.element_origin = ElementOrigin::Random;
    EXPECT_EQ(genesis_key(*a.genesis), genesis_key(choices));
    GenesisSpec c = *a.genesis;
    c.seed = 4;
    EXPECT_NE(genesis_key(*a.genesis), genesis_key(c));
    c = *a.genesis;
    c.flat_joint.bond_cohesion_pa = 23.000001e6;
    EXPECT_NE(genesis_key(*a.genesis), genesis_key(c));
    EXPECT_EQ(genesis_key(c).size(), 16u);
    EXPECT_EQ(cached_specimen_path(c, "/cache"), "/cache/specimens/" + genesis_key(c) + ".clb");
}

TEST(RunDirectory, RefusesReplacesAndResumes) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("crushlab_run_directory_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    EXPECT_FALSE(prepare_run_directory(dir.string(), ExistingRun::Refuse));  // absent: created
    EXPECT_TRUE(fs::exists(dir / ".crushlab-run"));
    write_file_atomic((dir / "history.csv").string(), "x\n");
    EXPECT_THROW(prepare_run_directory(dir.string(), ExistingRun::Refuse), InputError);
    EXPECT_FALSE(prepare_run_directory(dir.string(), ExistingRun::Resume));  // no complete summary
    write_file_atomic((dir / "summary.json").string(), "{\"status\": \"complete\"}\n");
    EXPECT_TRUE(prepare_run_directory(dir.string(), ExistingRun::Resume));
    EXPECT_FALSE(prepare_run_directory(dir.string(), ExistingRun::Replace));
    EXPECT_FALSE(fs::exists(dir / "history.csv"));
    // A folder that is not a run directory is never emptied by --force.
    const fs::path other = dir / "not_a_run";
    fs::create_directories(other);
    write_file_atomic((other / "thesis.tex").string(), "x\n");
    EXPECT_THROW(prepare_run_directory(other.string(), ExistingRun::Replace), InputError);
    EXPECT_TRUE(fs::exists(other / "thesis.tex"));
    fs::remove_all(dir);
}

TEST(RunDirectory, AWaitingLockHoldsTheDirectoryThatIsThereOnceTheFirstHolderGoes) {
    // The first holder made the directory and leaves it empty, so it removes it as it goes; the second,
    // waiting meanwhile, must then hold a directory that exists at the path, not the one removed.
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("crushlab_run_lock_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    std::optional<RunDirectoryLock> first(std::in_place, dir.string());
    std::atomic<bool> locked{false}, release{false};
    std::thread second([&] {
        RunDirectoryLock lock(dir.string());
        locked = true;
        while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the second is waiting on the lock
    EXPECT_FALSE(locked);
    first.reset();
    while (!locked) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    EXPECT_TRUE(fs::is_directory(dir));
    release = true;
    second.join();
    EXPECT_FALSE(fs::exists(dir));  // the second made it again, left it empty, and removed it in turn
    fs::remove_all(dir);
}

}  // namespace
}  // namespace crushlab
