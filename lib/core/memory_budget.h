// The process's memory budget: how much skinbake may allocate for what an input file declares
// (vertex counts, key counts, image sizes). Readers check a declared size against it before
// allocating, so a tiny hostile file fails fast with exit 2 instead of exhausting the machine;
// the sandboxed importer (import/isolated_import.h) also gets it as its address-space limit.
#pragma once

#include <cstddef>
#include <string>

namespace skinbake {

// The budget in bytes: set_memory_budget's value, else SKINBAKE_MAX_MEMORY (MiB), else a quarter
// of the machine's physical memory, at least 1 GiB.
std::size_t memory_budget();

// Sets the budget for the rest of the process (the CLI's --max-memory); 0 restores the default.
void set_memory_budget(std::size_t bytes);

// Throws InputError "WHAT: needs N MiB, beyond the memory budget of M MiB (--max-memory)" when
// `bytes` exceed the budget. `what` names the file and the thing declared.
void check_memory_budget(std::size_t bytes, const std::string& what);

}  // namespace skinbake
