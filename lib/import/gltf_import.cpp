#include "import/gltf_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <tiny_gltf.h>
#include <glm/gtc/type_ptr.hpp>
#include <glm/gtx/matrix_decompose.hpp>

#include "core/error.h"
#include "core/memory_budget.h"
#include "import/gltf_accessor.h"
#include "import/influence_packing.h"
#include "import/input_file.h"

namespace skinbake {
namespace {

using gltf::AccessorRef;

// Keep images encoded: decoding belongs to the renderer (OpenImageIO), and `info` needs none.
// `model` is the model being loaded. tinygltf hands an image stored in a bufferView over as
// (buffer start + byteOffset, byteLength) without checking that range against the buffer (a
// fuzzed GLB read past it: fuzz_gltf), so the range is checked here before the bytes are read.
bool keep_image_encoded(tinygltf::Image* image, const int index, std::string* err, std::string*,
                        int, int, const unsigned char* bytes, int size, void* model) {
  const auto* m = static_cast<const tinygltf::Model*>(model);
  if (image->bufferView >= 0) {
    const tinygltf::BufferView& view = m->bufferViews[static_cast<size_t>(image->bufferView)];
    const size_t buffer_size = m->buffers[static_cast<size_t>(view.buffer)].data.size();
    if (view.byteOffset > buffer_size || view.byteLength > buffer_size - view.byteOffset ||
        size < 0 || static_cast<size_t>(size) != view.byteLength) {
      if (err)
        *err += fmt::format(
            "image {}: bufferView {} (offset {}, {} bytes) runs past its buffer of "
            "{} bytes\n",
            index, image->bufferView, view.byteOffset, view.byteLength, buffer_size);
      return false;
    }
  }
  if (size < 0) return false;
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line;
}

bool starts_with_glb_magic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in.gcount() == 4 && std::string(magic, 4) == "glTF";
}

tinygltf::Model load_model(const std::string& path, Diagnostics& diagnostics) {
  require_readable_file(path);

  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  loader.SetImageLoader(keep_image_encoded, &model);
  std::string err, warn;
  const bool binary = starts_with_glb_magic(path);
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  std::istringstream warnings(warn);
  for (std::string line; std::getline(warnings, line);) {
    // Missing image files are reported once, in our words, by import_images().
    const bool missing_image = line.rfind("File not found", 0) == 0 ||
                               line.rfind("Failed to load external 'uri' for image", 0) == 0;
    if (!line.empty() && !missing_image)
      diagnostics.warn(fmt::format("{}: {}", path, first_line(line)));
  }
  if (!ok) {
    const std::string reason = err.empty() ? "unknown tinygltf error" : first_line(err);
    throw InputError(fmt::format("{}: not a readable {}: {}", path,
                                 binary ? "glTF binary (.glb)" : "glTF file", reason));
  }
  return model;
}

// Everything one import needs, so the helpers below stay small.
struct Importer {
  const std::string& path;
  const tinygltf::Model& model;
  Diagnostics& diagnostics;
  Scene scene;
  std::vector<int> node_map;  // glTF node -> scene node, -1 when not in the imported scene
  std::vector<int> skin_map;  // glTF skin -> scene skin, -1 when unused

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}: {}", path, what));
  }
  void error(const std::string& what) {
    scene.report.errors.push_back(fmt::format("{}: {}", path, what));
  }

  AccessorRef ref(int index, std::string role) const {
    return AccessorRef{model, path, index, std::move(role)};
  }

  // Records an error for the first non-finite value, naming the accessor.
  void check_finite(const gltf::FloatData& data, const AccessorRef& where) {
    for (size_t i = 0; i < data.values.size(); ++i)
      if (!std::isfinite(data.values[i])) {
        error(fmt::format("accessor {} ({}): element {} is not finite ({})", where.index,
                          where.role, i / data.components, data.values[i]));
        return;
      }
  }

  void import_nodes();
  void check_declared_sizes() const;
  void import_skins();
  void import_meshes();
  void import_primitive(const tinygltf::Mesh& mesh, int mesh_index, int prim_index, int scene_node,
                        int skin);
  void read_influences(const tinygltf::Primitive& prim, const std::string& role, Mesh& out);
  void read_targets(const tinygltf::Mesh& mesh, const tinygltf::Primitive& prim,
                    const std::string& label, Mesh& out);
  void import_weights_channel(const tinygltf::AnimationChannel& ch,
                              const tinygltf::AnimationSampler& sampler, const std::string& label,
                              size_t c, Clip& clip);
  void import_images();
  void import_clips();
  Interpolation interpolation_of(const tinygltf::AnimationSampler& sampler,
                                 const std::string& label, int index) const;
  std::vector<float> key_times(const tinygltf::AnimationSampler& sampler, const std::string& label,
                               int index);
};

