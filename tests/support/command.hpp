#pragma once
// Running the crushlab executable from a test: exit status, stderr and stdout.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

namespace crushlab::test {

struct Result {
    int status;
    std::string err, out;
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Runs `crushlab args` with stdout and stderr captured in dir.
inline Result crushlab(const std::string& args, const std::filesystem::path& dir) {
    const std::filesystem::path err = dir / "stderr.txt", out = dir / "stdout.txt";
    const std::string cmd = std::string(CRUSHLAB_EXE) + " " + args + " >" + out.string() + " 2>" + err.string();
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(err), slurp(out)};
}

/// A fixture with an empty folder of its own, <tmp>/<prefix><test name>, removed afterwards.
class FolderTest : public ::testing::Test {
protected:
    explicit FolderTest(std::string prefix) : prefix_(std::move(prefix)) {}
    void SetUp() override {
        // The process id too: two suites run at once (a build and a sanitizer build) must not share a folder.
        dir_ = std::filesystem::temp_directory_path() /
               (prefix_ + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
                std::to_string(::getpid()));
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::filesystem::path write(const std::string& name, const std::string& text) {
        std::ofstream(dir_ / name) << text;
        return dir_ / name;
    }
    std::string prefix_;
    std::filesystem::path dir_;
};

}  // namespace crushlab::test
