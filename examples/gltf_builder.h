// A small helper for authoring glTF files from code: appends typed arrays to one buffer and
// creates the matching bufferView + accessor. Used by the example generator and by the tests
// that need hand-built (or deliberately broken) assets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

namespace skinbake::authoring {

struct GltfBuilder {
  tinygltf::Model model;

  GltfBuilder();

  // Appends `bytes` to buffer 0 (4-byte aligned) as a new bufferView; returns the view index.
  int add_view(const void* data, size_t bytes, int byte_stride = 0);
  // Adds an accessor over a new bufferView holding `data`; returns the accessor index.
  int add_accessor(const void* data, size_t bytes, int count, int component_type, int type,
                   bool normalized = false);

  int add_floats(const std::vector<float>& values);  // SCALAR
  int add_vec2(const std::vector<glm::vec2>& values);
  int add_vec3(const std::vector<glm::vec3>& values,
               bool with_bounds = false);  // bounds: POSITION needs min/max
  int add_vec4(const std::vector<glm::vec4>& values);
  int add_mat4(const std::vector<glm::mat4>& values);
  int add_indices(const std::vector<std::uint32_t>& values);  // UNSIGNED_INT SCALAR
  int add_joints_u8(const std::vector<glm::u8vec4>& values);
  int add_joints_u16(const std::vector<glm::u16vec4>& values);

  int add_node(const std::string& name,
               int parent = -1);  // appends to parent's children (or scene 0)

  // A skin over `joints` (node indices) with one inverse bind matrix each; returns its index.
  int add_skin(const std::vector<int>& joints, const std::vector<glm::mat4>& inverse_binds);
  // A mesh of one primitive, and a root node instancing it (skinned when skin >= 0); returns the
  // node index.
  int add_mesh_node(const std::string& name, const tinygltf::Primitive& primitive, int skin = -1);

  // Writes .gltf (buffers embedded as data URIs) or .glb; images are embedded unless told not
  // to (then they stay references to their `uri`). Throws std::runtime_error on failure.
  void write(const std::string& path, bool binary = false, bool embed_images = true);
};

}  // namespace skinbake::authoring
