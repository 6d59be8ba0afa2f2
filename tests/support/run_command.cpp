#include "support/run_command.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake::test {
namespace {

CommandResult run(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                  double signal_after, int signal, const std::filesystem::path& after_file = {});

}  // namespace

CommandResult run_command(const std::vector<std::string>& argv,
                          const std::vector<std::string>& env) {
  return run(argv, env, 0.0, 0);
}

CommandResult run_skinbake_then_signal(const std::vector<std::string>& args, double seconds,
                                       int signal, const std::filesystem::path& after_file) {
  std::vector<std::string> argv = {skinbake_binary()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run(argv, {}, seconds, signal, after_file);
}

namespace {

CommandResult run(const std::vector<std::string>& argv, const std::vector<std::string>& env,
                  double signal_after, int signal, const std::filesystem::path& after_file) {
  // Output goes to files rather than pipes so that large outputs cannot deadlock the child.
  TempDir dir;
  const std::string out_path = (dir / "stdout").string(), err_path = (dir / "stderr").string();
  const std::string rss_path = (dir / "peak_rss").string();
  // Without a signal to send, the child runs under peak_rss (support/peak_rss.cpp says why);
  // a signal must reach the program itself.
  std::vector<std::string> command = argv;
  if (!signal) command.insert(command.begin(), {SKINBAKE_PEAK_RSS, rss_path});
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> args;
    for (const std::string& a : command) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const std::string& e : env) putenv(const_cast<char*>(e.c_str()));
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (signal) {
    // Poll for the file (at most two minutes, and not past the child's exit).
    for (int waited = 0; !after_file.empty() && waited < 24000; ++waited) {
      std::error_code ec;
      if (std::filesystem::exists(after_file, ec)) break;
      siginfo_t info{};
      if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
          info.si_pid == pid)
        break;  // it exited: leave it for wait4 below
      usleep(5000);
    }
    usleep(static_cast<useconds_t>(signal_after * 1e6));
    kill(pid, signal);
  }
  wait4(pid, &status, 0, &usage);
  CommandResult result;
  result.max_rss_kb = signal ? usage.ru_maxrss : std::atol(read_file(rss_path).c_str());
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_file(out_path);
  result.err = read_file(err_path);
  return result;
}

}  // namespace

CommandResult run_skinbake(const std::vector<std::string>& args,
                           const std::vector<std::string>& env) {
  std::vector<std::string> argv = {skinbake_binary()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_command(argv, env);
}

}  // namespace skinbake::test
