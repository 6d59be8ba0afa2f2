// Errors that cross the library boundary. Each carries a one-line, user-facing message
// (naming the file and what is wrong) and maps to one of the documented exit codes.
#pragma once

#include <stdexcept>
#include <string>

namespace skinbake {

// Process exit codes shared by every subcommand (SPEC.md, "Exit codes").
enum class ExitCode : int {
  kSuccess = 0,
  kRegression = 1,    // a comparison found a regression
  kBadInput = 2,      // bad usage or bad input asset
  kNoGlContext = 3,   // no usable GL context
  kOutputFailed = 4,  // an output could not be written
};

// Base of every skinbake exception; what() is the message shown to the user.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

// The input asset (or a command-line value) is missing, unreadable or malformed.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(ExitCode::kBadInput, message) {}
};

// An output file or folder could not be written.
class OutputError : public Error {
 public:
  explicit OutputError(const std::string& message) : Error(ExitCode::kOutputFailed, message) {}
};

}  // namespace skinbake
