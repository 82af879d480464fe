// The command line as a user meets it: exit status, messages on stderr, the files of a run directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <chrono>
#include <thread>
#include <optional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include "io/run_directory.hpp"
#include "support/command.hpp"
#include "support/paper_material.hpp"
#include "support/small_genesis.hpp"

namespace {

namespace fs = std::filesystem;

using crushlab::test::crushlab;
using crushlab::test::Result;
using crushlab::test::slurp;
using crushlab::test::kGenesis;

class Cli : public crushlab::test::FolderTest {
protected:
    Cli() : FolderTest("crushlab_cli_") {}
    /// Starts `crushlab <common><dir_/run> --threads 1 --quiet`, sends sig once its first checkpoint is
    /// there, and returns its exit status (stderr in dir_/run.err).
    int stop_after_checkpoint(const std::string& common, const std::string& run, const char* sig) {
        const fs::path out = dir_ / run;
        const std::string script = "OMP_WAIT_POLICY=PASSIVE " + std::string(CRUSHLAB_EXE) + " " + common + out.string() +
                                   " --threads 1 --quiet 2>" + (dir_ / (run + ".err")).string() + " & pid=$!; "
                                   "while [ ! -f " + (out / "checkpoint.clc").string() + " ]; do sleep 0.02; done; "
                                   "sleep 0.1; kill -" + sig + " $pid; wait $pid; echo $? > " + (dir_ / (run + ".rc")).string();
        EXPECT_EQ(std::system(("sh -c '" + script + "'").c_str()), 0);
        return std::stoi(slurp(dir_ / (run + ".rc")));
    }
};

const char* kCase = R"([simulation]
steps = 300
gravity_m_per_s2 = [0, 0, -9.81]
damping = 0.7
[linear]
effective_modulus_pa = 1e7
friction = 0.3
[[balls]]
id = 1
position_m = [0, 0, 0.0011]
radius_m = 0.001
density_kg_per_m3 = 2650
[[walls]]
name = "floor"
point_m = [0, 0, 0]
normal = [0, 0, 1]
[output]
history = ["step", "time", "kinetic_energy", "wall_force:floor", "ball_contact_force:1"]
history_every_steps = 50
)";

TEST_F(Cli, VersionAndHelp) {
    const Result v = crushlab("--version", dir_);
    EXPECT_EQ(v.status, 0);
    EXPECT_NE(v.out.find("crushlab " CRUSHLAB_VERSION), std::string::npos);
    const Result h = crushlab("--help", dir_);
    EXPECT_EQ(h.status, 0);
    EXPECT_NE(h.out.find("run"), std::string::npos);
    EXPECT_NE(h.out.find("bench"), std::string::npos);
}

