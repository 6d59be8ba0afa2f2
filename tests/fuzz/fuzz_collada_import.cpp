// COLLADA the way the CLI loads it: skinbake's checks, then Assimp in its sandboxed child
// process (import/isolated_import.h). Whatever Assimp does, the parent gets a scene or an
// InputError. (The child's coverage is not seen by libFuzzer; fuzz_collada_file covers the
// in-process reader.)
#include <pthread.h>

#include <csignal>

#include "core/error.h"
#include "fuzz_input.h"
#include "import/load_scene.h"

// The sanitizer runtime's, when there is one (the replay build has none).
extern "C" __attribute__((weak)) void __sanitizer_set_death_callback(void (*callback)());

namespace {

// The sandboxed child inherits libFuzzer's crash handlers, which would file each Assimp crash
// the child is there to contain as a finding of this harness. In the child, a crash must be what
// it is for the CLI: a death by signal that the parent reports.
void forget_fuzzer_handlers_in_child() {
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
  for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  pthread_atfork(nullptr, nullptr, forget_fuzzer_handlers_in_child);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const auto path = skinbake::fuzz::input_file(".dae", data, size);
  try {
    skinbake::Diagnostics diagnostics;
    skinbake::load_scene(path.string(), diagnostics);
  } catch (const skinbake::Error&) {
  }
  return 0;
}
