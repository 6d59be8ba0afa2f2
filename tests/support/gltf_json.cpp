#include "support/gltf_json.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <stdexcept>

#include "support/test_paths.h"

namespace skinbake::test {

int add_sparse_only_vec3_accessor(nlohmann::json& gltf, std::size_t count) {
  const int index = static_cast<int>(gltf["accessors"].size());
  gltf["accessors"].push_back({{"componentType", 5126},
                               {"type", "VEC3"},
                               {"count", count},
                               {"sparse",
                                {{"count", 1},
                                 {"indices", {{"bufferView", 0}, {"componentType", 5125}}},
                                 {"values", {{"bufferView", 0}}}}}});
  return index;
}

nlohmann::json read_gltf_json(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 20 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    // GLB: 12-byte header, then the JSON chunk (length, type "JSON", data).
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    return nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + length);
  }
  return nlohmann::json::parse(bytes.begin(), bytes.end());
}

namespace {

std::vector<char> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::uint32_t u32_at(const std::vector<char>& bytes, size_t offset) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;
}

}  // namespace

void write_edited_glb(const std::filesystem::path& from, const std::filesystem::path& to,
                      const std::function<void(nlohmann::json&)>& edit) {
  const std::vector<char> bytes = file_bytes(from);
  const std::uint32_t json_length = u32_at(bytes, 12);
  nlohmann::json j = nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_length);
  edit(j);
  std::string text = j.dump();
  while (text.size() % 4) text += ' ';  // chunks stay 4-byte aligned
  const std::vector<char> rest(bytes.begin() + 20 + json_length, bytes.end());
  const std::uint32_t total = static_cast<std::uint32_t>(20 + text.size() + rest.size());
  const std::uint32_t length = static_cast<std::uint32_t>(text.size());
  std::ofstream out(to, std::ios::binary);
  out.write(bytes.data(), 8);  // magic, version
  out.write(reinterpret_cast<const char*>(&total), 4);
  out.write(reinterpret_cast<const char*>(&length), 4);
  out.write("JSON", 4);
  out << text;
  out.write(rest.data(), static_cast<std::streamsize>(rest.size()));
}

std::vector<std::array<float, 3>> read_glb_vec3(const std::filesystem::path& path, int accessor) {
  const std::vector<char> bytes = file_bytes(path);
  const std::uint32_t json_length = u32_at(bytes, 12);
  const nlohmann::json j =
      nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_length);
  const size_t bin = 20 + json_length + 8;  // the BIN chunk's data
  const auto& a = j.at("accessors").at(accessor);
  if (a.value("componentType", 0) != 5126 || a.value("type", "") != "VEC3" || a.contains("sparse"))
    throw std::runtime_error("read_glb_vec3: not a plain float VEC3 accessor");
  const auto& view = j.at("bufferViews").at(a.at("bufferView").get<int>());
  const size_t stride = view.value("byteStride", 12);
  const size_t start = bin + view.value("byteOffset", 0) + a.value("byteOffset", 0);
  std::vector<std::array<float, 3>> out(a.at("count").get<size_t>());
  for (size_t i = 0; i < out.size(); ++i)
    std::memcpy(out[i].data(), bytes.data() + start + i * stride, 12);
  return out;
}

GltfCounts count_gltf(const nlohmann::json& gltf) {
  GltfCounts counts;
  std::vector<int> roots;
  if (gltf.contains("scenes")) {
    const int scene = gltf.value("scene", 0);
    roots = gltf["scenes"][scene].value("nodes", std::vector<int>{});
  }
  std::set<int> skins;
  std::function<void(int)> visit = [&](int n) {
    const auto& node = gltf["nodes"][n];
    if (node.contains("mesh")) {
      for (const auto& prim : gltf["meshes"][node["mesh"].get<int>()]["primitives"]) {
        if (prim.value("mode", 4) < 4) continue;  // points and lines are skipped
        ++counts.primitives;
        counts.vertices +=
            gltf["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"].get<size_t>();
      }
      if (node.contains("skin")) skins.insert(node["skin"].get<int>());
    }
    for (int c : node.value("children", std::vector<int>{})) visit(c);
  };
  for (int r : roots) visit(r);
  for (int s : skins) counts.skin_joints.push_back(gltf["skins"][s]["joints"].size());
  counts.animations = gltf.contains("animations") ? gltf["animations"].size() : 0;
  return counts;
}

std::vector<std::filesystem::path> gltf_files_under(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".gltf" || ext == ".glb") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool assimp_cannot_read(const std::filesystem::path& file) {
  return file.filename() == "library_animation_clips.dae" ||
         file.filename() == "skin_and_morph.dae";
}

std::vector<std::filesystem::path> loadable_shared_assets() {
  if (!have_shared_assets()) return {};
  std::vector<std::filesystem::path> files = gltf_files_under(shared_assets() / "gltf");
  std::vector<std::filesystem::path> dae;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(shared_assets() / "collada"))
    if (entry.path().extension() == ".dae" && !assimp_cannot_read(entry.path()))
      dae.push_back(entry.path());
  std::sort(dae.begin(), dae.end());
  files.insert(files.end(), dae.begin(), dae.end());
  return files;
}

}  // namespace skinbake::test