void Importer::import_nodes() {
  const int node_count = static_cast<int>(model.nodes.size());
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    int scene_index = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (scene_index >= static_cast<int>(model.scenes.size()))
      fail(fmt::format("default scene {} does not exist", scene_index));
    roots = model.scenes[scene_index].nodes;
  } else {
    // No scene: every node that is nobody's child is a root (glTF allows scene-less files).
    std::vector<bool> is_child(node_count, false);
    for (const auto& node : model.nodes)
      for (int c : node.children)
        if (c >= 0 && c < node_count) is_child[c] = true;
    for (int i = 0; i < node_count; ++i)
      if (!is_child[i]) roots.push_back(i);
  }

  node_map.assign(node_count, -1);
  // Depth-first, children in listed order: parents get lower indices (scene.h invariant) and the
  // mesh order follows SPEC.md's cache vertex order.
  std::function<void(int, int)> visit = [&](int gltf_index, int parent) {
    if (gltf_index < 0 || gltf_index >= node_count)
      fail(fmt::format("node {} does not exist", gltf_index));
    if (node_map[gltf_index] != -1)
      fail(
          fmt::format("node {} is reached twice (a cycle or a node with two parents)", gltf_index));
    const tinygltf::Node& src = model.nodes[gltf_index];
    const int index = static_cast<int>(scene.nodes.size());
    node_map[gltf_index] = index;
    Node node;
    node.name = src.name.empty() ? fmt::format("node_{}", gltf_index) : src.name;
    node.parent = parent;
    if (src.matrix.size() == 16) {
      glm::dmat4 m;
      for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = src.matrix[i];
      node.rest.matrix = m;
      glm::dvec3 skew;
      glm::dvec4 perspective;
      glm::decompose(m, node.rest.scale, node.rest.rotation, node.rest.translation, skew,
                     perspective);
    } else {
      if (src.translation.size() == 3)
        node.rest.translation =
            glm::dvec3(src.translation[0], src.translation[1], src.translation[2]);
      if (src.rotation.size() == 4)
        node.rest.rotation = glm::normalize(
            glm::dquat(src.rotation[3], src.rotation[0], src.rotation[1], src.rotation[2]));
      if (src.scale.size() == 3)
        node.rest.scale = glm::dvec3(src.scale[0], src.scale[1], src.scale[2]);
    }
    const glm::dmat4 rest = rest_matrix(node.rest);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        if (!std::isfinite(rest[c][r]))
          error(fmt::format("node {} ('{}') has a non-finite transform", gltf_index, node.name));
    // Morph weights: node.weights overrides mesh.weights (checked against the target count
    // when the mesh is read).
    if (!src.weights.empty())
      node.weights.assign(src.weights.begin(), src.weights.end());
    else if (src.mesh >= 0 && src.mesh < static_cast<int>(model.meshes.size()))
      node.weights.assign(model.meshes[src.mesh].weights.begin(),
                          model.meshes[src.mesh].weights.end());
    for (float w : node.weights)
      if (!std::isfinite(w))
        fail(fmt::format("node {} ('{}') has a non-finite morph target weight", gltf_index,
                         node.name));
    if (src.camera >= 0 && src.camera < static_cast<int>(model.cameras.size())) {
      const tinygltf::Camera& camera = model.cameras[src.camera];
      const float yfov = camera.type == "perspective"
                             ? static_cast<float>(camera.perspective.yfov * 180.0 / M_PI)
                             : 0.0f;
      scene.cameras.push_back(SceneCamera{index, yfov});
    }
    scene.nodes.push_back(std::move(node));
    if (parent >= 0) scene.nodes[parent].children.push_back(index);
    for (int child : src.children) visit(child, index);
  };
  for (int root : roots) visit(root, -1);
}

