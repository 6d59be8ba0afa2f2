// The whole command line: every subcommand registered on one CLI11 app. main() runs it; `batch`
// builds a second one to check each task's command line before running any.
#pragma once

#include <vector>

#include <CLI/CLI.hpp>

#include "commands.h"

namespace skinbake::cli {

// Sets up `app` (version flag, one subcommand required) and registers every subcommand; returns
// their run functions, in registration order.
std::vector<RunFunction> add_commands(CLI::App& app);

}  // namespace skinbake::cli
