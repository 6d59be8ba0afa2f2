// Replays inputs through a fuzz harness without libFuzzer: every file given (or every file in a
// folder given) goes through LLVMFuzzerTestOneInput once. An ordinary CTest test runs it over
// tests/fuzz/regressions, so that each crash fixed stays fixed under the normal build. It also
// fails when the process's peak resident memory passes 2 GiB, so that an input which once ran
// libFuzzer out of memory stays a failure here, where nothing else would stop the allocation.
#include <sys/resource.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

// Twice the harnesses' memory budget: a replay within the budget peaks near 150 MiB, and the
// 2.9 GB EXR of regressions/fuzz_image_reader reaches 2.8 GiB without it. (libFuzzer's
// -rss_limit_mb in scripts/fuzz.sh is 3072; its malloc limit caught that EXR.)
constexpr long kRssLimitMib = 2 * static_cast<long>(skinbake::fuzz::kMemoryBudget >> 20);

long peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024;  // Linux reports KiB
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    if (std::filesystem::is_directory(argv[i])) {
      for (const auto& e : std::filesystem::directory_iterator(argv[i]))
        if (e.is_regular_file()) inputs.push_back(e.path());
    } else {
      inputs.emplace_back(argv[i]);
    }
  }
  for (const auto& input : inputs) {
    std::ifstream in(input, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    // The peak only grows, so the first input past the limit is the one that took the memory.
    if (const long peak = peak_rss_mib(); peak > kRssLimitMib) {
      std::fprintf(stderr,
                   "%s: peak resident memory %ld MiB, beyond the replay's limit of %ld MiB\n",
                   input.c_str(), peak, kRssLimitMib);
      return 1;
    }
  }
  std::printf("%zu passed, 0 failed\n", inputs.size());
  return 0;
}