// Accessors without a bufferView (zeros plus sparse values) can declare any count in a few bytes;
// add up what the imported meshes and the clips would decode to before decoding any of it.
void Importer::check_declared_sizes() const {
  double bytes = 0;  // double: a hostile count times a component count must not wrap
  auto add = [&](int accessor) {
    if (accessor < 0 || accessor >= static_cast<int>(model.accessors.size())) return;
    const tinygltf::Accessor& a = model.accessors[accessor];
    bytes += static_cast<double>(a.count) * std::max(1, tinygltf::GetNumComponentsInType(a.type)) *
             sizeof(float);
  };
  for (size_t g = 0; g < node_map.size(); ++g) {
    const int mesh = model.nodes[g].mesh;
    if (node_map[g] < 0 || mesh < 0 || mesh >= static_cast<int>(model.meshes.size())) continue;
    for (const tinygltf::Primitive& prim : model.meshes[mesh].primitives) {
      add(prim.indices);
      for (const auto& [name, accessor] : prim.attributes) add(accessor);
      for (const auto& target : prim.targets)
        for (const auto& [name, accessor] : target) add(accessor);
    }
  }
  for (const tinygltf::Animation& animation : model.animations)
    for (const tinygltf::AnimationSampler& sampler : animation.samplers) {
      add(sampler.input);
      add(sampler.output);
    }
  check_memory_budget(static_cast<size_t>(std::min(bytes, 1e19)),
                      fmt::format("{}: the meshes and clips it declares", path));
}

void Importer::import_skins() {
  skin_map.assign(model.skins.size(), -1);
  // Only skins that a node of the imported scene uses, in file order.
  std::vector<bool> used(model.skins.size(), false);
  for (size_t n = 0; n < model.nodes.size(); ++n) {
    const int s = model.nodes[n].skin;
    if (s < -1 || s >= static_cast<int>(model.skins.size()))
      fail(fmt::format("node {} uses a missing skin {}", n, s));
    if (s >= 0 && node_map[n] >= 0 && model.nodes[n].mesh >= 0) used[s] = true;
  }
  for (size_t s = 0; s < model.skins.size(); ++s) {
    if (!used[s]) continue;
    const tinygltf::Skin& src = model.skins[s];
    Skin skin;
    skin.name = src.name.empty() ? fmt::format("skin_{}", s) : src.name;
    if (src.joints.empty()) fail(fmt::format("skin {} has no joints", s));
    if (src.joints.size() > 65535)
      fail(fmt::format("skin {} has {} joints (at most 65535)", s, src.joints.size()));
    for (int joint : src.joints) {
      if (joint < 0 || joint >= static_cast<int>(model.nodes.size()) || node_map[joint] < 0)
        fail(fmt::format("skin {} joint {} is not a node of the imported scene", s, joint));
      skin.joints.push_back(node_map[joint]);
    }
    if (src.inverseBindMatrices >= 0) {
      const AccessorRef where =
          ref(src.inverseBindMatrices, fmt::format("inverseBindMatrices of skin {}", s));
      const gltf::FloatData data = gltf::read_floats(where, 16);
      if (data.count < static_cast<int>(src.joints.size()))
        fail(fmt::format("accessor {} (inverseBindMatrices of skin {}): {} matrices for {} joints",
                         where.index, s, data.count, src.joints.size()));
      check_finite(data, where);
      for (size_t j = 0; j < src.joints.size(); ++j)
        skin.inverse_bind.push_back(glm::make_mat4(&data.values[j * 16]));
    } else {
      skin.inverse_bind.assign(src.joints.size(), glm::mat4(1.0f));
    }
    if (src.skeleton >= 0 && src.skeleton < static_cast<int>(node_map.size()) &&
        node_map[src.skeleton] >= 0) {
      skin.skeleton_root = node_map[src.skeleton];
    } else {
      for (int joint : skin.joints) {
        const int parent = scene.nodes[joint].parent;
        if (parent < 0 ||
            std::find(skin.joints.begin(), skin.joints.end(), parent) == skin.joints.end()) {
          skin.skeleton_root = joint;
          break;
        }
      }
    }
    skin_map[s] = static_cast<int>(scene.skins.size());
    scene.skins.push_back(std::move(skin));
  }
}