TEST_F(Cli, RunWritesTheRunDirectory) {
    const fs::path c = write("case.toml", kCase);
    const Result r = crushlab("run " + c.string() + " --out " + (dir_ / "run").string() + " --threads 1", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(r.out.empty()) << "stdout must carry only machine-readable output";
    EXPECT_NE(r.err.find("done: 300 steps"), std::string::npos) << r.err;
    const std::string history = slurp(dir_ / "run" / "history.csv");
    EXPECT_EQ(history.substr(0, history.find('\n')),
              "step,time_s,kinetic_energy_j,wall_floor_force_n,wall_floor_force_x_n,wall_floor_force_y_n,"
              "wall_floor_force_z_n,ball_1_contact_force_x_n,ball_1_contact_force_y_n,ball_1_contact_force_z_n");
    EXPECT_EQ(std::count(history.begin(), history.end(), '\n'), 1 + 7);  // header + steps 0, 50, ..., 300
    const std::string summary = slurp(dir_ / "run" / "summary.json");
    EXPECT_NE(summary.find("\"status\": \"complete\""), std::string::npos);
    EXPECT_NE(summary.find("\"steps\": 300"), std::string::npos);
    const std::string pvd = slurp(dir_ / "run" / "vtk" / "balls.pvd");
    EXPECT_NE(pvd.find("balls_000001.vtu"), std::string::npos);
    const std::string vtu = slurp(dir_ / "run" / "vtk" / "balls_000001.vtu");
    EXPECT_NE(vtu.find("<AppendedData encoding=\"raw\">"), std::string::npos);
    EXPECT_NE(vtu.find("Name=\"displacement_m\""), std::string::npos);
}

TEST_F(Cli, BadCaseExitsTwoNamingTheKeyAndWritesNothing) {
    std::string text = kCase;
    text.replace(text.find("friction = 0.3"), 14, "friction = -0.3");
    const fs::path c = write("bad.toml", text);
    const fs::path out = dir_ / "never";
    const Result r = crushlab("run " + c.string() + " --out " + out.string(), dir_);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("bad.toml:7: key 'linear.friction': must be >= 0 (got -0.3)"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, MissingCaseFileAndBadOptionsExitTwo) {
    const Result missing = crushlab("run " + (dir_ / "nope.toml").string() + " --out " + (dir_ / "x").string(), dir_);
    EXPECT_EQ(missing.status, 2);
    EXPECT_NE(missing.err.find("nope.toml"), std::string::npos);
    const Result option = crushlab("run case.toml", dir_);
    EXPECT_EQ(option.status, 2);
    EXPECT_NE(option.err.find("--out"), std::string::npos) << option.err;
    const Result threads = crushlab("bench --threads -1", dir_);
    EXPECT_EQ(threads.status, 2);
    const Result warmup = crushlab("bench --warmup-steps 10 --balls 300 --steps 5", dir_);
    EXPECT_EQ(warmup.status, 2);
    EXPECT_NE(warmup.err.find("--lab"), std::string::npos) << warmup.err;
}

TEST_F(Cli, APaperMaterialFileWithoutItsLinearPartExitsTwoNamingItAndWritesNothing) {
    // A parallel bond needs its linear part ([linear]): refused before any run, naming the file and the table.
    const fs::path m = write("pb.toml", "[parallel_bond]\nbond_effective_modulus_pa = 4e9\nbond_stiffness_ratio = 3\n"
                                        "bond_tensile_strength_pa = 16e6\nbond_cohesion_pa = 16e6\n"
                                        "bond_friction_angle_deg = 30\ninstallation_gap_m = 2e-4\n");
    const Result r = crushlab("paper --quick --out " + (dir_ / "paper").string() + " --material " + m.string(), dir_);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("pb.toml"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("linear"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "paper"));
}

/// Lines of a file, without the header.
std::size_t data_rows(const fs::path& p) {
    const std::string s = slurp(p);
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')) - 1;
}

/// Rows of a snapshot's joints CSV whose last column (active) is 1: the joints not deleted.
std::size_t active_joint_rows(const fs::path& p) {
    std::istringstream in(slurp(p));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "ball1_id,ball2_id,bonded_elements,elements,active");
    std::size_t n = 0;
    while (std::getline(in, line)) n += line.size() > 2 && line.compare(line.size() - 2, 2, ",1") == 0;
    return n;
}

/// Every VTK series of a ball–plane run directory read by VTK itself (python3-vtk9) with the counts the
/// run's own tables give; then `crushlab analyze` rebuilds the analysis outputs and summary objects it
/// wrote, byte for byte, touching nothing else.
void expect_readable_vtk_and_reproducible_analysis(const fs::path& out) {
    const std::string summary = slurp(out / "summary.json");
    const auto number_after = [&](const std::string& text, const std::string& key, std::size_t from = 0) {
        const auto at = text.find("\"" + key + "\": ", from);
        return at == std::string::npos ? -1.0 : std::stod(text.substr(at + key.size() + 4));
    };
    const auto balls = static_cast<std::size_t>(number_after(summary, "balls"));
    if (std::system("/usr/bin/python3 -c 'import vtk' 2>/dev/null") != 0) {
        ADD_FAILURE() << "python3-vtk9 is missing (tools/install-deps.sh installs it): the VTK files are not checked";
    } else {
        const fs::path listing = out.parent_path() / "vtk_listing.txt";
        ASSERT_EQ(std::system(("/usr/bin/python3 " + std::string(CRUSHLAB_SOURCE_DIR) + "/tests/io/check_vtk.py " + out.string() +
                               " > " + listing.string()).c_str()), 0) << slurp(listing);
        std::istringstream in(slurp(listing));
        std::string series, file, arrays;
        std::size_t points = 0, cells = 0, files = 0;
        while (in >> series >> file >> points >> cells >> arrays) {
            ++files;
            if (series == "balls.pvd") {
                EXPECT_EQ(points, balls) << file;
                EXPECT_EQ(cells, balls) << file;
                EXPECT_NE(arrays.find("velocity_m_per_s"), std::string::npos) << file;
                if (file == "balls_final.vtu") {
                    EXPECT_NE(arrays.find("fragment_id"), std::string::npos);
                }
                if (file == "balls_failure.vtu") {
                    EXPECT_NE(arrays.find("cone_core"), std::string::npos);
                }
            } else if (series == "joints.pvd") {
                EXPECT_EQ(points, balls) << file;
                if (file == "joints_final.vtu") {
                    EXPECT_EQ(cells, active_joint_rows(out / "snapshots" / "joints_final.csv"));
                }
                EXPECT_NE(arrays.find("bonded_elements"), std::string::npos) << file;
            } else if (series == "cracks.pvd") {
                EXPECT_EQ(points, cells) << file;
                if (file == "cracks_final.vtu") {
                    EXPECT_EQ(points, data_rows(out / "cracks.csv"));
                }
                EXPECT_NE(arrays.find("mode"), std::string::npos) << file;
            } else if (series == "walls.pvd") {
                EXPECT_EQ(cells, 2u) << file;  // the two plates
                EXPECT_EQ(points, 8u) << file;
            } else {
                ADD_FAILURE() << "unexpected series " << series;
            }
        }
        EXPECT_GE(files, 7u) << slurp(listing);  // balls, joints, walls at the start and the end, cracks at the end at least
    }
    // The analysis outputs and the run's summary, then again from the files alone.
    const std::string fragments = slurp(out / "fragments.csv"), history = slurp(out / "crack_history.csv");
    const std::string cone = slurp(out / "cone_core.csv"), bonded = slurp(out / "bonded_cone.csv");
    ASSERT_GT(history.size(), 50u);
    EXPECT_NE(summary.find("\"cone_core\""), std::string::npos);
    EXPECT_NE(summary.find("\"bonded_cone\""), std::string::npos);
    EXPECT_NE(summary.find("\"deletion_rule\": \"gap\""), std::string::npos);
    EXPECT_NE(summary.find("\"crack_statistics\""), std::string::npos);
    // The last crack_history row holds every crack of the run.
    const std::string last = history.substr(history.rfind('\n', history.size() - 2) + 1);
    const std::size_t total = data_rows(out / "cracks.csv");
    const auto c3 = last.find(',', last.find(',', last.find(',') + 1) + 1);
    const std::size_t tension = std::stoul(last.substr(c3 + 1)), shear = std::stoul(last.substr(last.rfind(',') + 1));
    EXPECT_EQ(tension + shear, total);
    fs::remove(out / "fragments.csv");
    fs::remove(out / "crack_history.csv");
    fs::remove(out / "cone_core.csv");
    fs::remove(out / "bonded_cone.csv");
    {
        // A summary whose analysis objects are gone (everything else as the run wrote it).
        std::string stripped = summary;
        for (const char* key : {"\"fragments\": {", "\"cone_core\": {", "\"bonded_cone\": {"}) {
            const auto at = stripped.find(key);
            ASSERT_NE(at, std::string::npos) << key;
            stripped.replace(at + std::string(key).size() - 1, stripped.find('}', at) - (at + std::string(key).size() - 1) + 1, "{}");
        }
        std::ofstream(out / "summary.json") << stripped;
    }
    const Result again = crushlab("analyze " + out.string() + " --quiet", out.parent_path());
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_EQ(slurp(out / "fragments.csv"), fragments);
    EXPECT_EQ(slurp(out / "crack_history.csv"), history);
    EXPECT_EQ(slurp(out / "cone_core.csv"), cone);
    EXPECT_EQ(slurp(out / "bonded_cone.csv"), bonded);
    EXPECT_EQ(slurp(out / "summary.json"), summary);
    fs::create_directories(out.parent_path() / "not_a_run");
    const Result refused = crushlab("analyze " + (out.parent_path() / "not_a_run").string(), out.parent_path());
    EXPECT_EQ(refused.status, 2);
    EXPECT_NE(refused.err.find("summary.json"), std::string::npos) << refused.err;
}

TEST_F(Cli, BallPlaneCaseBuildsCachesAndGuardsItsRunDirectory) {
    // An 8 mm sphere crushed at 0.2 m/s: genesis on the first run, the cache on the second.
    const fs::path c = write("bp.toml", "[test]\nkind = \"ball_plane\"\nclosing_speed_m_per_s = 0.2\n" + kGenesis);
    const std::string cache = " --cache " + (dir_ / "cache").string();
    const fs::path out = dir_ / "bp";
    const Result first = crushlab("run " + c.string() + " --out " + out.string() + " --threads 1" + cache, dir_);
    ASSERT_EQ(first.status, 0) << first.err;
    EXPECT_NE(first.err.find("built now"), std::string::npos) << first.err;
    const std::string summary = slurp(out / "summary.json"), history = slurp(out / "history.csv");
    for (const char* key : {"\"test\": \"ball_plane\"", "\"status\": \"complete\"", "\"peak_force_n\"", "\"stiffness_n_per_m\"",
                            "\"initial_stiffness_n_per_m\"", "\"displacement_at_peak_m\"", "\"first_crack_force_n\"",
                            "\"crack_onset_1pct_force_n\"", "\"crack_onset_10pct_force_n\"", "\"wall_seconds\"",
                            "\"ball_steps_per_second\"", "\"time_step_s\"", "\"crushlab_version\"", "\"stages\""})
        EXPECT_NE(summary.find(key), std::string::npos) << key;
    EXPECT_TRUE(fs::exists(out / "vtk" / "balls_final.vtu"));
    EXPECT_NE(slurp(out / "history.csv").find("step,time_s,displacement_m,axial_strain,force_n"), std::string::npos);
    // The plots from its CSV and JSON: two PNGs of 770 × 495 pixels (7 × 4.5 in at 110 dpi); a folder
    // without the inputs is refused with exit status 2 and says what is missing.
    const std::string plot = "/usr/bin/python3 " + std::string(CRUSHLAB_SOURCE_DIR) + "/tools/plot_lab.py ";
    const std::string plot_err = (dir_ / "plot.txt").string();
    ASSERT_EQ(std::system((plot + out.string() + " 2>" + plot_err).c_str()), 0) << slurp(plot_err);
    // The cross-sections: the three peak-fraction stages and the state after failure (the paper's force
    // levels are above this small sphere's peak), three panels of 4.2 in a row: 1386 × 968 pixels; the whole
    // joints under the plate after failure and at the end, two panels of 5.2 × 4.5 in: 1144 × 495.
    for (const auto& [png, width, height] : {std::tuple{"curve.png", 770u, 495u}, std::tuple{"cracks.png", 770u, 495u},
                                             std::tuple{"sections.png", 1386u, 968u}, std::tuple{"velocity.png", 704u, 704u},
                                             std::tuple{"intact_bonds.png", 1144u, 495u}}) {
        const std::string bytes = slurp(out / "plots" / png);
        ASSERT_GT(bytes.size(), 24u) << png;
        EXPECT_EQ(bytes.substr(1, 3), "PNG");
        auto be32 = [&](std::size_t at) {
            return (static_cast<unsigned char>(bytes[at]) << 24) | (static_cast<unsigned char>(bytes[at + 1]) << 16) |
                   (static_cast<unsigned char>(bytes[at + 2]) << 8) | static_cast<unsigned char>(bytes[at + 3]);
        };
        EXPECT_EQ(be32(16), width) << png;
        EXPECT_EQ(be32(20), height) << png;
    }
    // The snapshot tables the sections are drawn from: one row per ball, the final one with fragments.
    const std::string final_csv = slurp(out / "snapshots" / "balls_final.csv");
    EXPECT_EQ(final_csv.rfind("id,x_m,y_m,z_m,radius_m,vx_m_per_s,vy_m_per_s,vz_m_per_s,mass_kg,fragment\n", 0), 0u);
    expect_readable_vtk_and_reproducible_analysis(out);
    fs::create_directories(dir_ / "empty");
    const int bad = std::system((plot + (dir_ / "empty").string() + " 2>" + plot_err).c_str());
    EXPECT_EQ(WIFEXITED(bad) ? WEXITSTATUS(bad) : -1, 2);
    EXPECT_NE(slurp(plot_err).find("history.csv is missing"), std::string::npos) << slurp(plot_err);
    // The occupied directory is refused (exit 2, untouched), kept with --resume, replaced with --force.
    const Result again = crushlab("run " + c.string() + " --out " + out.string() + cache, dir_);
    EXPECT_EQ(again.status, 2);
    EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
    EXPECT_EQ(slurp(out / "summary.json"), summary);
    const Result resumed = crushlab("run " + c.string() + " --out " + out.string() + " --resume" + cache, dir_);
    EXPECT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("nothing to do"), std::string::npos) << resumed.err;
    const Result forced = crushlab("run " + c.string() + " --out " + out.string() + " --force --threads 2" + cache, dir_);
    ASSERT_EQ(forced.status, 0) << forced.err;
    EXPECT_NE(forced.err.find("from the cache"), std::string::npos) << forced.err;
    // The cached specimen gives the same run, bit for bit, on 2 threads as on 1.
    EXPECT_EQ(slurp(out / "history.csv"), history);
    const auto peak = [](const std::string& s) { return s.substr(s.find("\"peak_force_n\""), 40); };
    EXPECT_EQ(peak(slurp(out / "summary.json")), peak(summary));
}

