#include "gltf_builder.h"

#include <cstring>
#include <stdexcept>

namespace skinbake::authoring {

GltfBuilder::GltfBuilder() {
  model.asset.version = "2.0";
  model.asset.generator = "skinbake gltf_builder";
  model.buffers.emplace_back();
  model.scenes.emplace_back();
  model.defaultScene = 0;
}

int GltfBuilder::add_view(const void* data, size_t bytes, int byte_stride) {
  std::vector<unsigned char>& buffer = model.buffers[0].data;
  while (buffer.size() % 4) buffer.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes;
  view.byteStride = byte_stride;
  const auto* p = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), p, p + bytes);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

int GltfBuilder::add_accessor(const void* data, size_t bytes, int count, int component_type,
                              int type, bool normalized) {
  tinygltf::Accessor accessor;
  accessor.bufferView = add_view(data, bytes);
  accessor.byteOffset = 0;
  accessor.count = count;
  accessor.componentType = component_type;
  accessor.type = type;
  accessor.normalized = normalized;
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

int GltfBuilder::add_floats(const std::vector<float>& values) {
  const int a =
      add_accessor(values.data(), values.size() * sizeof(float), static_cast<int>(values.size()),
                   TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR);
  if (!values.empty()) {  // animation inputs must carry min/max
    model.accessors[a].minValues = {values.front()};
    model.accessors[a].maxValues = {values.back()};
  }
  return a;
}

int GltfBuilder::add_vec2(const std::vector<glm::vec2>& values) {
  return add_accessor(values.data(), values.size() * sizeof(glm::vec2),
                      static_cast<int>(values.size()), TINYGLTF_COMPONENT_TYPE_FLOAT,
                      TINYGLTF_TYPE_VEC2);
}

int GltfBuilder::add_vec3(const std::vector<glm::vec3>& values, bool with_bounds) {
  const int a = add_accessor(values.data(), values.size() * sizeof(glm::vec3),
                             static_cast<int>(values.size()), TINYGLTF_COMPONENT_TYPE_FLOAT,
                             TINYGLTF_TYPE_VEC3);
  if (with_bounds && !values.empty()) {
    glm::vec3 lo = values[0], hi = values[0];
    for (const glm::vec3& v : values) lo = glm::min(lo, v), hi = glm::max(hi, v);
    model.accessors[a].minValues = {lo.x, lo.y, lo.z};
    model.accessors[a].maxValues = {hi.x, hi.y, hi.z};
  }
  return a;
}

int GltfBuilder::add_vec4(const std::vector<glm::vec4>& values) {
  return add_accessor(values.data(), values.size() * sizeof(glm::vec4),
                      static_cast<int>(values.size()), TINYGLTF_COMPONENT_TYPE_FLOAT,
                      TINYGLTF_TYPE_VEC4);
}

int GltfBuilder::add_mat4(const std::vector<glm::mat4>& values) {
  return add_accessor(values.data(), values.size() * sizeof(glm::mat4),
                      static_cast<int>(values.size()), TINYGLTF_COMPONENT_TYPE_FLOAT,
                      TINYGLTF_TYPE_MAT4);
}

int GltfBuilder::add_indices(const std::vector<std::uint32_t>& values) {
  return add_accessor(values.data(), values.size() * sizeof(std::uint32_t),
                      static_cast<int>(values.size()), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                      TINYGLTF_TYPE_SCALAR);
}

int GltfBuilder::add_joints_u8(const std::vector<glm::u8vec4>& values) {
  return add_accessor(values.data(), values.size() * sizeof(glm::u8vec4),
                      static_cast<int>(values.size()), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                      TINYGLTF_TYPE_VEC4);
}

int GltfBuilder::add_joints_u16(const std::vector<glm::u16vec4>& values) {
  return add_accessor(values.data(), values.size() * sizeof(glm::u16vec4),
                      static_cast<int>(values.size()), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                      TINYGLTF_TYPE_VEC4);
}

int GltfBuilder::add_node(const std::string& name, int parent) {
  tinygltf::Node node;
  node.name = name;
  model.nodes.push_back(node);
  const int index = static_cast<int>(model.nodes.size()) - 1;
  if (parent >= 0)
    model.nodes[parent].children.push_back(index);
  else
    model.scenes[0].nodes.push_back(index);
  return index;
}

void GltfBuilder::write(const std::string& path, bool binary, bool embed_images) {
  model.buffers[0].uri.clear();
  for (auto& mesh : model.meshes)
    for (auto& prim : mesh.primitives)
      if (prim.mode < 0)
        prim.mode = TINYGLTF_MODE_TRIANGLES;  // tinygltf's "unset" is not valid glTF
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, path, embed_images, /*embedBuffers=*/true,
                                   /*prettyPrint=*/!binary, /*writeBinary=*/binary))
    throw std::runtime_error("could not write " + path);
}

int GltfBuilder::add_skin(const std::vector<int>& joints,
                          const std::vector<glm::mat4>& inverse_binds) {
  tinygltf::Skin skin;
  skin.joints = joints;
  skin.inverseBindMatrices = add_mat4(inverse_binds);
  model.skins.push_back(skin);
  return static_cast<int>(model.skins.size()) - 1;
}

int GltfBuilder::add_mesh_node(const std::string& name, const tinygltf::Primitive& primitive,
                               int skin) {
  tinygltf::Mesh mesh;
  mesh.name = name;
  mesh.primitives.push_back(primitive);
  model.meshes.push_back(mesh);
  const int node = add_node(name);
  model.nodes[node].mesh = static_cast<int>(model.meshes.size()) - 1;
  model.nodes[node].skin = skin;
  return node;
}

}  // namespace skinbake::authoring
