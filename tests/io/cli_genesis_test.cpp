// `crushlab genesis` and `crushlab info` as a user meets them: the specimen file and its report, a bad key,
// and a genesis stopped or interrupted and continued by the same command (docs/genesis.md, "Interrupted
// genesis").
#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/command.hpp"
#include "support/small_genesis.hpp"

namespace {

namespace fs = std::filesystem;

using crushlab::test::crushlab;
using crushlab::test::kGenesis;
using crushlab::test::Result;
using crushlab::test::slurp;

class CliGenesis : public crushlab::test::FolderTest {
protected:
    CliGenesis() : FolderTest("crushlab_cli_genesis_") {}
};

TEST_F(CliGenesis, GenesisWritesASpecimenThatInfoReads) {
    const fs::path c = write("g.toml", kGenesis);
    const fs::path clb = dir_ / "out" / "s.clb";
    const Result g = crushlab("genesis " + c.string() + " --out " + clb.string() + " --threads 1", dir_);
    ASSERT_EQ(g.status, 0) << g.err;
    EXPECT_TRUE(g.out.empty());
    EXPECT_NE(g.err.find("] bonding "), std::string::npos) << g.err;
    EXPECT_TRUE(fs::exists(dir_ / "out" / "s.genesis.json"));
    const Result info = crushlab("info " + clb.string() + " --json", dir_);
    ASSERT_EQ(info.status, 0) << info.err;
    for (const char* key : {"\"balls\"", "\"joints\"", "\"porosity\"", "\"l_over_d\"", "\"seed\": 3"})
        EXPECT_NE(info.out.find(key), std::string::npos) << key << " in " << info.out;
    // A damaged copy is refused with exit status 2.
    const std::string bytes = slurp(clb);
    std::ofstream(dir_ / "cut.clb", std::ios::binary) << bytes.substr(0, bytes.size() - 100);
    const Result cut = crushlab("info " + (dir_ / "cut.clb").string(), dir_);
    EXPECT_EQ(cut.status, 2);
    EXPECT_NE(cut.err.find("truncated"), std::string::npos) << cut.err;
}

/// The report of `crushlab info --json` without its wall time, the one field a resumed genesis may change.
std::string report_without_wall_time(const std::string& json) {
    nlohmann::json j = nlohmann::json::parse(json);
    j.erase("wall_time_s");
    return j.dump();
}

TEST_F(CliGenesis, AStoppedOrInterruptedGenesisContinuesWithTheSameCommand) {
    const fs::path c = write("g.toml", kGenesis);
    const fs::path clb = dir_ / "s.clb", checkpoint = dir_ / "s.genesis.clc";
    const std::string command = "genesis " + c.string() + " --out " + clb.string() + " --threads 1";
    // --stop-at-step: the packing stops at its next boundary, checkpointed, with exit status 0.
    const Result stopped = crushlab(command + " --stop-at-step 1500", dir_);
    ASSERT_EQ(stopped.status, 0) << stopped.err;
    EXPECT_NE(stopped.err.find("genesis stopped at step 1501"), std::string::npos) << stopped.err;
    EXPECT_NE(stopped.err.find("(--stop-at-step). The same command continues it"), std::string::npos) << stopped.err;
    EXPECT_TRUE(fs::exists(checkpoint));
    EXPECT_FALSE(fs::exists(clb));
    // SIGTERM once the packing has resumed (its signal handler is in place by then; some 1,500 steps are
    // left): the next boundary stops it, checkpointed, with exit status 128 + 15.
    const fs::path err = dir_ / "term.err";
    const std::string script = "OMP_WAIT_POLICY=PASSIVE " + std::string(CRUSHLAB_EXE) + " " + command + " 2>" + err.string() +
                               " & pid=$!; n=0; while ! grep -q \"] resume\" " + err.string() +
                               " && [ $n -lt 2000 ]; do sleep 0.005; n=$((n+1)); done; kill -TERM $pid; " +
                               "wait $pid; echo $? > " + (dir_ / "term.rc").string();
    ASSERT_EQ(std::system(("sh -c '" + script + "'").c_str()), 0);
    const std::string term = slurp(dir_ / "term.err");
    EXPECT_EQ(std::stoi(slurp(dir_ / "term.rc")), 128 + SIGTERM) << term;
    EXPECT_NE(term.find("] resume   from a checkpoint at step 1501"), std::string::npos) << term;
    EXPECT_NE(term.find("(SIGTERM). The same command continues it"), std::string::npos) << term;
    // The same command finishes it; the specimen is an uninterrupted genesis's.
    const Result done = crushlab(command, dir_);
    ASSERT_EQ(done.status, 0) << done.err;
    EXPECT_NE(done.err.find("] resume "), std::string::npos) << done.err;
    EXPECT_FALSE(fs::exists(checkpoint));
    ASSERT_EQ(crushlab("genesis " + c.string() + " --out " + (dir_ / "fresh.clb").string() + " --threads 1", dir_).status, 0);
    const Result a = crushlab("info " + clb.string() + " --json", dir_), b = crushlab("info " + (dir_ / "fresh.clb").string() + " --json", dir_);
    ASSERT_EQ(a.status, 0);
    ASSERT_EQ(b.status, 0);
    EXPECT_EQ(report_without_wall_time(a.out), report_without_wall_time(b.out));
}

TEST_F(CliGenesis, GenesisWithABadKeyExitsTwoAndWritesNothing) {
    std::string text = kGenesis;
    text.replace(text.find("seed = 3"), 8, "sead = 3");
    const fs::path c = write("bad.toml", text);
    const Result g = crushlab("genesis " + c.string() + " --out " + (dir_ / "x.clb").string(), dir_);
    EXPECT_EQ(g.status, 2);
    EXPECT_NE(g.err.find("genesis.sead"), std::string::npos) << g.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.clb"));
}

}  // namespace
