#include "io/case_file.hpp"
#include "io/material_tables.hpp"

#include <unistd.h>
#include <gtest/gtest.h>

#include "session/calibrate.hpp"
#include "core/error.hpp"

namespace crushlab {
namespace {

const char* kGood = R"(title = "two balls"
[simulation]
steps = 100
damping = 0.7
gravity_m_per_s2 = [0, 0, -9.81]

[linear]
effective_modulus_pa = 1e8
stiffness_ratio = 1.5
friction = 0.5

[[balls]]
id = 4
position_m = [0, 0, 0.001]
radius_m = 0.001
density_kg_per_m3 = 2650
applied_force_n = [0, 0, -1]
[balls.prescribed]
velocity_x_m_per_s = 0.25
spin_z_rad_per_s = 0

[[balls]]
id = 9
position_m = [0.01, 0, 0.001]
radius_m = 0.001
density_kg_per_m3 = 2650
[balls.rigid_rotation]
axis = [0, 0, 2]
point_m = [0, 0, 0]
rate_rad_per_s = 3.0

[[walls]]
name = "floor"
point_m = [0, 0, 0]
normal = [0, 0, 1]

[[walls]]
name = "top"
shape = "disk"
point_m = [0, 0, 0.01]
normal = [0, 0, -1]
radius_m = 0.02
velocity_m_per_s = [0, 0, -0.01]

[output]
history = ["step", "time", "wall_force:top", "ball_contact_force:9"]
history_every_steps = 10
)";

TEST(CaseFile, ReadsEveryPart) {
    const CaseConfig c = parse_case(kGood, "good.toml");
    EXPECT_EQ(c.title, "two balls");
    EXPECT_EQ(c.stop.steps, 100u);
    EXPECT_EQ(c.settings.damping, 0.7);
    EXPECT_EQ(c.settings.gravity_m_per_s2.z, -9.81);
    EXPECT_EQ(c.settings.linear.stiffness_ratio, 1.5);
    ASSERT_EQ(c.balls.size(), 2u);
    EXPECT_EQ(c.balls[0].fixed, kFixVelocityX | kFixSpinZ);
    EXPECT_EQ(c.balls[0].velocity_m_per_s.x, 0.25);
    ASSERT_TRUE(c.balls[1].rotation.has_value());
    EXPECT_EQ(c.balls[1].rotation->axis.z, 1.0);  // normalised
    ASSERT_EQ(c.walls.size(), 2u);
    EXPECT_EQ(c.walls[1].shape, WallShape::Disk);
    EXPECT_EQ(c.walls[1].velocity_m_per_s.z, -0.01);
    ASSERT_EQ(c.output.history.size(), 4u);
    EXPECT_EQ(c.output.history[2].wall, "top");
    EXPECT_EQ(c.output.history[3].ball, 9u);
}

struct BadCase {
    const char* name;
    std::string from, to;  // replace `from` in the good case by `to`
    std::string key;       // the key the message must name
    std::string words;     // and a word of what is allowed
};

void PrintTo(const BadCase& b, std::ostream* os) { *os << b.name; }

class BadCaseFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCaseFile, NamesFileLineAndKey) {
    const BadCase b = GetParam();
    std::string text = kGood;
    const auto at = text.find(b.from);
    ASSERT_NE(at, std::string::npos) << b.from;
    text.replace(at, b.from.size(), b.to);
    try {
        parse_case(text, "bad.toml");
        FAIL() << "accepted: " << b.name;
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("bad.toml"), std::string::npos) << msg;
        EXPECT_NE(msg.find(b.key), std::string::npos) << msg;
        EXPECT_NE(msg.find(b.words), std::string::npos) << msg;
        EXPECT_GT(e.line(), 0) << msg;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, BadCaseFile,
    ::testing::Values(
        BadCase{"unknown key", "damping = 0.7", "dampnig = 0.7", "simulation.dampnig", "not a known key"},
        BadCase{"wrong type", "steps = 100", "steps = \"100\"", "simulation.steps", "integer"},
        BadCase{"missing required", "effective_modulus_pa = 1e8\n", "", "linear.effective_modulus_pa", "required"},
        BadCase{"negative radius", "radius_m = 0.001\ndensity_kg_per_m3 = 2650\napplied", "radius_m = -0.001\ndensity_kg_per_m3 = 2650\napplied",
                "balls[0].radius_m", "> 0"},
        BadCase{"zero modulus", "effective_modulus_pa = 1e8", "effective_modulus_pa = 0", "linear.effective_modulus_pa", "> 0"},
        BadCase{"damping out of range", "damping = 0.7", "damping = 1.5", "simulation.damping", "[0, 1)"},
        BadCase{"bad shape", "shape = \"disk\"", "shape = \"circle\"", "walls[1].shape", "\"rectangle\""},
        BadCase{"vector size", "normal = [0, 0, 1]", "normal = [0, 1]", "walls[0].normal", "3 numbers"},
        BadCase{"zero normal", "normal = [0, 0, 1]", "normal = [0, 0, 0]", "walls[0].normal", "non-zero"},
        BadCase{"duplicate id", "id = 9", "id = 4", "balls[1].id", "unique"},
        BadCase{"unknown prescribed", "spin_z_rad_per_s = 0", "spin_w_rad_per_s = 0", "balls[0].prescribed.spin_w_rad_per_s", "not a known key"},
        BadCase{"unknown history wall", "wall_force:top", "wall_force:lid", "output.history", "does not define"},
        BadCase{"unknown history item", "\"time\"", "\"clock\"", "output.history", "allowed"},
        BadCase{"steps and duration", "steps = 100", "steps = 100\nduration_s = 1.0", "duration_s", "exactly one"},
        BadCase{"negative time step", "steps = 100", "steps = 100\ntime_step_s = -1e-6", "simulation.time_step_s", "> 0"},
        BadCase{"not TOML", "[linear]", "[linear", "", "not valid TOML"}),
    [](const auto& param_info) {
        std::string n = param_info.param.name;
        for (char& ch : n) if (ch == ' ') ch = '_';
        return n;
    });

}  // namespace
}  // namespace crushlab

