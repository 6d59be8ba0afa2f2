// Vertex-cache writers: PC2, MDD, NPY, OBJ sequences (byte layouts in SPEC.md) and USD text. A
// writer gets every frame's vertices in cache order, one frame at a time, and holds no more than
// one frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace skinbake {

enum class CacheFormat { kPc2, kMdd, kNpy, kObj, kUsda };

// "pc2", "mdd", "npy", "obj" or "usda"; throws InputError otherwise.
CacheFormat parse_cache_format(const std::string& name);
// The format implied by the extension of `path` (.pc2, .mdd, .npy, .obj, .usda); throws
// InputError.
CacheFormat cache_format_of(const std::filesystem::path& path);
const char* cache_format_name(CacheFormat format);

// What the writer needs to know before the first frame.
struct CacheLayout {
  struct MeshPart {
    std::string name;
    size_t first_vertex = 0, vertices = 0;
    std::vector<std::uint32_t> indices;  // triangles, mesh-local (OBJ, USD)
    std::vector<glm::vec2> uvs;          // empty or one per vertex (OBJ only)
    int mesh = -1;                       // its index in Scene::meshes
  };
  std::vector<MeshPart> meshes;
  size_t vertices = 0;
  int first_frame = 0;
  int frame_count = 0;
  double fps = 30.0;
  bool normals = false;  // NPY: a second array; OBJ: vn lines; USD: normals samples
};

class CacheWriter {
 public:
  virtual ~CacheWriter() = default;
  // Frame `frame` (absolute number) at `time` seconds; normals are empty unless layout.normals.
  virtual void write_frame(int frame, double time, std::span<const glm::vec3> positions,
                           std::span<const glm::vec3> normals) = 0;
  // Completes the output (renames it into place). Without it, nothing complete-looking remains.
  virtual void finish() = 0;
};

// Opens a writer for `path`. OBJ sequences write "<stem>_<frame>.obj" beside `path` (frame with
// at least 4 digits); NPY normals go to "<stem>_normals.npy". Throws OutputError.
std::unique_ptr<CacheWriter> open_cache_writer(CacheFormat format,
                                               const std::filesystem::path& path,
                                               const CacheLayout& layout);

}  // namespace skinbake
