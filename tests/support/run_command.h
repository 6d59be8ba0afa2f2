// Runs a program (no shell) and captures its exit code, stdout and stderr, for end-to-end tests.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace skinbake::test {

struct CommandResult {
  int exit_code = -1;  // -1 when killed by a signal
  std::string out;
  std::string err;
  long max_rss_kb = 0;  // the program's own peak resident set size (support/peak_rss.cpp)
};

// `env` entries ("NAME=value") are added to the child's environment.
CommandResult run_command(const std::vector<std::string>& argv,
                          const std::vector<std::string>& env = {});

// Like run_skinbake, but sends `signal` to the child `seconds` after it started (if it still
// runs) or, given `after_file`, `seconds` after that file appeared (so that a slow start, as under
// the sanitizer on a loaded machine, cannot take the signal before skinbake handles it);
// exit_code is -1 when the signal killed it.
CommandResult run_skinbake_then_signal(const std::vector<std::string>& args, double seconds,
                                       int signal, const std::filesystem::path& after_file = {});

// run_command({skinbake_binary(), args...})
CommandResult run_skinbake(const std::vector<std::string>& args,
                           const std::vector<std::string>& env = {});

}  // namespace skinbake::test
