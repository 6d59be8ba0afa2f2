#include "import/load_scene.h"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"
#include "import/assimp_import.h"
#include "import/gltf_import.h"
#include "import/isolated_import.h"

namespace skinbake {

Scene load_scene(const std::string& path, Diagnostics& diagnostics, const LoadOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  Scene scene;
  if (ext == ".gltf" || ext == ".glb") {
    scene = import_gltf(path, diagnostics);
  } else if (ext == ".dae" || ext == ".zae" || ext == ".fbx" || is_assimp_extension(ext)) {
    // Assimp runs in a child process: a crash or a runaway in it is an input error, not ours.
    scene = import_isolated(
        path, "Assimp", [&](Diagnostics& d) { return import_assimp(path, d); }, diagnostics);
  } else {
    throw InputError(
        fmt::format("{}: unsupported asset type '{}' (supported: .gltf, .glb, .dae, .zae, .fbx and "
                    "what else Assimp reads)",
                    path, ext.empty() ? "no extension" : ext));
  }
  const auto& errors = scene.report.errors;
  if (options.strict && !errors.empty()) {
    throw InputError(errors.size() == 1
                         ? errors.front()
                         : fmt::format("{} (and {} more problems; `skinbake info` lists them)",
                                       errors.front(), errors.size() - 1));
  }
  return scene;
}

}  // namespace skinbake