void Importer::import_meshes() {
  // Scene node order is the depth-first order, which is the documented cache order.
  std::vector<int> gltf_of_scene(scene.nodes.size());
  for (size_t g = 0; g < node_map.size(); ++g)
    if (node_map[g] >= 0) gltf_of_scene[node_map[g]] = static_cast<int>(g);
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    const tinygltf::Node& src = model.nodes[gltf_of_scene[n]];
    if (src.mesh < 0) continue;
    if (src.mesh >= static_cast<int>(model.meshes.size()))
      fail(fmt::format("node {} uses a missing mesh {}", gltf_of_scene[n], src.mesh));
    const tinygltf::Mesh& mesh = model.meshes[src.mesh];
    const int skin = src.skin >= 0 ? skin_map[src.skin] : -1;
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const size_t targets = mesh.primitives[p].targets.size();
      if (!src.weights.empty() && src.weights.size() != targets)
        fail(fmt::format("node {} lists {} morph target weights for mesh {} with {} targets",
                         gltf_of_scene[n], src.weights.size(), src.mesh, targets));
      import_primitive(mesh, src.mesh, static_cast<int>(p), static_cast<int>(n), skin);
    }
  }
}

std::vector<std::uint32_t> triangulate(int mode, std::vector<std::uint32_t> idx) {
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    idx.resize(idx.size() - idx.size() % 3);
    return idx;
  }
  std::vector<std::uint32_t> tris;
  for (size_t i = 2; i < idx.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // Keep the winding consistent: every other triangle of a strip is flipped.
      if (i % 2 == 0)
        tris.insert(tris.end(), {idx[i - 2], idx[i - 1], idx[i]});
      else
        tris.insert(tris.end(), {idx[i - 1], idx[i - 2], idx[i]});
    } else {  // fan
      tris.insert(tris.end(), {idx[0], idx[i - 1], idx[i]});
    }
  }
  return tris;
}

