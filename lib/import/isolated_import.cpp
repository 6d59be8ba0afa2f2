#include "import/isolated_import.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include <fmt/format.h>

#include "core/error.h"
#include "core/memory_budget.h"
#include "scene/scene_wire.h"

// Sanitizer runtimes reserve terabytes of address space: an RLIMIT_AS would stop them, so under
// AddressSanitizer the memory budget is left to the sanitizer.
#if defined(__SANITIZE_ADDRESS__)
#define SKINBAKE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SKINBAKE_ASAN 1
#endif
#endif

namespace skinbake {
namespace {

void write_all(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(3);
    done += static_cast<size_t>(n);
  }
}

std::string read_all(int fd) {
  std::string bytes;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<size_t>(n));
  }
  return bytes;
}

#ifndef SKINBAKE_ASAN
// Address space mapped by this process now (/proc/self/statm, in pages).
std::size_t mapped_bytes() {
  std::FILE* statm = std::fopen("/proc/self/statm", "r");
  unsigned long pages = 0;
  if (statm) {
    if (std::fscanf(statm, "%lu", &pages) != 1) pages = 0;
    std::fclose(statm);
  }
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}
#endif

// The child: limits, import, then 'S' + scene or 'E' + message on the pipe.
[[noreturn]] void run_child(int fd, const std::function<Scene(Diagnostics&)>& import,
                            const ImportLimits& limits) {
  const rlim_t cpu = static_cast<rlim_t>(limits.cpu_seconds + 0.999);
  const rlimit cpu_limit{cpu, cpu + 1};
  setrlimit(RLIMIT_CPU, &cpu_limit);
#ifndef SKINBAKE_ASAN
  // The budget comes on top of what the process already maps (its libraries alone, OpenImageIO's
  // dependencies among them, take hundreds of MiB of address space).
  const rlim_t budget = static_cast<rlim_t>(mapped_bytes() + limits.memory_bytes);
  const rlimit memory{budget, budget};
  setrlimit(RLIMIT_AS, &memory);
#endif
  std::string message;
  try {
    Diagnostics diagnostics;
    const Scene scene = import(diagnostics);
    std::string bytes = "S";
    encode_scene(scene, diagnostics.warnings, bytes);
    write_all(fd, bytes);
    _exit(0);
  } catch (const InputError& e) {
    message = std::string("E") + e.what();
  } catch (const std::bad_alloc&) {
    message = "M";
  } catch (const std::exception& e) {
    message = std::string("X") + e.what();
  }
  write_all(fd, message);
  _exit(0);
}

}  // namespace

Scene import_isolated(const std::string& path, const std::string& importer,
                      const std::function<Scene(Diagnostics&)>& import, Diagnostics& diagnostics,
                      const ImportLimits& given) {
  ImportLimits limits = given;
  if (limits.memory_bytes == 0) limits.memory_bytes = memory_budget();
  int fds[2];
  if (pipe(fds) != 0) return import(diagnostics);
  // What the importer prints (Assimp's assert messages) goes to a file, not the terminal: its
  // last line becomes part of the one-line error.
  std::FILE* log = std::tmpfile();
  const pid_t child = fork();
  if (child < 0) {
    close(fds[0]);
    close(fds[1]);
    return import(diagnostics);
  }
  if (child == 0) {
    close(fds[0]);
    if (log) dup2(fileno(log), STDERR_FILENO);
    run_child(fds[1], import, limits);
  }
  close(fds[1]);
  const std::string bytes = read_all(fds[0]);
  close(fds[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  std::string said;  // the importer's last line on stderr
  if (log) {
    std::rewind(log);
    for (char line[512]; std::fgets(line, sizeof line, log);)
      if (line[0] != '\n') said = line;
    std::fclose(log);
    while (!said.empty() && (said.back() == '\n' || said.back() == '\r')) said.pop_back();
  }
  const std::string failed = fmt::format("{}: the {} importer failed on it: ", path, importer);
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGXCPU)
      throw InputError(failed +
                       fmt::format("it used up its {:g} s of CPU time", limits.cpu_seconds));
    if (sig == SIGKILL)  // the CPU limit's hard stop, or the kernel's out-of-memory killer
      throw InputError(failed + fmt::format("it was killed (SIGKILL: past its {:g} s of CPU time, "
                                            "or the machine ran out of memory)",
                                            limits.cpu_seconds));
    const char* name = sigabbrev_np(sig);
    throw InputError(failed + fmt::format("it crashed ({}{})",
                                          name ? fmt::format("SIG{}", name) : std::to_string(sig),
                                          said.empty() ? "" : ": " + said));
  }
  if (bytes.empty()) throw InputError(failed + "it stopped without a result");
  switch (bytes[0]) {
    case 'S': {
      Scene scene;
      std::vector<std::string> warnings;
      try {
        decode_scene(bytes.substr(1), scene, warnings);
      } catch (const std::exception& e) {
        throw InputError(failed + e.what());
      }
      for (const std::string& w : warnings) diagnostics.warn(w);
      return scene;
    }
    case 'E':
      throw InputError(bytes.substr(1));
    case 'M':
      throw InputError(failed + fmt::format("it needed more than its {} MiB of memory "
                                            "(--max-memory raises the budget)",
                                            limits.memory_bytes >> 20));
    default:
      throw InputError(failed + bytes.substr(1));
  }
}

}  // namespace skinbake
