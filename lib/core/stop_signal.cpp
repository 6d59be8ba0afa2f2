#include "core/stop_signal.h"

#include <signal.h>
#include <string.h>

#include <atomic>

#include <fmt/format.h>

namespace skinbake {
namespace {

std::atomic<int> requested{0};

void record(int signal) {
  requested.store(signal);
}

}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = record;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A file-size limit (RLIMIT_FSIZE) then fails the write with EFBIG, reported as exit 4,
  // instead of killing the process with SIGXFSZ.
  signal(SIGXFSZ, SIG_IGN);
}

int stop_requested() {
  return requested.load();
}

Interrupted::Interrupted(int signal)
    : Error(static_cast<ExitCode>(128 + signal),
            fmt::format("stopped by SIG{} after the current frame", sigabbrev_np(signal))) {}

}  // namespace skinbake
