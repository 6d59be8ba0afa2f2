// Picks the importer for an asset by its file extension.
#pragma once

#include <cstddef>
#include <string>

#include "core/diagnostics.h"
#include "scene/scene.h"

namespace skinbake {

struct LoadOptions {
  // Strict loads throw on the data problems collected in Scene::report.errors (what every
  // command that skins needs); `info` loads leniently so that it can list them all.
  bool strict = true;
};

// Loads an asset (.gltf, .glb; .dae, .fbx and the rest through Assimp) into the neutral scene
// model. Throws InputError naming the file.
Scene load_scene(const std::string& path, Diagnostics& diagnostics,
                 const LoadOptions& options = {});

}  // namespace skinbake
