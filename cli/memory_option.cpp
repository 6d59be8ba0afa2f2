#include "memory_option.h"

#include <cstddef>

#include "core/memory_budget.h"

namespace skinbake::cli {

void add_memory_option(CLI::App& cmd) {
  cmd.add_option_function<std::size_t>(
         "--max-memory", [](std::size_t mib) { set_memory_budget(mib << 20); },
         "Memory budget, MiB: what an input's declared sizes may make skinbake allocate, and the "
         "COLLADA/FBX importer's address-space limit (default: a quarter of the RAM)")
      ->type_name("MIB")
      ->check(CLI::Range(std::size_t(64), std::size_t(1) << 24));
}

}  // namespace skinbake::cli
