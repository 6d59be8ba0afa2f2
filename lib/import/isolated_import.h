// Runs an importer in a child process under CPU-time and address-space limits, and hands the
// neutral scene back through a pipe (scene/scene_wire.h). Assimp's COLLADA reader crashes,
// aborts on its own asserts and allocates without bound on hostile files (measured: 15 of 1,045
// mutants, 8 sites inside Assimp); validating everything Assimp trusts is not possible from
// outside, so it runs where a crash or a runaway costs only the child: the parent turns it into
// InputError "the <name> importer failed on FILE: ...", exit 2.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include "core/diagnostics.h"
#include "scene/scene.h"

namespace skinbake {

struct ImportLimits {
  // Address space the child may add to what the process maps already; 0 = memory_budget().
  std::size_t memory_bytes = 0;
  double cpu_seconds = 120.0;  // CPU time of the child
};

// import(diagnostics) in a child; its InputError keeps its message; a signal, an exhausted limit
// or any other failure becomes InputError naming `path` and `importer`. Warnings come back into
// `diagnostics`. Falls back to running in-process when fork() is unavailable.
Scene import_isolated(const std::string& path, const std::string& importer,
                      const std::function<Scene(Diagnostics&)>& import, Diagnostics& diagnostics,
                      const ImportLimits& limits = {});

}  // namespace skinbake