TEST_F(Cli, ALabWindowFromARunsCheckpointStepsAsAWarmUpToItsStepWould) {
    // The 8 mm sphere stopped at step 600 (`run --stop-at-step`): a 1,500-step window from that checkpoint
    // and one of a fresh run warmed up to the same step break the same joints, delete the same ones and
    // carry the same peak, because the checkpoint holds the warm-up's state to the bit.
    const fs::path c = write("bp.toml", "[test]\nkind = \"ball_plane\"\nclosing_speed_m_per_s = 0.2\n" + std::string(kGenesis));
    const std::string cache = " --cache " + (dir_ / "cache").string();
    const Result stopped = crushlab("run " + c.string() + cache + " --out " + (dir_ / "K").string() + " --stop-at-step 600 --threads 1", dir_);
    ASSERT_EQ(stopped.status, 0) << stopped.err;
    const std::string bench = "bench --lab " + c.string() + cache + " --steps 1500 --threads 1";  // over the first breaks (step 944)
    const Result from = crushlab(bench + " --from-run " + (dir_ / "K").string(), dir_);
    ASSERT_EQ(from.status, 0) << from.err;
    const nlohmann::json a = nlohmann::json::parse(from.out);
    const std::uint64_t start = a["start_step"].get<std::uint64_t>();
    EXPECT_EQ(start, 600u);
    const Result warm = crushlab(bench + " --warmup-steps " + std::to_string(start), dir_);
    ASSERT_EQ(warm.status, 0) << warm.err;
    const nlohmann::json b = nlohmann::json::parse(warm.out);
    EXPECT_EQ(b["start_step"], a["start_step"]);
    EXPECT_EQ(b["peak_force_n"], a["peak_force_n"]);
    for (const char* key : {"cracks", "deletions", "joint_steps", "neighbour_rebuilds"}) EXPECT_EQ(b["window"][key], a["window"][key]) << key;
    EXPECT_GT(a["window"]["cracks"].get<std::uint64_t>(), 0u) << "a window with breaks";
    // Refusals (exit 2): no --lab; a directory without a checkpoint, named with the option.
    EXPECT_EQ(crushlab("bench --from-run " + (dir_ / "K").string(), dir_).status, 2);
    fs::create_directories(dir_ / "empty");
    const Result none = crushlab(bench + " --from-run " + (dir_ / "empty").string(), dir_);
    EXPECT_EQ(none.status, 2);
    EXPECT_NE(none.err.find("--from-run"), std::string::npos) << none.err;
    EXPECT_NE(none.err.find("checkpoint.clc"), std::string::npos) << none.err;
}