#include <filesystem>
#include <fstream>

#include "io/genesis_case.hpp"
#include "io/lab_case.hpp"
#include "io/run_directory.hpp"

namespace crushlab {
namespace {

TEST(BallList, ReadsCsvAndPlainXyzrAndNamesTheBadLine) {
    const auto dir = std::filesystem::temp_directory_path() / ("crushlab_ball_list_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto csv = dir / "crushlab_balls.csv", xyzr = dir / "crushlab_balls.xyzr", bad = dir / "crushlab_bad.xyzr";
    std::ofstream(csv) << "x_m,y_m,z_m,radius_m\n0,0,0,0.001\n0.002,0,0,0.0015\n";
    std::ofstream(xyzr) << "# exported\n0 0 0 0.001\n\n0.002 0 0 0.0015  # last\n";
    std::ofstream(bad) << "0 0 0 0.001\n0.002 0 0\n";
    const auto a = read_ball_list(csv.string()), b = read_ball_list(xyzr.string());
    ASSERT_EQ(a.size(), 2u);
    EXPECT_EQ(a, b);
    EXPECT_EQ(a[1][3], 0.0015);
    try {
        read_ball_list(bad.string());
        FAIL() << "accepted a short row";
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 2);
        EXPECT_NE(std::string(e.what()).find("four numbers"), std::string::npos);
    }
}

}  // namespace
}  // namespace crushlab

namespace crushlab {
namespace {

TEST(Examples, EveryExampleCaseIsValid) {
    namespace fs = std::filesystem;
    std::size_t cases = 0;
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(CRUSHLAB_SOURCE_DIR) / "examples")) {
        if (entry.path().extension() != ".toml") continue;
        const std::string path = entry.path().string();
        const std::string text = read_file(path);
        const bool calibration = text.find("\n[[factor]]") != std::string::npos;
        const bool lab = !calibration && is_lab_case_text(text);
        const bool genesis = !lab && !calibration && text.find("\n[genesis]") != std::string::npos;
        // A material file (`paper --material`, a calibration's base.material): the material tables only.
        const bool material = !lab && !calibration && !genesis && text.find("\n[simulation]") == std::string::npos;
        EXPECT_NO_THROW(calibration ? (void)parse_calibration(text, path)
                        : lab       ? (void)load_lab_case(path)
                        : genesis   ? (void)load_genesis_case(path)
                        : material  ? (void)load_material_file(path)
                                    : (void)load_case(path))
            << path;
        ++cases;
    }
    EXPECT_GE(cases, 10u);
}

}  // namespace
}  // namespace crushlab
