// `calibrate --executor slurm` on a real one-node Slurm (tools/slurm-local.sh: Debian's slurm-wlm and munge,
// started for each test and stopped whatever happens): an L9 design killed mid-way (SIGKILL of the collector)
// and resumed gives the local executor's runs.csv and ANOVA; bad submissions end with their cause.
// Slow tier: a few minutes on 2 cores.
#include <unistd.h>
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/command.hpp"
#include "support/tiny_calibration.hpp"

namespace {

namespace fs = std::filesystem;

const std::string& kTiny = crushlab::test::kTinyCalibration;

/// runs.csv without its wall-time column.
std::string without_wall_time(const fs::path& p) {
    std::istringstream in(crushlab::test::slurp(p));
    std::string line, out;
    while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
}

int rows(const fs::path& csv) {
    std::istringstream in(crushlab::test::slurp(csv));
    std::string line;
    int n = -1;
    while (std::getline(in, line)) ++n;
    return n;
}

class SlurmCalibration : public crushlab::test::FolderTest {
protected:
    SlurmCalibration() : FolderTest("crushlab_slurm_") {}
    void SetUp() override {
        FolderTest::SetUp();
        // A short path: munge's socket lives there (108 characters at most).
        slurm_ = fs::path("/tmp") / ("crushlab-slurm-" + std::to_string(::getpid()));
        const std::string start = std::string(CRUSHLAB_SOURCE_DIR) + "/tools/slurm-local.sh start " + slurm_.string() + " " +
                                  std::to_string(::getpid()) + " > " + (dir_ / "slurm-start.txt").string() + " 2>&1";
        const int raw = std::system(start.c_str());
        started_ = WIFEXITED(raw) && WEXITSTATUS(raw) == 0;
        ASSERT_TRUE(started_) << "the one-node Slurm did not start (tools/install-deps.sh --slurm installs it):\n"
                              << crushlab::test::slurp(dir_ / "slurm-start.txt");
        ::setenv("SLURM_CONF", (slurm_ / "slurm.conf").c_str(), 1);
    }
    void TearDown() override {
        // Always, and before the folder goes: the daemons stop (the watcher would stop them too).
        const std::string stop = std::string(CRUSHLAB_SOURCE_DIR) + "/tools/slurm-local.sh stop " + slurm_.string() + " > /dev/null 2>&1";
        EXPECT_EQ(std::system(stop.c_str()), 0);
        ::unsetenv("SLURM_CONF");
        fs::remove_all(slurm_);
        FolderTest::TearDown();
    }
    /// The tasks Slurm still lists.
    int queued() const {
        FILE* p = ::popen("squeue -h -r -o %i 2>/dev/null | wc -l", "r");
        int n = -1;
        if (p) {
            if (std::fscanf(p, "%d", &n) != 1) n = -1;
            ::pclose(p);
        }
        return n;
    }
    fs::path slurm_;
    bool started_ = false;
};

TEST_F(SlurmCalibration, AKilledAndResumedCalibrationGivesTheLocalExecutorsRunsTableAndAnova) {
    const fs::path f = write("tiny.toml", kTiny);
    const std::string cache = " --cache " + (dir_ / "cache").string();
    const auto local = crushlab::test::crushlab("calibrate " + f.string() + " --out " + (dir_ / "local").string() + " --quiet" + cache, dir_);
    ASSERT_EQ(local.status, 0) << local.err;

    // Through Slurm, with a cache of its own (its genesis job builds the specimen again): killed (SIGKILL: no
    // chance to cancel anything) once a run is in runs.csv.
    const fs::path cut = dir_ / "slurm";
    const std::string slurm = " --executor slurm --poll 1 --cache " + (dir_ / "slurm-cache").string();
    const std::string cmd = std::string(CRUSHLAB_EXE) + " calibrate " + f.string() + " --out " + cut.string() + slurm + " > " +
                            (dir_ / "first.txt").string() + " 2>&1 & echo $!";
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    int pid = 0;
    ASSERT_EQ(std::fscanf(p, "%d", &pid), 1);
    ::pclose(p);
    for (int i = 0; i < 6000 && rows(cut / "runs.csv") < 1 && ::kill(pid, 0) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    const std::string first = crushlab::test::slurp(dir_ / "first.txt");
    ASSERT_GE(rows(cut / "runs.csv"), 1) << first;
    ASSERT_LT(rows(cut / "runs.csv"), 9) << "the calibration finished before it could be killed\n" << first;
    EXPECT_NE(first.find("submitted genesis array"), std::string::npos) << first;
    EXPECT_NE(first.find("after the genesis job"), std::string::npos) << first;
    const int left = queued();

    const auto resumed = crushlab::test::crushlab("calibrate " + f.string() + " --out " + cut.string() + slurm + " --resume", dir_);
    ASSERT_EQ(resumed.status, 0) << resumed.err << crushlab::test::slurp(cut / "runs.csv");
    if (left > 0) {
        EXPECT_NE(resumed.err.find("adopted"), std::string::npos) << left << " tasks were queued\n" << resumed.err;
    }
    EXPECT_EQ(without_wall_time(cut / "runs.csv"), without_wall_time(dir_ / "local" / "runs.csv"));
    EXPECT_EQ(crushlab::test::slurp(cut / "anova_tensile_strength_pa.csv"),
              crushlab::test::slurp(dir_ / "local" / "anova_tensile_strength_pa.csv"));
    EXPECT_EQ(crushlab::test::slurp(cut / "anova.json"), crushlab::test::slurp(dir_ / "local" / "anova.json"));

    // Never a run twice: every run and the specimen were in one submission only, and each run's own status
    // file says its task ended with exit status 0.
    const nlohmann::json jobs = nlohmann::json::parse(crushlab::test::slurp(cut / "slurm" / "jobs.json"));
    std::map<std::string, int> submitted;
    for (const auto& s : jobs["submissions"]) {
        EXPECT_FALSE(s["id"].get<std::string>().empty());
        for (const auto& item : s["items"]) ++submitted[item.get<std::string>()];
    }
    EXPECT_EQ(submitted.size(), 10u) << jobs.dump(1);  // nine runs and one specimen
    for (const auto& [item, n] : submitted) {
        EXPECT_EQ(n, 1) << item << " was submitted " << n << " times";
        const nlohmann::json status = nlohmann::json::parse(crushlab::test::slurp(cut / (item + ".status")));
        EXPECT_EQ(status["state"], "exited") << item;
        EXPECT_EQ(status["exit_code"], 0) << item;
    }
}

TEST_F(SlurmCalibration, BadSubmissionsEndWithTheirCauseAndLoseNothing) {
    const fs::path f = write("tiny.toml", kTiny);
    const std::string cache = " --cache " + (dir_ / "cache").string();
    // No sbatch on the PATH, a partition that does not exist: exit 2 before anything is written.
    const std::string env_cmd = "env PATH=/nonexistent " + std::string(CRUSHLAB_EXE) + " calibrate " + f.string() + " --out " +
                                (dir_ / "a").string() + " --executor slurm > /dev/null 2> " + (dir_ / "path.txt").string();
    const int raw = std::system(env_cmd.c_str());
    EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 2);
    EXPECT_NE(crushlab::test::slurp(dir_ / "path.txt").find("sbatch"), std::string::npos) << crushlab::test::slurp(dir_ / "path.txt");
    EXPECT_FALSE(fs::exists(dir_ / "a"));
    const auto partition = crushlab::test::crushlab(
        "calibrate " + f.string() + " --out " + (dir_ / "a").string() + " --executor slurm --partition nowhere", dir_);
    EXPECT_EQ(partition.status, 2) << partition.err;
    EXPECT_NE(partition.err.find("--partition"), std::string::npos) << partition.err;
    EXPECT_NE(partition.err.find("'nowhere' is not a partition"), std::string::npos) << partition.err;
    EXPECT_FALSE(fs::exists(dir_ / "a"));

    // Killed for memory: with each run building its own specimen (no genesis job) and 4 MB a task, every task
    // is killed; every run keeps its row, failed with the cause, and the exit status is 1.
    std::string own = kTiny;
    own.replace(own.find("tests = [\"brazilian\"]\n"), 22, "tests = [\"brazilian\"]\nreuse_specimens = false\n");
    const fs::path g = write("own.toml", own);
    const auto killed = crushlab::test::crushlab(
        "calibrate " + g.string() + " --out " + (dir_ / "mem").string() + " --executor slurm --poll 1 --task-memory 4M" + cache, dir_);
    EXPECT_EQ(killed.status, 1) << killed.err;
    const std::string table = crushlab::test::slurp(dir_ / "mem" / "runs.csv");
    EXPECT_EQ(rows(dir_ / "mem" / "runs.csv"), 9) << table;
    std::istringstream in(table);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
        EXPECT_NE(line.find("failed (brazilian): killed by Slurm for exceeding its memory limit of 4 MB"), std::string::npos) << line;
    EXPECT_NE(killed.err.find("9 of 9 runs failed"), std::string::npos) << killed.err;
}

}  // namespace
