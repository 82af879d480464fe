#pragma once
/// \file Run directories and rename-atomic file writes.
#include <string>

namespace crushlab {

/// Writes content to path through a temporary file in the same directory renamed over path, so that a
/// reader sees either the old file or the whole new one. Throws std::runtime_error on failure.
void write_file_atomic(const std::string& path, const std::string& content);

/// The whole content of a file. Throws InputError naming the file when it cannot be read.
std::string read_file(const std::string& path);

/// Creates the run directory (and parents) if needed. Throws std::runtime_error on failure.
void make_run_directory(const std::string& path);

/// An exclusive lock on a run directory (created if needed) for as long as it lives: a second crushlab
/// process on the same directory waits for the first to finish (and says so). A directory it made and
/// that is still empty when it goes is removed again. Throws std::runtime_error
/// when the directory cannot be made or locked.
class RunDirectoryLock {
public:
    explicit RunDirectoryLock(const std::string& path);
    ~RunDirectoryLock();
    RunDirectoryLock(const RunDirectoryLock&) = delete;
    RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;

private:
    std::string path_;
    bool created_ = false;
    int fd_ = -1;
};

/// What to do with a run directory that already has content.
enum class ExistingRun { Refuse, Replace, Resume };

/// Prepares a run directory before a run writes into it. Absent or empty: created, with a `.crushlab-run`
/// marker. With content: Refuse throws InputError (give --force or --resume); Replace empties it, but only
/// if it is a crushlab run directory (the marker or a summary.json), else InputError; Resume keeps it.
/// Returns true when it holds a summary.json whose status is "complete" (a resumed run has nothing to do).
bool prepare_run_directory(const std::string& path, ExistingRun policy);

}  // namespace crushlab