void Importer::import_primitive(const tinygltf::Mesh& mesh, int mesh_index, int prim_index,
                                int scene_node, int skin) {
  const tinygltf::Primitive& prim = mesh.primitives[prim_index];
  const std::string label =
      fmt::format("mesh {} ('{}') primitive {}", mesh_index, mesh.name, prim_index);
  if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      prim.mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    diagnostics.warn(
        fmt::format("{}: {} is not made of triangles (mode {}); skipped", path, label, prim.mode));
    return;
  }
  auto attribute = [&](const std::string& name) {
    auto it = prim.attributes.find(name);
    return it == prim.attributes.end() ? -1 : it->second;
  };
  const int position_accessor = attribute("POSITION");
  if (position_accessor < 0) fail(fmt::format("{} has no POSITION attribute", label));

  Mesh out;
  out.name = mesh.name.empty() ? fmt::format("mesh_{}", mesh_index) : mesh.name;
  if (mesh.primitives.size() > 1) out.name += fmt::format("/{}", prim_index);
  out.node = scene_node;

  const AccessorRef pos_ref = ref(position_accessor, "POSITION of " + label);
  const gltf::FloatData positions = gltf::read_floats(pos_ref, 3);
  check_finite(positions, pos_ref);
  const int n = positions.count;
  for (int i = 0; i < n; ++i)
    out.positions.emplace_back(positions.values[3 * i], positions.values[3 * i + 1],
                               positions.values[3 * i + 2]);

  auto read_per_vertex = [&](const char* name, int components) -> std::optional<gltf::FloatData> {
    const int accessor = attribute(name);
    if (accessor < 0) return std::nullopt;
    const AccessorRef where = ref(accessor, fmt::format("{} of {}", name, label));
    gltf::FloatData data = gltf::read_floats(where, components);
    if (data.count != n)
      fail(fmt::format("accessor {} ({}): {} elements for {} positions", accessor, where.role,
                       data.count, n));
    check_finite(data, where);
    return data;
  };
  if (auto normals = read_per_vertex("NORMAL", 3))
    for (int i = 0; i < n; ++i)
      out.normals.emplace_back(normals->values[3 * i], normals->values[3 * i + 1],
                               normals->values[3 * i + 2]);
  if (auto uv = read_per_vertex("TEXCOORD_0", 2))
    for (int i = 0; i < n; ++i) out.uv0.emplace_back(uv->values[2 * i], uv->values[2 * i + 1]);
  if (const int color = attribute("COLOR_0"); color >= 0) {
    const bool rgba = color < static_cast<int>(model.accessors.size()) &&
                      model.accessors[color].type == TINYGLTF_TYPE_VEC4;
    const int components = rgba ? 4 : 3;
    if (auto colors = read_per_vertex("COLOR_0", components))
      for (int i = 0; i < n; ++i) {
        const float* c = &colors->values[components * i];
        out.colors.emplace_back(c[0], c[1], c[2], rgba ? c[3] : 1.0f);
      }
  }

  read_targets(mesh, prim, label, out);

  if (prim.indices >= 0) {
    const AccessorRef where = ref(prim.indices, "indices of " + label);
    gltf::UintData indices = gltf::read_uints(where, 1);
    for (std::uint32_t index : indices.values)
      if (index >= static_cast<std::uint32_t>(n))
        fail(fmt::format("accessor {} ({}): index {} is out of range ({} vertices)", where.index,
                         where.role, index, n));
    out.indices = triangulate(prim.mode, std::move(indices.values));
  } else {
    std::vector<std::uint32_t> sequential(n);
    for (int i = 0; i < n; ++i) sequential[i] = static_cast<std::uint32_t>(i);
    out.indices = triangulate(prim.mode, std::move(sequential));
  }

  if (skin >= 0 && attribute("JOINTS_0") >= 0 && attribute("WEIGHTS_0") >= 0) {
    out.skin = skin;
    read_influences(prim, label, out);
  } else if (skin >= 0) {
    diagnostics.warn(
        fmt::format("{}: {} belongs to a skinned node but has no JOINTS_0/WEIGHTS_0; drawn rigid",
                    path, label));
  }

  const int material = prim.material;
  if (material >= static_cast<int>(model.materials.size()))
    fail(fmt::format("{} uses a missing material {}", label, material));
  if (material >= 0) {
    const tinygltf::Material& src = model.materials[material];
    out.material.name = src.name;
    const auto& factor = src.pbrMetallicRoughness.baseColorFactor;
    if (factor.size() == 4)
      out.material.base_color_factor = glm::vec4(factor[0], factor[1], factor[2], factor[3]);
    const int texture = src.pbrMetallicRoughness.baseColorTexture.index;
    if (texture >= 0) {
      if (texture >= static_cast<int>(model.textures.size()))
        fail(fmt::format("material {} uses a missing texture {}", material, texture));
      const int source = model.textures[texture].source;
      if (source >= static_cast<int>(model.images.size()))
        fail(fmt::format("texture {} uses a missing image {}", texture, source));
      out.material.base_color_texture = source;  // image indices are kept as in the file
      out.material.base_color_uv_set = src.pbrMetallicRoughness.baseColorTexture.texCoord;
    }
  }
  scene.meshes.push_back(std::move(out));
}

// Morph target names: glTF has no field for them; exporters (Blender, three.js, gltfpack) put
// them in mesh.extras.targetNames.
std::string target_name(const tinygltf::Mesh& mesh, size_t t) {
  if (mesh.extras.Has("targetNames")) {
    const tinygltf::Value& names = mesh.extras.Get("targetNames");
    if (names.IsArray() && t < names.ArrayLen() && names.Get(static_cast<int>(t)).IsString())
      return names.Get(static_cast<int>(t)).Get<std::string>();
  }
  return fmt::format("target_{}", t);
}

