#pragma once
/// \file Error types. Physics code never throws these; the input and command layers do.
#include <stdexcept>
#include <string>

namespace crushlab {

/// Bad user input (case file, command-line value, specimen file). The command line turns it into
/// exit status 2 before any output is written.
class InputError : public std::runtime_error {
public:
    /// file: the file at fault (may be empty); line: 1-based line, 0 when unknown; key: the dotted key
    /// path (may be empty); message: what is wrong and what is allowed.
    InputError(std::string file, int line, std::string key, const std::string& message)
        : std::runtime_error(format(file, line, key, message)),
          file_(std::move(file)), line_(line), key_(std::move(key)) {}

    const std::string& file() const { return file_; }
    int line() const { return line_; }
    const std::string& key() const { return key_; }

private:
    static std::string format(const std::string& file, int line, const std::string& key,
                              const std::string& message) {
        std::string where = file;
        if (line > 0) where += (where.empty() ? "line " : ":") + std::to_string(line);
        if (!key.empty()) where += (where.empty() ? "" : ": ") + std::string("key '") + key + "'";
        return where.empty() ? message : where + ": " + message;
    }
    std::string file_;
    int line_ = 0;
    std::string key_;
};

}  // namespace crushlab
