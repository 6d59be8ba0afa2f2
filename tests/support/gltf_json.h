// Reads a .gltf/.glb's JSON directly (no tinygltf), so tests can check importer results against
// counts taken independently from the file; and the lists of shared assets the tests walk.
#pragma once

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

namespace skinbake::test {

nlohmann::json read_gltf_json(const std::filesystem::path& path);

// Counts from the JSON of the default scene: triangle primitives reached from its nodes, their
// POSITION counts, the skins those nodes use (joint counts) and the number of animations.
struct GltfCounts {
  size_t primitives = 0;
  size_t vertices = 0;
  std::vector<size_t> skin_joints;
  size_t animations = 0;
};
GltfCounts count_gltf(const nlohmann::json& gltf);

// Every .gltf/.glb under `folder`, sorted.
std::vector<std::filesystem::path> gltf_files_under(const std::filesystem::path& folder);

// The shared COLLADA files Assimp 5.2 cannot read (SPEC.md): they must fail with a clear error.
bool assimp_cannot_read(const std::filesystem::path& file);

// Every shared asset skinbake can load: the glTF files, then the COLLADA files but the two
// above; empty when ../shared/assets is absent.
std::vector<std::filesystem::path> loadable_shared_assets();

}  // namespace skinbake::test
