// A bash completion script for the command line as CLI11 defines it, so that completion cannot
// drift from the options: `skinbake --bash-completion` prints it, and the build installs it.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace skinbake::cli {

// Completes subcommands after `skinbake`, then each subcommand's long options; files otherwise.
std::string bash_completion(const CLI::App& app);

}  // namespace skinbake::cli
