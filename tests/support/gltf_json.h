// Reads a .gltf/.glb's JSON directly (no tinygltf), so tests can check importer results against
// counts taken independently from the file.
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

}  // namespace skinbake::test
