#include "core/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

namespace {

std::atomic<std::size_t> chosen_budget{0};

std::size_t default_budget() {
  if (const char* env = std::getenv("SKINBAKE_MAX_MEMORY")) {
    char* end = nullptr;
    const unsigned long long mib = std::strtoull(env, &end, 10);
    if (end != env && *end == '\0' && mib > 0 && mib < (1ull << 40))
      return static_cast<std::size_t>(mib) << 20;
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  const std::size_t ram = pages > 0 && page > 0 ? static_cast<std::size_t>(pages) * page : 0;
  return std::max<std::size_t>(ram / 4, std::size_t(1) << 30);
}

}  // namespace

std::size_t memory_budget() {
  const std::size_t chosen = chosen_budget.load();
  return chosen != 0 ? chosen : default_budget();
}

void set_memory_budget(std::size_t bytes) {
  chosen_budget.store(bytes);
}

void check_memory_budget(std::size_t bytes, const std::string& what) {
  const std::size_t budget = memory_budget();
  if (bytes <= budget) return;
  throw InputError(
      fmt::format("{}: needs {} MiB, beyond the memory budget of {} MiB (--max-memory)", what,
                  (bytes + (1 << 20) - 1) >> 20, budget >> 20));
}

}  // namespace skinbake
