#include "vat/vat_mesh.h"

#include <cstring>
#include <sstream>

#include <fmt/format.h>
#include <tiny_gltf.h>

#include "cache/atomic_file.h"
#include "core/error.h"

namespace skinbake {
namespace {

// Appends `count` elements of `components` floats (or uint32 indices) as a bufferView and an
// accessor; returns the accessor's index.
template <typename T>
int add_accessor(tinygltf::Model& model, const std::vector<T>& values, int type, int component,
                 int target) {
  std::vector<unsigned char>& data = model.buffers[0].data;
  while (data.size() % 4) data.push_back(0);  // accessors start 4-byte aligned
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = values.size() * sizeof(T);
  view.target = target;
  data.resize(data.size() + view.byteLength);
  std::memcpy(data.data() + view.byteOffset, values.data(), view.byteLength);
  model.bufferViews.push_back(view);
  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(model.bufferViews.size()) - 1;
  accessor.componentType = component;
  accessor.type = type;
  accessor.count = values.size();
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size()) - 1;
}

}  // namespace

void write_vat_mesh(const std::filesystem::path& path, const std::vector<VatMeshPart>& parts) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "skinbake vat";
  model.buffers.resize(1);
  model.scenes.resize(1);
  model.defaultScene = 0;
  for (const VatMeshPart& part : parts) {
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    const int position = add_accessor(model, part.positions, TINYGLTF_TYPE_VEC3,
                                      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
    glm::vec3 lo(0.0f), hi(0.0f);  // glTF requires POSITION's bounds
    for (size_t i = 0; i < part.positions.size(); ++i) {
      lo = i ? glm::min(lo, part.positions[i]) : part.positions[i];
      hi = i ? glm::max(hi, part.positions[i]) : part.positions[i];
    }
    model.accessors[position].minValues = {lo.x, lo.y, lo.z};
    model.accessors[position].maxValues = {hi.x, hi.y, hi.z};
    primitive.attributes["POSITION"] = position;
    if (!part.normals.empty())
      primitive.attributes["NORMAL"] =
          add_accessor(model, part.normals, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                       TINYGLTF_TARGET_ARRAY_BUFFER);
    if (!part.uv0.empty())
      primitive.attributes["TEXCOORD_0"] =
          add_accessor(model, part.uv0, TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT,
                       TINYGLTF_TARGET_ARRAY_BUFFER);
    primitive.attributes["TEXCOORD_1"] =
        add_accessor(model, part.uv1, TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT,
                     TINYGLTF_TARGET_ARRAY_BUFFER);
    primitive.indices =
        add_accessor(model, part.indices, TINYGLTF_TYPE_SCALAR,
                     TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    tinygltf::Mesh mesh;
    mesh.name = part.name;
    mesh.primitives.push_back(primitive);
    model.meshes.push_back(mesh);
    tinygltf::Node node;  // at the origin: the vertices are already in world space
    node.name = part.name;
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    model.nodes.push_back(node);
    model.scenes[0].nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true))
    throw OutputError(fmt::format("{}: the glTF writer failed", path.string()));
  AtomicFile file(path);
  file.write(out.str());
  file.commit();
}

}  // namespace skinbake