TEST_F(Cli, KilledOrInterruptedRunsResumeBitForBit) {
    // The 8 mm sphere with a checkpoint every 300 steps: one run straight through; one killed (SIGKILL)
    // after its first checkpoint and resumed on another thread count; one stopped by SIGINT (exit 130, an
    // "interrupted" summary) and resumed. Every streamed file and the final ball state are the same bytes.
    const fs::path c = write("bp.toml", "[test]\nkind = \"ball_plane\"\nclosing_speed_m_per_s = 0.2\n"
                                        "[output]\ncheckpoint_every_steps = 300\n" + kGenesis);
    const std::string common = "run " + c.string() + " --cache " + (dir_ / "cache").string() + " --out ";
    const Result straight = crushlab(common + (dir_ / "A").string() + " --threads 1", dir_);
    ASSERT_EQ(straight.status, 0) << straight.err;
    EXPECT_FALSE(fs::exists(dir_ / "A" / "checkpoint.clc"));  // removed once the run is complete
    auto stop_after_first_checkpoint = [&](const std::string& run, const char* sig) { return stop_after_checkpoint(common, run, sig); };
    EXPECT_EQ(stop_after_first_checkpoint("K", "KILL"), 137);
    EXPECT_FALSE(fs::exists(dir_ / "K" / "summary.json"));
    const Result resumed = crushlab(common + (dir_ / "K").string() + " --threads 2 --resume", dir_);
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("resuming from its checkpoint at step"), std::string::npos) << resumed.err;

    EXPECT_EQ(stop_after_first_checkpoint("I", "INT"), 130);
    const std::string interrupted = slurp(dir_ / "I" / "summary.json");
    EXPECT_NE(interrupted.find("\"status\": \"interrupted\""), std::string::npos) << interrupted;
    EXPECT_NE(slurp(dir_ / "I.err").find("--resume"), std::string::npos) << slurp(dir_ / "I.err");
    const Result resumed_int = crushlab(common + (dir_ / "I").string() + " --threads 1 --resume", dir_);
    ASSERT_EQ(resumed_int.status, 0) << resumed_int.err;
    EXPECT_NE(resumed_int.err.find("resuming from its checkpoint at step"), std::string::npos) << resumed_int.err;
    for (const char* run : {"K", "I"})
        for (const char* file : {"history.csv", "cracks.csv", "fragments.csv", "vtk/balls_final.vtu"}) {
            const std::string want = slurp(dir_ / "A" / file);
            ASSERT_GT(want.size(), 100u) << file;
            EXPECT_TRUE(slurp(dir_ / run / file) == want) << run << "/" << file << " differs";
        }
    EXPECT_NE(slurp(dir_ / "I" / "summary.json").find("\"status\": \"complete\""), std::string::npos);
    // Stopped at step 700 (--stop-at-step: exit 0, a "stopped" summary at that step, its checkpoint), asked
    // again to stop at 500 (it is past it: it stops at once, where it was), then resumed to the end: the same
    // files as the straight run.
    const Result stopped = crushlab(common + (dir_ / "S").string() + " --threads 1 --stop-at-step 700", dir_);
    ASSERT_EQ(stopped.status, 0) << stopped.err;
    EXPECT_NE(stopped.err.find("stopped at step 700"), std::string::npos) << stopped.err;
    EXPECT_NE(stopped.err.find("--resume"), std::string::npos) << stopped.err;
    const auto stop_summary = nlohmann::json::parse(slurp(dir_ / "S" / "summary.json"));
    EXPECT_EQ(stop_summary["status"], "stopped");
    EXPECT_EQ(stop_summary["step"], 700);
    EXPECT_TRUE(fs::exists(dir_ / "S" / "checkpoint.clc"));
    const Result past = crushlab(common + (dir_ / "S").string() + " --threads 2 --resume --stop-at-step 500", dir_);
    ASSERT_EQ(past.status, 0) << past.err;
    EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "S" / "summary.json"))["step"], 700);
    const Result finished = crushlab(common + (dir_ / "S").string() + " --threads 2 --resume", dir_);
    ASSERT_EQ(finished.status, 0) << finished.err;
    for (const char* file : {"history.csv", "cracks.csv", "fragments.csv", "vtk/balls_final.vtu"})
        EXPECT_TRUE(slurp(dir_ / "S" / file) == slurp(dir_ / "A" / file)) << "S/" << file << " differs";
    EXPECT_EQ(crushlab(common + (dir_ / "T").string() + " --stop-at-step 0", dir_).status, 2);
    // The time profile covers the whole run, across the kill: its counts are the straight run's, its phases
    // add up to the run, and every active joint is counted once a step.
    const auto a = nlohmann::json::parse(slurp(dir_ / "A" / "summary.json"));
    const auto k = nlohmann::json::parse(slurp(dir_ / "K" / "summary.json"));
    const auto& pa = a["profile"];
    EXPECT_EQ(pa["whole"]["steps"], a["steps"]);
    EXPECT_EQ(pa["to_peak"]["steps"].get<std::uint64_t>() + pa["after_peak"]["steps"].get<std::uint64_t>(), a["steps"].get<std::uint64_t>());
    EXPECT_GT(pa["to_peak"]["steps"].get<std::uint64_t>(), 0u);
    EXPECT_EQ(k["profile"]["whole"]["steps"], a["steps"]);
    EXPECT_EQ(k["profile"]["to_peak"]["steps"], pa["to_peak"]["steps"]);
    for (const char* count : {"all", "intact_kernel", "unbonded_kernel", "reference"})
        EXPECT_EQ(k["profile"]["whole"]["joint_steps"][count], pa["whole"]["joint_steps"][count]) << count;
    const auto joints = a["joints"].get<std::uint64_t>(), steps = a["steps"].get<std::uint64_t>();
    const auto deleted = pa["whole"]["deletions"].get<std::uint64_t>();
    EXPECT_GT(deleted, 0u);
    EXPECT_EQ(pa["whole"]["cracks"].get<std::uint64_t>(),
              a["cracks"]["tension"].get<std::uint64_t>() + a["cracks"]["shear"].get<std::uint64_t>());
    const auto joint_steps = pa["whole"]["joint_steps"]["all"].get<std::uint64_t>();
    EXPECT_LT(joint_steps, joints * steps);
    EXPECT_GT(joint_steps, (joints - deleted) * steps);
    for (const auto& [stage, seconds] : pa["whole"]["seconds"].items())
        if (stage != "unaccounted") {
            EXPECT_GE(seconds.get<double>(), 0.0) << stage;
        }
    EXPECT_GT(pa["whole"]["seconds"]["joints"].get<double>(), 0.0);
    // The lab benchmark composes the same run: a window over the peak breaks the very joints the run's crack
    // log has in those steps (a crack of the run's k-th step is logged with step k − 1).
    const std::uint64_t warmup = pa["to_peak"]["steps"].get<std::uint64_t>() - 100, window = 400;
    ASSERT_LT(warmup + window, steps);
    const Result lab = crushlab("bench --lab " + c.string() + " --cache " + (dir_ / "cache").string() + " --warmup-steps " +
                                    std::to_string(warmup) + " --steps " + std::to_string(window) + " --threads 2", dir_);
    ASSERT_EQ(lab.status, 0) << lab.err;
    const auto bench = nlohmann::json::parse(lab.out);
    std::uint64_t logged = 0;
    std::istringstream log(slurp(dir_ / "A" / "cracks.csv"));
    std::string line;
    std::getline(log, line);  // header
    while (std::getline(log, line)) {
        const std::uint64_t step = std::stoull(line.substr(0, line.find(',')));
        logged += step >= warmup && step < warmup + window;
    }
    EXPECT_GT(logged, 0u);
    EXPECT_EQ(bench["window"]["cracks"].get<std::uint64_t>(), logged);
    EXPECT_EQ(bench["steps"].get<std::uint64_t>(), window);
    EXPECT_GT(bench["ball_steps_per_second"].get<double>(), 0.0);
    // A checkpoint of another case text is refused (exit 2) with what to do.
    EXPECT_EQ(stop_after_first_checkpoint("X", "INT"), 130);
    std::ofstream(c, std::ios::app) << "# edited\n";
    const Result other = crushlab(common + (dir_ / "X").string() + " --resume", dir_);
    EXPECT_EQ(other.status, 2);
    EXPECT_NE(other.err.find("another text"), std::string::npos) << other.err;
    EXPECT_NE(other.err.find("--force"), std::string::npos) << other.err;
}

