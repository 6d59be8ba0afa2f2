// The mesh that goes with a vertex animation texture: the rest mesh as a binary glTF (.glb), one
// glTF mesh per cache mesh in cache order, every vertex with TEXCOORD_1 = its VAT texel centre,
// so that an engine imports mesh, textures and metadata together.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace skinbake {

struct VatMeshPart {
  std::string name;
  std::vector<glm::vec3> positions, normals;  // world space, Y up, metres; normals may be empty
  std::vector<glm::vec2> uv0;                 // empty or one per vertex (TEXCOORD_0)
  std::vector<glm::vec2> uv1;                 // one per vertex: the VAT texel (TEXCOORD_1)
  std::vector<std::uint32_t> indices;         // triangles, part-local
};

// Writes the parts as `path` (.glb), atomically. Throws OutputError.
void write_vat_mesh(const std::filesystem::path& path, const std::vector<VatMeshPart>& parts);

}  // namespace skinbake
