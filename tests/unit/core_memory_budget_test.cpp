#include "core/memory_budget.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "core/error.h"

namespace skinbake {
namespace {

struct BudgetReset {
  ~BudgetReset() { set_memory_budget(0); }
};

TEST(MemoryBudget, DefaultIsAQuarterOfTheRamButAtLeastOneGiB) {
  BudgetReset reset;
  unsetenv("SKINBAKE_MAX_MEMORY");
  set_memory_budget(0);
  EXPECT_GE(memory_budget(), std::size_t(1) << 30);
  setenv("SKINBAKE_MAX_MEMORY", "300", 1);
  EXPECT_EQ(memory_budget(), std::size_t(300) << 20);
  setenv("SKINBAKE_MAX_MEMORY", "lots", 1);  // not a number: ignored
  EXPECT_GE(memory_budget(), std::size_t(1) << 30);
  unsetenv("SKINBAKE_MAX_MEMORY");
}

TEST(MemoryBudget, ChosenBudgetWinsAndIsEnforced) {
  BudgetReset reset;
  set_memory_budget(std::size_t(64) << 20);
  EXPECT_EQ(memory_budget(), std::size_t(64) << 20);
  EXPECT_NO_THROW(check_memory_budget(std::size_t(64) << 20, "x.gltf: things"));
  try {
    check_memory_budget((std::size_t(64) << 20) + 1, "x.gltf: things");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "x.gltf: things: needs 65 MiB, beyond the memory budget of 64 MiB (--max-memory)");
  }
}

}  // namespace
}  // namespace skinbake