TEST_F(Cli, PlainRunsResumeBitForBitToo) {
    // 150 weakly bonded balls dropped on a floor (558 element breaks): straight through; killed after its
    // first checkpoint and resumed on 2 threads; stopped by SIGINT and resumed. Same bytes everywhere.
    const fs::path c = write("drop.toml", R"([simulation]
steps = 40000
gravity_m_per_s2 = [0, 0, -9.81]
damping = 0.3
time_step_s = 2e-6
[flat_joint]
effective_modulus_pa = 1e8
stiffness_ratio = 2.0
friction = 0.5
bond_tensile_strength_pa = 2e3
bond_cohesion_pa = 4e3
bond_friction_angle_deg = 30.0
installation_gap_m = 3e-4
[packing]
balls = 150
diameter_min_m = 1.0e-3
diameter_max_m = 1.4e-3
density_kg_per_m3 = 2650
region_min_m = [0, 0, 0.001]
region_max_m = [0.008, 0.008, 0.012]
seed = 4
[[walls]]
name = "floor"
point_m = [0, 0, 0]
normal = [0, 0, 1]
[output]
history = ["step", "time", "kinetic_energy", "cracks", "wall_force:floor"]
history_every_steps = 50
vtk_every_steps = 10000
checkpoint_every_steps = 5000
)");
    const std::string common = "run " + c.string() + " --out ";
    const Result straight = crushlab(common + (dir_ / "A").string() + " --threads 1", dir_);
    ASSERT_EQ(straight.status, 0) << straight.err;
    EXPECT_FALSE(fs::exists(dir_ / "A" / "checkpoint.clc"));
    EXPECT_EQ(stop_after_checkpoint(common, "K", "KILL"), 137);
    const Result resumed = crushlab(common + (dir_ / "K").string() + " --threads 2 --resume", dir_);
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("resuming from its checkpoint at step"), std::string::npos) << resumed.err;
    EXPECT_EQ(stop_after_checkpoint(common, "I", "INT"), 130);
    EXPECT_NE(slurp(dir_ / "I" / "summary.json").find("\"status\": \"interrupted\""), std::string::npos);
    EXPECT_NE(slurp(dir_ / "I.err").find("--resume"), std::string::npos) << slurp(dir_ / "I.err");
    EXPECT_TRUE(fs::exists(dir_ / "I" / "checkpoint.clc"));
    const Result resumed_int = crushlab(common + (dir_ / "I").string() + " --threads 1 --resume", dir_);
    ASSERT_EQ(resumed_int.status, 0) << resumed_int.err;
    EXPECT_NE(resumed_int.err.find("resuming from its checkpoint at step"), std::string::npos) << resumed_int.err;
    for (const char* run : {"K", "I"})
        for (const char* file : {"history.csv", "cracks.csv", "vtk/balls.pvd", "vtk/balls_000004.vtu"}) {
            const std::string want = slurp(dir_ / "A" / file);
            ASSERT_GT(want.size(), 100u) << file;
            EXPECT_TRUE(slurp(dir_ / run / file) == want) << run << "/" << file << " differs";
        }
    const std::string breaks = slurp(dir_ / "A" / "cracks.csv");
    EXPECT_GT(std::count(breaks.begin(), breaks.end(), '\n'), 100);
}