void Importer::read_targets(const tinygltf::Mesh& mesh, const tinygltf::Primitive& prim,
                            const std::string& label, Mesh& out) {
  const int n = static_cast<int>(out.positions.size());
  if (!mesh.weights.empty() && mesh.weights.size() != prim.targets.size())
    fail(fmt::format("{} has {} morph targets but the mesh lists {} weights", label,
                     prim.targets.size(), mesh.weights.size()));
  for (size_t t = 0; t < prim.targets.size(); ++t) {
    MorphTarget target;
    target.name = target_name(mesh, t);
    auto read = [&](const char* attribute, std::vector<glm::vec3>& deltas) {
      auto it = prim.targets[t].find(attribute);
      if (it == prim.targets[t].end()) return;
      const AccessorRef where =
          ref(it->second, fmt::format("{} of morph target {} of {}", attribute, t, label));
      const gltf::FloatData data = gltf::read_floats(where, 3);
      if (data.count != n)
        fail(fmt::format("accessor {} ({}): {} elements for {} positions", where.index, where.role,
                         data.count, n));
      check_finite(data, where);
      deltas.resize(n);
      for (int i = 0; i < n; ++i)
        deltas[i] = glm::vec3(data.values[3 * i], data.values[3 * i + 1], data.values[3 * i + 2]);
    };
    read("POSITION", target.position_deltas);
    read("NORMAL", target.normal_deltas);
    out.targets.push_back(std::move(target));
  }
}

void Importer::read_influences(const tinygltf::Primitive& prim, const std::string& label,
                               Mesh& out) {
  const int n = static_cast<int>(out.positions.size());
  const int joint_count = static_cast<int>(scene.skins[out.skin].joints.size());
  // All JOINTS_k/WEIGHTS_k sets, concatenated per vertex: 4 * sets influences.
  std::vector<std::vector<std::uint32_t>> joint_sets;
  std::vector<std::vector<float>> weight_sets;
  for (int set = 0;; ++set) {
    auto j = prim.attributes.find(fmt::format("JOINTS_{}", set));
    auto w = prim.attributes.find(fmt::format("WEIGHTS_{}", set));
    if (j == prim.attributes.end() || w == prim.attributes.end()) {
      if ((j == prim.attributes.end()) != (w == prim.attributes.end()))
        fail(fmt::format("{0} has JOINTS_{1} without WEIGHTS_{1} or the reverse", label, set));
      break;
    }
    const AccessorRef jref = ref(j->second, fmt::format("JOINTS_{} of {}", set, label));
    const AccessorRef wref = ref(w->second, fmt::format("WEIGHTS_{} of {}", set, label));
    gltf::UintData joints = gltf::read_uints(jref, 4);
    gltf::FloatData weights = gltf::read_floats(wref, 4);
    if (joints.count != n)
      fail(fmt::format("accessor {} ({}): {} elements for {} positions", jref.index, jref.role,
                       joints.count, n));
    if (weights.count != n)
      fail(fmt::format("accessor {} ({}): {} elements for {} positions", wref.index, wref.role,
                       weights.count, n));
    check_finite(weights, wref);
    for (int i = 0; i < n * 4; ++i) {
      if (weights.values[i] < 0.0f) {
        error(fmt::format("accessor {} ({}): vertex {} has a negative weight {}", wref.index,
                          wref.role, i / 4, weights.values[i]));
        break;
      }
    }
    int zero_weight_out_of_range = 0;
    for (int i = 0; i < n * 4; ++i) {
      if (joints.values[i] < static_cast<std::uint32_t>(joint_count)) continue;
      if (weights.values[i] != 0.0f) {
        error(fmt::format("accessor {} ({}): vertex {} uses joint {} but the skin has {} joints",
                          jref.index, jref.role, i / 4, joints.values[i], joint_count));
        break;
      }
      ++zero_weight_out_of_range;
      joints.values[i] = 0;  // harmless: its weight is zero
    }
    if (zero_weight_out_of_range)
      diagnostics.warn(
          fmt::format("{}: {}: {} zero-weight influences name joints past the skin's {}; ignored",
                      path, jref.role, zero_weight_out_of_range, joint_count));
    joint_sets.push_back(std::move(joints.values));
    weight_sets.push_back(std::move(weights.values));
  }
  const size_t per_vertex = joint_sets.size() * 4;
  std::vector<std::uint32_t> vj(per_vertex);
  std::vector<float> vw(per_vertex);
  out.joints.resize(n);
  out.weights.resize(n);
  for (int i = 0; i < n; ++i) {
    for (size_t s = 0; s < joint_sets.size(); ++s)
      for (int c = 0; c < 4; ++c) {
        vj[s * 4 + c] = joint_sets[s][i * 4 + c];
        vw[s * 4 + c] = std::isfinite(weight_sets[s][i * 4 + c]) ? weight_sets[s][i * 4 + c] : 0.0f;
      }
    pack_influences(vj, vw, out.joints[i], out.weights[i], scene.report);
  }
}

