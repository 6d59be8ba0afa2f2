// peak_rss REPORT PROGRAM ARGS...: runs PROGRAM, writes its peak resident set size (kB) to the
// file REPORT and exits as it did. run_command() starts every child through it because a child
// forked straight from a test inherits the test's own high-water mark: Linux carries a process's
// peak RSS across exec(), and the test process maps OpenImageIO and GoogleTest. This program is
// small, so what it passes on is small.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: peak_rss REPORT PROGRAM ARGS...\n");
    return 127;
  }
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    execv(argv[2], argv + 2);
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (wait4(pid, &status, 0, &usage) != pid) return 127;
  if (FILE* report = std::fopen(argv[1], "w")) {
    std::fprintf(report, "%ld\n", usage.ru_maxrss);
    std::fclose(report);
  }
  if (WIFSIGNALED(status)) {  // die the same way, so that the caller sees the signal
    signal(WTERMSIG(status), SIG_DFL);
    raise(WTERMSIG(status));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 127;
}
