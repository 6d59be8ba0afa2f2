// The vertex-cache readers `skinbake diff` uses (PC2, MDD, NPY, OBJ); the first byte picks the
// format so that one corpus reaches all four.
#include "cache/cache_reader.h"
#include "core/error.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const extensions[] = {".pc2", ".mdd", ".npy", ".obj"};
  const auto path = skinbake::fuzz::input_file(extensions[data[0] % 4], data + 1, size - 1);
  try {
    skinbake::read_cache(path);
  } catch (const skinbake::Error&) {
  }
  return 0;
}
