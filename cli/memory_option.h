// --max-memory, on every command that reads input files: the process's memory budget
// (core/memory_budget.h), which declared sizes in those files are checked against.
#pragma once

#include <CLI/CLI.hpp>

namespace skinbake::cli {

// Registers --max-memory MIB on `cmd`; parsing it sets the budget for the process.
void add_memory_option(CLI::App& cmd);

}  // namespace skinbake::cli
