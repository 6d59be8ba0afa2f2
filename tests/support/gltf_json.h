// Reads a .gltf/.glb's JSON directly (no tinygltf), so tests can check importer results against
// counts taken independently from the file; and the lists of shared assets the tests walk.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <vector>

#include <nlohmann/json.hpp>

namespace skinbake::test {

nlohmann::json read_gltf_json(const std::filesystem::path& path);

// Appends to `gltf` a float VEC3 accessor of `count` elements with no bufferView: zeros plus one
// sparse value, whose indices and value are bufferView 0's first bytes. A few bytes of JSON that
// declare any amount of vertex data. Returns the accessor's index.
int add_sparse_only_vec3_accessor(nlohmann::json& gltf, std::size_t count);

// Copies the .glb `from` to `to` with its JSON chunk changed by `edit` (the binary chunk kept).
void write_edited_glb(const std::filesystem::path& from, const std::filesystem::path& to,
                      const std::function<void(nlohmann::json&)>& edit);

// The float32 VEC3 elements of a non-sparse accessor of a .glb, read straight from the file's
// binary chunk (independently of the importers).
std::vector<std::array<float, 3>> read_glb_vec3(const std::filesystem::path& path, int accessor);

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
