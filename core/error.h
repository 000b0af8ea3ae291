// Errors raised at the edges (parsing, I/O). InputError means the user's input is bad:
// the CLI prints "blanch: error: <file>[:<line>]: <what>" and exits 2. Anything else exits 1.
#pragma once
#include <stdexcept>
#include <string>

namespace blanch {

class InputError : public std::runtime_error {
  public:
    InputError(std::string file, int line, const std::string& what)
        : std::runtime_error(what), file_(std::move(file)), line_(line) {}
    InputError(std::string file, const std::string& what) : InputError(std::move(file), 0, what) {}
    const std::string& file() const { return file_; }
    int line() const { return line_; }  // 0 when the error is not tied to a line
    /// "<file>[:<line>]: <what>"
    std::string message() const {
        std::string m = file_;
        if (line_ > 0) m += ":" + std::to_string(line_);
        if (!m.empty()) m += ": ";
        return m + what();
    }

  private:
    std::string file_;
    int line_;
};

/// A bad command line (unknown flag, missing value): exit 2 with a usage hint.
class UsageError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace blanch
