// skinbake: batch animation baker. Parses the command line, runs one subcommand, and turns
// every error into one line on stderr and a documented exit code (README, "Exit codes").
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "bash_completion.h"
#include "commands.h"
#include "core/error.h"
#include "core/version.h"

int main(int argc, char** argv) {
  using skinbake::ExitCode;
  CLI::App app{"skinbake: headless batch baker for skinned, animated assets (glTF, COLLADA, FBX)"};
  app.set_version_flag("--version", skinbake::kVersion);
  app.require_subcommand(1);
  std::vector<skinbake::cli::RunFunction> commands = {
      skinbake::cli::add_info_command(app), skinbake::cli::add_bake_command(app),
      skinbake::cli::add_render_command(app), skinbake::cli::add_weights_command(app),
      skinbake::cli::add_diff_command(app)};

  // Hidden: the build generates the installed bash completion from this.
  if (argc == 2 && std::string(argv[1]) == "--bash-completion") {
    std::cout << skinbake::cli::bash_completion(app);
    return 0;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help/version (code 0) or the usage error
    return code == 0 ? 0 : static_cast<int>(ExitCode::kBadInput);
  }
  try {
    for (auto& run : commands) {
      const int code = run();
      if (code >= 0) return code;
    }
    return static_cast<int>(ExitCode::kBadInput);
  } catch (const skinbake::Error& e) {
    std::cerr << "skinbake: error: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::cerr << "skinbake: internal error: " << e.what() << "\n";
    return static_cast<int>(ExitCode::kBadInput);
  }
}
