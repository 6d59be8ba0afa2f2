#include "support/morph_assets.h"

#include <glm/gtc/quaternion.hpp>

#include "gltf_builder.h"

namespace skinbake::test {
namespace {

using authoring::GltfBuilder;

// The triangle of write_morph_triangle, without animation; returns the mesh index 0 on node 0.
GltfBuilder morph_triangle(const std::vector<double>& node_weights) {
  GltfBuilder b;
  const int face = b.add_node("face");
  b.model.nodes[face].translation = {0, 0, 1};
  b.model.nodes[face].mesh = 0;
  b.model.nodes[face].weights = node_weights;
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = b.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, true);
  prim.attributes["NORMAL"] = b.add_vec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
  prim.indices = b.add_indices({0, 1, 2});
  prim.targets.push_back({{"POSITION", b.add_vec3({{0, 0, 1}, {0, 0, 0}, {0, 0, 0}}, true)},
                          {"NORMAL", b.add_vec3({{1, 0, 0}, {0, 0, 0}, {0, 0, 0}})}});
  prim.targets.push_back({{"POSITION", b.add_vec3({{1, 0, 0}, {1, 0, 0}, {1, 0, 0}}, true)}});
  tinygltf::Mesh mesh;
  mesh.name = "triangle";
  mesh.primitives.push_back(prim);
  mesh.weights = {0.5, 0.0};
  tinygltf::Value::Array names{tinygltf::Value(std::string("A")),
                               tinygltf::Value(std::string("B"))};
  tinygltf::Value::Object extras{{"targetNames", tinygltf::Value(names)}};
  mesh.extras = tinygltf::Value(extras);
  b.model.meshes.push_back(mesh);
  return b;
}

void add_weights_clip(GltfBuilder& b, int node, const std::vector<float>& times,
                      const std::vector<float>& weights, const std::string& interpolation) {
  tinygltf::Animation anim;
  anim.name = "expressions";
  tinygltf::AnimationSampler sampler;
  sampler.input = b.add_floats(times);
  sampler.output = b.add_floats(weights);
  sampler.interpolation = interpolation;
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = node;
  channel.target_path = "weights";
  anim.channels.push_back(channel);
  b.model.animations.push_back(anim);
}

}  // namespace

void write_morph_triangle(const std::filesystem::path& path, const std::string& interpolation,
                          const std::vector<double>& node_weights) {
  GltfBuilder b = morph_triangle(node_weights);
  if (interpolation == "CUBICSPLINE")
    // Per key: in-tangents (A, B), values (A, B), out-tangents (A, B).
    add_weights_clip(b, 0, {0, 2}, {0, 0, 0, 0, 1, 0, 0, 2, 1, 1, 0, 0}, interpolation);
  else
    add_weights_clip(b, 0, {0, 1, 2}, {0, 0, 1, 0.5f, 0, 1}, interpolation);
  b.write(path.string());
}

void write_morph_skin(const std::filesystem::path& path) {
  GltfBuilder b;
  const int root = b.add_node("root");
  const int child = b.add_node("child", root);
  b.model.nodes[child].translation = {0, 1, 0};
  glm::mat4 ib1(1.0f);
  ib1[3] = glm::vec4(0, -1, 0, 1);
  const int skin = b.add_skin({root, child}, {glm::mat4(1.0f), ib1});
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = b.add_vec3({{1, 1, 0}, {0, 0, 0}, {0, 1, 0}}, true);
  prim.attributes["JOINTS_0"] = b.add_joints_u8({{1, 0, 0, 0}, {0, 0, 0, 0}, {0, 1, 0, 0}});
  prim.attributes["WEIGHTS_0"] = b.add_vec4({{1, 0, 0, 0}, {1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}});
  prim.indices = b.add_indices({0, 1, 2});
  prim.targets.push_back({{"POSITION", b.add_vec3({{1, 0, 0}, {0, 0, 0}, {0, 0, 0}}, true)}});
  const int node = b.add_mesh_node("arm", prim, skin);
  add_weights_clip(b, node, {0, 1}, {0, 1}, "LINEAR");
  tinygltf::AnimationSampler turn;
  turn.input = b.add_floats({0, 1});
  const glm::quat q = glm::angleAxis(glm::radians(90.0f), glm::vec3(0, 0, 1));
  turn.output = b.add_vec4({{0, 0, 0, 1}, {q.x, q.y, q.z, q.w}});
  b.model.animations[0].samplers.push_back(turn);
  tinygltf::AnimationChannel channel;
  channel.sampler = 1;
  channel.target_node = child;
  channel.target_path = "rotation";
  b.model.animations[0].channels.push_back(channel);
  b.write(path.string());
}

void write_sparse_morph(const std::filesystem::path& path) {
  GltfBuilder b = morph_triangle({});
  tinygltf::Accessor sparse;
  sparse.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  sparse.type = TINYGLTF_TYPE_VEC3;
  sparse.count = 3;
  sparse.bufferView = -1;  // all zeros, then the substitutions
  sparse.minValues = {0, 0, 0};
  sparse.maxValues = {0, 2, 0};
  const std::vector<std::uint8_t> indices = {1};
  const std::vector<glm::vec3> values = {{0, 2, 0}};
  sparse.sparse.isSparse = true;
  sparse.sparse.count = 1;
  sparse.sparse.indices.bufferView = b.add_view(indices.data(), indices.size());
  sparse.sparse.indices.byteOffset = 0;
  sparse.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  sparse.sparse.values.bufferView = b.add_view(values.data(), values.size() * sizeof(glm::vec3));
  sparse.sparse.values.byteOffset = 0;
  b.model.accessors.push_back(sparse);
  b.model.meshes[0].primitives[0].targets[1]["POSITION"] =
      static_cast<int>(b.model.accessors.size()) - 1;
  add_weights_clip(b, 0, {0, 1, 2}, {0, 0, 1, 0.5f, 0, 1}, "LINEAR");
  b.write(path.string());
}

void write_many_targets(const std::filesystem::path& path, int targets) {
  GltfBuilder b;
  const int node = b.add_node("many");
  b.model.nodes[node].mesh = 0;
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = b.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, true);
  prim.indices = b.add_indices({0, 1, 2});
  for (int t = 0; t < targets; ++t) {
    std::vector<glm::vec3> deltas(3, glm::vec3(0.0f));
    deltas[t % 3] = glm::vec3((t + 1) / 1000.0f, 0, 0);
    prim.targets.push_back({{"POSITION", b.add_vec3(deltas, true)}});
    b.model.nodes[node].weights.push_back(t % 2 == 0 ? 1.0 : 0.5);
  }
  tinygltf::Mesh mesh;
  mesh.name = "many";
  mesh.primitives.push_back(prim);
  b.model.meshes.push_back(mesh);
  b.write(path.string());
}

}  // namespace skinbake::test
