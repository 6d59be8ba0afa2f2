// A byte encoding of the neutral scene model, so that an importer can run in a child process
// (import/isolated_import.h) and hand its result back through a pipe. Plain little-endian
// fields and length-prefixed arrays; both ends are the same binary, so there is no versioning.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace skinbake {

// Appends `scene` and `warnings` to `out`.
void encode_scene(const Scene& scene, const std::vector<std::string>& warnings, std::string& out);

// The inverse of encode_scene. Throws std::runtime_error when `bytes` is short or inconsistent.
void decode_scene(const std::string& bytes, Scene& scene, std::vector<std::string>& warnings);

}  // namespace skinbake