void Importer::import_images() {
  for (size_t i = 0; i < model.images.size(); ++i) {
    const tinygltf::Image& src = model.images[i];
    TextureImage image;
    image.name = src.name;
    if (src.uri.rfind("data:", 0) != 0) image.uri = src.uri;
    image.mime_type = src.mimeType;
    image.encoded = src.image;
    if (image.encoded.empty())
      diagnostics.warn(fmt::format(
          "{}: image {} ('{}') could not be read; materials using it get their base colour "
          "factor alone",
          path, i, src.uri.empty() ? src.name : src.uri));
    scene.images.push_back(std::move(image));
  }
}

Interpolation Importer::interpolation_of(const tinygltf::AnimationSampler& sampler,
                                         const std::string& label, int index) const {
  if (sampler.interpolation == "STEP") return Interpolation::kStep;
  if (sampler.interpolation == "LINEAR" || sampler.interpolation.empty())
    return Interpolation::kLinear;
  if (sampler.interpolation == "CUBICSPLINE") return Interpolation::kCubicSpline;
  fail(fmt::format("{} sampler {} has an unknown interpolation '{}'", label, index,
                   sampler.interpolation));
}

std::vector<float> Importer::key_times(const tinygltf::AnimationSampler& sampler,
                                       const std::string& label, int index) {
  const AccessorRef in_ref =
      ref(sampler.input, fmt::format("input of {} sampler {}", label, index));
  const gltf::FloatData times = gltf::read_floats(in_ref, 1);
  check_finite(times, in_ref);
  if (times.count == 0) fail(fmt::format("accessor {} ({}): no keys", in_ref.index, in_ref.role));
  for (int k = 1; k < times.count; ++k)
    if (!(times.values[k] > times.values[k - 1]))
      fail(fmt::format("accessor {} ({}): key times do not increase at key {}", in_ref.index,
                       in_ref.role, k));
  return times.values;
}

void Importer::import_weights_channel(const tinygltf::AnimationChannel& ch,
                                      const tinygltf::AnimationSampler& sampler,
                                      const std::string& label, size_t c, Clip& clip) {
  const tinygltf::Node& node = model.nodes[ch.target_node];
  size_t targets = 0;  // the same in every primitive, as glTF requires; the largest if not
  if (node.mesh >= 0 && node.mesh < static_cast<int>(model.meshes.size()))
    for (const tinygltf::Primitive& prim : model.meshes[node.mesh].primitives)
      targets = std::max(targets, prim.targets.size());
  if (targets == 0) {
    diagnostics.warn(fmt::format(
        "{}: {} channel {} animates morph weights of node {}, which has no morph targets; ignored",
        path, label, c, ch.target_node));
    return;
  }
  Channel channel;
  channel.node = node_map[ch.target_node];
  channel.path = ChannelPath::kWeights;
  channel.interpolation = interpolation_of(sampler, label, ch.sampler);
  channel.targets = static_cast<int>(targets);
  channel.times = key_times(sampler, label, ch.sampler);
  const AccessorRef out_ref =
      ref(sampler.output, fmt::format("output of {} sampler {}", label, ch.sampler));
  const gltf::FloatData values = gltf::read_floats(out_ref, 1);
  check_finite(values, out_ref);
  const int per_key = channel.interpolation == Interpolation::kCubicSpline ? 3 : 1;
  const size_t expected = channel.times.size() * per_key * channel.targets;
  if (static_cast<size_t>(values.count) != expected)
    fail(fmt::format("accessor {} ({}): {} weights for {} keys x {} morph targets{} (expected {})",
                     out_ref.index, out_ref.role, values.count, channel.times.size(),
                     channel.targets, per_key == 3 ? " x 3 (CUBICSPLINE)" : "", expected));
  channel.weights = values.values;
  clip.duration = std::max(clip.duration, channel.times.back());
  clip.channels.push_back(std::move(channel));
}

