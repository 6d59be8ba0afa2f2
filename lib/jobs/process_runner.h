// Runs command lines as child processes, a few at a time: how `skinbake batch` runs its tasks.
// A child per task keeps one task's crash, GL context or memory from touching the others.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace skinbake {

struct ProcessResult {
  int exit_code = 0;  // the child's exit status, or 128 + signal when a signal ended it
  int signal = 0;     // the signal that ended it, or 0
  double seconds = 0;
  std::string output;  // its stdout and stderr, interleaved, the last 64 KiB
};

// Runs every argv ([0]: the program, looked up in PATH when it has no '/'), at most `parallel` at
// once, with stdin from /dev/null. `done(index, result)` runs on this thread as each ends. On a
// stop request (core/stop_signal.h) the running children get that signal, none start, and
// Interrupted is thrown once they have ended.
void run_processes(const std::vector<std::vector<std::string>>& argvs, int parallel,
                   const std::function<void(size_t, const ProcessResult&)>& done);

}  // namespace skinbake
