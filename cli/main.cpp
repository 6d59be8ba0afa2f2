// skinbake: batch animation baker. Parses the command line, runs one subcommand, and turns
// every error into one line on stderr and a documented exit code (README, "Exit codes").
#include <malloc.h>

#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "app.h"
#include "bash_completion.h"
#include "core/error.h"
#include "core/stop_signal.h"
#include "printable.h"

int main(int argc, char** argv) {
  using skinbake::ExitCode;
  // Renders allocate and free megabytes per frame (images, passes, encoder buffers). Past its
  // default thresholds glibc maps each from the kernel and unmaps it again, so every frame paid
  // page faults and zeroing again: half the system time of a render with passes. Keeping such
  // blocks in the heap (up to glibc's 32 MiB limit) reuses them; the bounded queues keep the
  // heap flat.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  CLI::App app{"skinbake: headless batch baker for skinned, animated assets (glTF, COLLADA, FBX)"};
  std::vector<skinbake::cli::RunFunction> commands = skinbake::cli::add_commands(app);

  // Hidden: the build generates the installed bash completion from this.
  if (argc == 2 && std::string(argv[1]) == "--bash-completion") {
    std::cout << skinbake::cli::bash_completion(app);
    return 0;
  }
  skinbake::install_stop_handlers();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // One line, like every other error, with where to look next.
    std::string sub;
    for (const CLI::App* s : app.get_subcommands()) sub = " " + s->get_name();
    std::string what = e.what();
    if (app.get_subcommands().empty() && argc < 2) what = "no subcommand given";
    std::cerr << "skinbake: error: " << skinbake::cli::printable(what) << " (usage: skinbake" << sub
              << " --help)\n";
    return static_cast<int>(ExitCode::kBadInput);
  }
  try {
    for (auto& run : commands) {
      const int code = run();
      if (code >= 0) return code;
    }
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const skinbake::Error& e) {
    std::cerr << "skinbake: error: " << skinbake::cli::printable(e.what()) << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "skinbake: internal error: " << skinbake::cli::printable(e.what()) << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  }
}
