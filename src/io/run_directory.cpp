#include "io/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>

#include "core/error.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace crushlab {

void write_file_atomic(const std::string& path, const std::string& content) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("cannot write " + tmp);
        out.write(content.data(), static_cast<std::streamsize>(content.size()));
        out.flush();
        if (!out) {
            std::remove(tmp.c_str());
            throw std::runtime_error("writing " + path + " failed (disk full?)");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
    }
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in || std::filesystem::is_directory(path))
        throw InputError(path, 0, "", "cannot be read (no such file, or no permission)");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void make_run_directory(const std::string& path) {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec) throw std::runtime_error("cannot create run directory " + path + ": " + ec.message());
}

RunDirectoryLock::RunDirectoryLock(const std::string& path) : path_(path) {
    bool said = false;
    for (;;) {
        created_ = !std::filesystem::exists(path);
        make_run_directory(path);
        fd_ = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (fd_ < 0) throw std::runtime_error("cannot open run directory " + path);
        if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
            if (!said)
                std::fprintf(stderr, "%s: another crushlab process is using it; waiting for it to finish\n", path.c_str());
            said = true;
            if (::flock(fd_, LOCK_EX) != 0) {
                ::close(fd_);
                fd_ = -1;
                throw std::runtime_error("cannot lock run directory " + path);
            }
        }
        // The process this one waited for may have removed the directory it had made and left empty (a
        // refused start): the lock then holds a directory no longer at `path`. Lock the one there now.
        struct stat held {}, there {};
        if (::fstat(fd_, &held) == 0 && ::stat(path.c_str(), &there) == 0 && held.st_dev == there.st_dev &&
            held.st_ino == there.st_ino)
            return;
        ::close(fd_);
        fd_ = -1;
    }
}

RunDirectoryLock::~RunDirectoryLock() {
    // A directory this lock made and that is still empty goes, while the lock is still held: a process
    // waiting on it then finds it gone (and makes its own) instead of starting in a directory removed
    // under it.
    std::error_code ec;
    if (created_ && std::filesystem::is_empty(path_, ec)) std::filesystem::remove(path_, ec);  // a refused start leaves nothing
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

bool prepare_run_directory(const std::string& path, ExistingRun policy) {
    namespace fs = std::filesystem;
    const fs::path dir(path);
    std::error_code ec;
    const bool exists = fs::exists(dir, ec);
    if (exists && !fs::is_directory(dir, ec)) throw InputError(path, 0, "--out", "exists and is not a directory");
    const bool has_content = exists && !fs::is_empty(dir, ec);
    if (has_content) {
        const bool ours = fs::exists(dir / ".crushlab-run") || fs::exists(dir / "summary.json");
        if (policy == ExistingRun::Refuse)
            throw InputError(path, 0, "--out",
                             "exists and is not empty: give --force to replace it, --resume to continue it, or another "
                             "directory");
        if (policy == ExistingRun::Replace) {
            if (!ours)
                throw InputError(path, 0, "--out",
                                 "is not a crushlab run directory (no .crushlab-run or summary.json): refusing to "
                                 "replace it with --force");
            // Emptied, not removed: the folder itself (and a lock held on it) stays.
            for (const auto& entry : fs::directory_iterator(dir, ec)) {
                fs::remove_all(entry.path(), ec);
                if (ec) throw std::runtime_error("cannot remove " + entry.path().string() + ": " + ec.message());
            }
        } else {
            const fs::path summary = dir / "summary.json";
            if (fs::exists(summary)) {
                const std::string text = read_file(summary.string());
                if (text.find("\"status\": \"complete\"") != std::string::npos) return true;
            }
            return false;
        }
    }
    make_run_directory(path);
    write_file_atomic((dir / ".crushlab-run").string(), "crushlab run directory\n");
    return false;
}

}  // namespace crushlab
