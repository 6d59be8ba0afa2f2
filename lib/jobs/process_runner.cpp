#include "jobs/process_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "core/error.h"
#include "core/stop_signal.h"

extern char** environ;

namespace skinbake {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  size_t index;
  std::filesystem::path log;
  Clock::time_point start;
};

// The last `limit` bytes of a file.
std::string tail(const std::filesystem::path& path, size_t limit) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size <= 0) return "";
  const std::streamoff from = size > static_cast<std::streamoff>(limit) ? size - limit : 0;
  in.seekg(from);
  std::string text(static_cast<size_t>(size - from), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

// A private folder for the children's output, removed when the run ends.
struct LogFolder {
  std::filesystem::path path;
  LogFolder() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "skinbake-batch-XXXXXX").string();
    if (!::mkdtemp(pattern.data()))
      throw OutputError(fmt::format("{}: cannot create a folder for the job logs: {}", pattern,
                                    std::strerror(errno)));
    path = pattern;
  }
  ~LogFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

pid_t spawn(const std::vector<std::string>& argv, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int error = argv[0].find('/') == std::string::npos
                        ? posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ)
                        : posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0)
    throw InputError(fmt::format("{}: cannot be started: {}", argv[0], std::strerror(error)));
  return pid;
}

}  // namespace

void run_processes(const std::vector<std::vector<std::string>>& argvs, int parallel,
                   const std::function<void(size_t, const ProcessResult&)>& done) {
  const LogFolder logs;
  std::map<pid_t, Running> running;
  size_t next = 0;
  int forwarded = 0;  // the stop signal, once passed on to the children
  while (next < argvs.size() || !running.empty()) {
    const int stop = stop_requested();
    if (stop && !forwarded) {
      for (const auto& [pid, job] : running) ::kill(pid, stop);
      forwarded = stop;
    }
    while (!stop && next < argvs.size() &&
           static_cast<int>(running.size()) < std::max(1, parallel)) {
      const std::filesystem::path log = logs.path / fmt::format("{}.log", next);
      running[spawn(argvs[next], log)] = Running{next, log, Clock::now()};
      ++next;
    }
    if (running.empty()) break;
    // Polled, not blocking: a stop signal that lands just before a blocking wait would wait for
    // a child to end by itself before being passed on.
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (pid < 0) throw std::runtime_error(fmt::format("waitpid: {}", std::strerror(errno)));
    auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    ProcessResult result;
    if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) {
      result.signal = WTERMSIG(status);
      result.exit_code = 128 + result.signal;
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    result.output = tail(it->second.log, 64 * 1024);
    const size_t index = it->second.index;
    running.erase(it);
    done(index, result);
  }
  if (const int stop = stop_requested()) throw Interrupted(stop);
}

}  // namespace skinbake
