// COLLADA the way the CLI loads it: skinbake's checks, then Assimp in its sandboxed child
// process (import/isolated_import.h). Whatever Assimp does, the parent gets a scene or an
// InputError. (The child's coverage is not seen by libFuzzer; fuzz_collada_file covers the
// in-process reader.)
#include "core/error.h"
#include "fuzz_input.h"
#include "import/load_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const auto path = skinbake::fuzz::input_file(".dae", data, size);
  try {
    skinbake::Diagnostics diagnostics;
    skinbake::load_scene(path.string(), diagnostics);
  } catch (const skinbake::Error&) {
  }
  return 0;
}