TEST_F(Cli, ASecondProcessOnARunDirectoryWaitsForTheFirst) {
    const fs::path c = write("case.toml", kCase);
    const fs::path out = dir_ / "run";
    std::optional<crushlab::RunDirectoryLock> held(std::in_place, out.string());  // as a run in progress holds it
    const std::string cmd = std::string(CRUSHLAB_EXE) + " run " + c.string() + " --out " + out.string() + " --resume --quiet 2>" +
                            (dir_ / "second.err").string() + " & echo $!";
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    int pid = 0;
    ASSERT_EQ(std::fscanf(p, "%d", &pid), 1);
    ::pclose(p);
    for (int i = 0; i < 200 && slurp(dir_ / "second.err").find("waiting") == std::string::npos; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
    EXPECT_NE(slurp(dir_ / "second.err").find("another crushlab process is using it"), std::string::npos) << slurp(dir_ / "second.err");
    EXPECT_FALSE(fs::exists(out / "summary.json"));  // it waits, and writes nothing meanwhile
    held.reset();
    for (int i = 0; i < 2000 && ::kill(pid, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    EXPECT_NE(::kill(pid, 0), 0) << "the second run did not end once the lock was released";
    EXPECT_NE(slurp(out / "summary.json").find("\"status\": \"complete\""), std::string::npos);
}

TEST_F(Cli, AnUnstableRunStopsWithExitThreeAndSaysWhy) {
    // A fixed time step 20 times the critical one: the sphere blows apart at once.
    const fs::path c = write("bp.toml", "[test]\nkind = \"ball_plane\"\n[simulation]\ntime_step_s = 2e-6\n" + kGenesis);
    const Result r = crushlab("run " + c.string() + " --out " + (dir_ / "U").string() + " --threads 1 --cache " +
                                  (dir_ / "cache").string(), dir_);
    EXPECT_EQ(r.status, 3) << r.err;
    EXPECT_NE(r.err.find("step 20: ball "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("time_step_s"), std::string::npos) << r.err;
    const std::string summary = slurp(dir_ / "U" / "summary.json");
    EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos) << summary;
    EXPECT_NE(summary.find("Likely cause"), std::string::npos) << summary;
}

TEST_F(Cli, HostileInputsAreRefusedWithExitTwoNamingTheKeyAndWriteNothing) {
    // Each edit of a valid genesis case, and what the refusal must name (docs/reliability.md lists them).
    auto edit = [](std::string text, const std::string& from, const std::string& to) {
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? text : text.replace(at, from.size(), to);
    };
    const std::string g = kGenesis;
    const std::vector<std::tuple<const char*, std::string, const char*>> cases = {
        {"unknown key", edit(g, "seed = 3", "seed = 3\nsead = 4"), "genesis.sead"},
        {"wrong type", edit(g, "seed = 3", "seed = \"three\""), "genesis.seed"},
        {"negative diameter", edit(g, "ball_diameter_min_m = 1.0e-3", "ball_diameter_min_m = -1.0e-3"), "genesis.ball_diameter_min_m"},
        {"d_min > d_max", edit(g, "ball_diameter_min_m = 1.0e-3", "ball_diameter_min_m = 2.0e-3"), "genesis.ball_diameter_max_m"},
        {"zero modulus", edit(g, "effective_modulus_pa = 8.0e9", "effective_modulus_pa = 0.0"), "flat_joint.effective_modulus_pa"},
        {"negative density", edit(g, "bulk_density_kg_per_m3 = 2650.0", "bulk_density_kg_per_m3 = -5.0"), "genesis.bulk_density_kg_per_m3"},
        {"bulk and grain density", edit(g, "bulk_density_kg_per_m3 = 2650.0", "bulk_density_kg_per_m3 = 2650.0\ngrain_density_kg_per_m3 = 2650.0"),
         "genesis.grain_density_kg_per_m3"},
        {"no density", edit(g, "bulk_density_kg_per_m3 = 2650.0", ""), "genesis.bulk_density_kg_per_m3"},
        {"negative grain density", edit(g, "bulk_density_kg_per_m3 = 2650.0", "grain_density_kg_per_m3 = -5.0"),
         "genesis.grain_density_kg_per_m3"},
        {"negative strength", edit(g, "bond_tensile_strength_pa = 4.0e6", "bond_tensile_strength_pa = -1.0"), "flat_joint.bond_tensile_strength_pa"},
        {"friction angle 90", edit(g, "bond_friction_angle_deg = 30.0", "bond_friction_angle_deg = 90.0"), "flat_joint.bond_friction_angle_deg"},
        {"fraction above 1", g + "bonded_fraction = 1.5\n", "flat_joint.bonded_fraction"},
        {"fractions above 1", g + "bonded_fraction = 0.7\ngapped_fraction = 0.5\n", "flat_joint.gapped_fraction"},
        {"odd sphere facets", edit(g, "seed = 3", "seed = 3\nvessel_facets = 7"), "genesis.vessel_facets"},
        {"negative facets", edit(g, "seed = 3", "seed = 3\nvessel_facets = -12"), "genesis.vessel_facets"},
        {"facets of a box", edit(edit(g, "vessel = \"sphere\"", "vessel = \"box\"\nsize_m = [0.008, 0.008, 0.008]"),
                                 "seed = 3", "seed = 3\nvessel_facets = 12"), "genesis.vessel_facets"},
        {"facet rotation without facets", edit(g, "seed = 3", "seed = 3\nvessel_facet_rotation_deg = 15.0"),
         "genesis.vessel_facet_rotation_deg"},
        {"unknown packing", edit(g, "seed = 3", "seed = 3\npacking = \"brick\""), "genesis.packing"},
        {"carving an imported list", edit(g, "seed = 3", "seed = 3\npacking = \"block\"\nimport_file = \"balls.xyzr\""),
         "genesis.packing"},
        {"empty vessel", edit(g, "diameter_m = 0.008", "diameter_m = 0.0"), "genesis.diameter_m"},
        {"beyond memory", edit(g, "diameter_m = 0.008", "diameter_m = 5.0"), "memory available"},
        {"not TOML", edit(g, "seed = 3", "seed = = 3"), "not valid TOML"},
    };
    for (const auto& [what, text, expected] : cases) {
        const fs::path c = write("hostile.toml", text);
        const fs::path out = dir_ / "out";
        const Result r = crushlab("genesis " + c.string() + " --out " + (out / "s.clb").string(), dir_);
        EXPECT_EQ(r.status, 2) << what << ": " << r.err;
        EXPECT_NE(r.err.find(expected), std::string::npos) << what << ": " << r.err;
        EXPECT_NE(r.err.find("hostile.toml"), std::string::npos) << what << ": " << r.err;
        EXPECT_FALSE(fs::exists(out)) << what << ": something was written";
    }
    // The same refusal in a lab-test case, before any run directory is made.
    const fs::path lab = write("lab.toml", "[test]\nkind = \"ball_plane\"\n" + edit(g, "diameter_m = 0.008", "diameter_m = 5.0"));
    const Result r = crushlab("run " + lab.string() + " --out " + (dir_ / "run").string(), dir_);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "run"));
}

TEST_F(Cli, BenchPrintsJsonOnStdout) {
    const Result r = crushlab("bench --balls 300 --steps 20 --threads 1", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("\"ball_steps_per_second\""), std::string::npos);
    EXPECT_NE(r.out.find("\"balls\": 300"), std::string::npos);
}

// The bench writes the balls it built, and steps them again from the file with the reference deck's frozen
// shell: the frozen count is the one the shell rule gives on the written balls (counted here).
TEST_F(Cli, BenchWritesItsPackingAndFreezesItsShell) {
    const fs::path packing = dir_ / "box.xyzr";
    const Result w = crushlab("bench --balls 300 --steps 2 --threads 1 --write-packing " + packing.string(), dir_);
    ASSERT_EQ(w.status, 0) << w.err;
    std::ifstream in(packing);
    std::vector<std::array<double, 5>> balls;  // x y z r (enlarged by 0.5 %, as the bench does), r as written
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream f(line);
        std::array<double, 5> b{};
        ASSERT_TRUE(f >> b[0] >> b[1] >> b[2] >> b[4]) << line;
        b[3] = b[4] * 1.005;
        balls.push_back(b);
    }
    ASSERT_EQ(balls.size(), 300u);
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    for (const auto& b : balls) {
        lo_x = std::min(lo_x, b[0] - b[4]), hi_x = std::max(hi_x, b[0] + b[4]);
        lo_y = std::min(lo_y, b[1] - b[4]), hi_y = std::max(hi_y, b[1] + b[4]);
    }
    const double cx = 0.5 * (lo_x + hi_x), cy = 0.5 * (lo_y + hi_y), shell = 1.5e-3;
    double r_cyl = 0, z_lo = 1e300, z_hi = -1e300;
    for (const auto& b : balls) {
        r_cyl = std::max(r_cyl, std::hypot(b[0] - cx, b[1] - cy) + b[3]);
        z_lo = std::min(z_lo, b[2] - b[3]), z_hi = std::max(z_hi, b[2] + b[3]);
    }
    std::size_t frozen = 0;
    for (const auto& b : balls)
        frozen += !(std::hypot(b[0] - cx, b[1] - cy) < r_cyl - shell && b[2] > z_lo + shell && b[2] < z_hi - shell);
    ASSERT_GT(frozen, 0u);
    ASSERT_LT(frozen, 300u);
    const Result r = crushlab("bench --packing " + packing.string() + " --frozen-shell 1.5e-3 --steps 2 --threads 1", dir_);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("\"frozen_balls\": " + std::to_string(frozen) + ","), std::string::npos) << r.out;
    const Result bad = crushlab("bench --model flat_joint --frozen-shell 1e-3 --steps 1", dir_);
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("--frozen-shell"), std::string::npos) << bad.err;
}

}  // namespace
