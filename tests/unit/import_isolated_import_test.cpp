// The importer sandbox: whatever the importer does in its child process (crash, abort, run out of
// memory or CPU time, throw), the caller gets a scene or one InputError naming the file.
#include "import/isolated_import.h"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "import/load_scene.h"
#include "support/broken_assets.h"

namespace skinbake {
namespace {

std::string failure(const std::function<Scene(Diagnostics&)>& import, ImportLimits limits = {}) {
  Diagnostics diagnostics;
  try {
    import_isolated("asset.dae", "test", import, diagnostics, limits);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(IsolatedImport, ASceneAndItsWarningsComeBack) {
  Diagnostics diagnostics;
  const Scene scene = import_isolated(
      test::collada_rig().string(), "Assimp",
      [](Diagnostics& d) {
        Diagnostics inner;
        Scene s = load_scene(test::collada_rig().string(), inner);  // nested: runs in-process too
        d.warn("a warning from the child");
        return s;
      },
      diagnostics);
  EXPECT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].positions.size(), 4u);
  EXPECT_EQ(scene.clips.size(), 1u);
  ASSERT_EQ(diagnostics.warnings.size(), 1u);
  EXPECT_EQ(diagnostics.warnings[0], "a warning from the child");
}

TEST(IsolatedImport, ACrashIsAnInputError) {
  const std::string message = failure([](Diagnostics&) -> Scene {
    std::raise(SIGSEGV);
    return {};
  });
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer catches the SIGSEGV itself, reports and aborts.
  EXPECT_EQ(message.rfind("asset.dae: the test importer failed on it: it crashed (SIGABRT", 0), 0u)
      << message;
#else
  EXPECT_EQ(message, "asset.dae: the test importer failed on it: it crashed (SIGSEGV)");
#endif
}

TEST(IsolatedImport, AnAbortCarriesTheImportersLastWords) {
  EXPECT_EQ(failure([](Diagnostics&) -> Scene {
              std::fprintf(stderr, "ai_assert failure in Loader.cpp(12): pos < size\n");
              std::abort();
            }),
            "asset.dae: the test importer failed on it: it crashed (SIGABRT: ai_assert failure in "
            "Loader.cpp(12): pos < size)");
}

TEST(IsolatedImport, InputErrorsKeepTheirMessage) {
  EXPECT_EQ(failure([](Diagnostics&) -> Scene { throw InputError("asset.dae: bad thing"); }),
            "asset.dae: bad thing");
}

TEST(IsolatedImport, RunawayCpuTimeIsStopped) {
  ImportLimits limits;
  limits.cpu_seconds = 1;
  const std::string message = failure(
      [](Diagnostics&) -> Scene {
        volatile unsigned long spins = 0;
        for (;;) spins = spins + 1u;
      },
      limits);
  EXPECT_EQ(message, "asset.dae: the test importer failed on it: it used up its 1 s of CPU time");
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(IsolatedImport, RunawayMemoryIsStoppedAtTheBudget) {
  ImportLimits limits;
  limits.memory_bytes = std::size_t(256) << 20;
  const std::string message = failure(
      [](Diagnostics&) -> Scene {
        std::vector<std::vector<char>> hog;
        for (;;) hog.emplace_back(std::size_t(16) << 20, 1);
      },
      limits);
  EXPECT_EQ(message,
            "asset.dae: the test importer failed on it: it needed more than its 256 MiB of memory "
            "(--max-memory raises the budget)");
}
#endif

}  // namespace
}  // namespace skinbake
