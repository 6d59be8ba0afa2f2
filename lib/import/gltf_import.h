// glTF 2.0 import (.gltf with embedded or external buffers, .glb) through tinygltf into the
// neutral scene model. Only the default scene (or scene 0) is imported.
#pragma once

#include <string>

#include "core/diagnostics.h"
#include "scene/scene.h"

namespace skinbake {

// Reads `path` into a Scene. Throws InputError (naming the file and what is wrong) when the file
// is missing, is not glTF, or is structurally broken; data problems that make skinning undefined
// (NaN weights, joint indices past the skin) go to Scene::report.errors. Warnings (morph targets,
// missing textures, ...) go to `diagnostics`.
Scene import_gltf(const std::string& path, Diagnostics& diagnostics);

}  // namespace skinbake
