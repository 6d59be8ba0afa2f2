// Shared by the libFuzzer harnesses: each input is written to a file with the extension its
// reader expects (the CLI's entry points take paths), and only skinbake::Error may come out.
// Every harness, under libFuzzer or replayed by CTest, runs with a 1 GiB memory budget.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/memory_budget.h"

namespace skinbake::fuzz {

// Below libFuzzer's -rss_limit_mb of 3072 (scripts/fuzz.sh). The default budget is a quarter of
// the machine's memory, 6 GiB on a 24 GiB host: an 118-byte EXR declaring a 2.9 GB image passed
// the budget check and fuzz_image_reader died of libFuzzer's out-of-memory (2026-12-24; now
// tests/fuzz/regressions/fuzz_image_reader/exr_declares_2900_mb). Set before any input is read,
// by static initialisation, so that replay_main and libFuzzer's own main both get it.
constexpr std::size_t kMemoryBudget = std::size_t{1024} << 20;
inline const bool memory_budget_set = [] {
  set_memory_budget(kMemoryBudget);
  return true;
}();

// A per-process file, rewritten for each input.
inline std::filesystem::path input_file(const std::string& extension, const std::uint8_t* data,
                                        size_t size) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("skinbake-fuzz-" + std::to_string(getpid()) + extension);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace skinbake::fuzz