void Importer::import_clips() {
  for (size_t a = 0; a < model.animations.size(); ++a) {
    const tinygltf::Animation& src = model.animations[a];
    Clip clip;
    clip.name = src.name;
    const std::string label = src.name.empty() ? fmt::format("animation {}", a)
                                               : fmt::format("animation {} ('{}')", a, src.name);
    for (size_t c = 0; c < src.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = src.channels[c];
      if (ch.target_node < 0 || ch.target_node >= static_cast<int>(model.nodes.size()))
        fail(fmt::format("{} channel {} targets a missing node {}", label, c, ch.target_node));
      if (node_map[ch.target_node] < 0) {
        diagnostics.warn(
            fmt::format("{}: {} animates node {}, which is not in the imported scene; ignored",
                        path, label, ch.target_node));
        continue;
      }
      if (ch.sampler < 0 || ch.sampler >= static_cast<int>(src.samplers.size()))
        fail(fmt::format("{} channel {} uses a missing sampler {}", label, c, ch.sampler));
      const tinygltf::AnimationSampler& sampler = src.samplers[ch.sampler];
      if (ch.target_path == "weights") {
        import_weights_channel(ch, sampler, label, c, clip);
        continue;
      }
      Channel channel;
      channel.node = node_map[ch.target_node];
      int components = 3;
      if (ch.target_path == "translation")
        channel.path = ChannelPath::kTranslation;
      else if (ch.target_path == "rotation")
        channel.path = ChannelPath::kRotation, components = 4;
      else if (ch.target_path == "scale")
        channel.path = ChannelPath::kScale;
      else
        fail(
            fmt::format("{} channel {} has an unknown target path '{}'", label, c, ch.target_path));
      channel.interpolation = interpolation_of(sampler, label, ch.sampler);
      channel.times = key_times(sampler, label, ch.sampler);
      const AccessorRef out_ref =
          ref(sampler.output, fmt::format("output of {} sampler {}", label, ch.sampler));
      const gltf::FloatData values = gltf::read_floats(out_ref, components);
      check_finite(values, out_ref);
      const int per_key = channel.interpolation == Interpolation::kCubicSpline ? 3 : 1;
      const int keys = static_cast<int>(channel.times.size());
      if (values.count != keys * per_key)
        fail(fmt::format("accessor {} ({}): {} values for {} keys (expected {})", out_ref.index,
                         out_ref.role, values.count, keys, keys * per_key));
      for (int v = 0; v < values.count; ++v) {
        const float* p = &values.values[v * components];
        channel.values.emplace_back(p[0], p[1], p[2], components == 4 ? p[3] : 0.0f);
      }
      clip.duration = std::max(clip.duration, channel.times.back());
      clip.channels.push_back(std::move(channel));
    }
    scene.clips.push_back(std::move(clip));
  }
}

}  // namespace

Scene import_gltf(const std::string& path, Diagnostics& diagnostics) {
  const tinygltf::Model model = load_model(path, diagnostics);
  Importer importer{path, model, diagnostics, Scene{}, {}, {}};
  importer.scene.source = path;
  importer.import_nodes();
  importer.check_declared_sizes();
  importer.import_skins();
  importer.import_images();
  importer.import_meshes();
  importer.import_clips();
  validate_scene(importer.scene);
  return std::move(importer.scene);
}

}  // namespace skinbake
