// COLLADA (.dae, .zae), FBX and the other skinned formats Assimp reads, into the same neutral
// scene model the glTF importer fills. Conversions and choices are documented in README
// ("COLLADA and FBX through Assimp").
#pragma once

#include <string>

#include "core/diagnostics.h"
#include "scene/scene.h"

namespace skinbake {

// Reads `path` with Assimp. Throws InputError (naming the file) when Assimp cannot read it or the
// result is inconsistent (a bone that is not a node, a weight on a missing vertex); data problems
// that make skinning undefined go to Scene::report.errors, warnings to `diagnostics`.
Scene import_assimp(const std::string& path, Diagnostics& diagnostics);

// Whether Assimp has an importer for this extension (".x", ".md5mesh", ...).
bool is_assimp_extension(const std::string& extension);

}  // namespace skinbake
