// OBJ sequences: one Wavefront OBJ per frame, "<stem>_<frame>.obj" (frame zero-padded to 4
// digits), each written atomically. Per mesh an "o" group; v (and vn with normals, vt with UVs)
// in cache order; faces with 1-based indices into the file's running vertex count.
#include <fmt/format.h>

#include "cache/atomic_file.h"
#include "cache/cache_writers.h"

namespace skinbake {
namespace {

class ObjWriter : public CacheWriter {
 public:
  ObjWriter(const std::filesystem::path& path, const CacheLayout& layout)
      : path_(path), layout_(layout) {
    for (const CacheLayout::MeshPart& mesh : layout.meshes) uvs_ = uvs_ || !mesh.uvs.empty();
  }

  void write_frame(int frame, double time, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3> normals) override {
    const std::string name = frame < 0
                                 ? fmt::format("{}_-{:04d}.obj", path_.stem().string(), -frame)
                                 : fmt::format("{}_{:04d}.obj", path_.stem().string(), frame);
    AtomicFile file(path_.parent_path() / name);
    std::string text = fmt::format("# skinbake frame {} (t = {:.6f} s)\n", frame, time);
    for (const CacheLayout::MeshPart& mesh : layout_.meshes) {
      text += fmt::format("o {}\n", mesh.name.empty() ? "mesh" : mesh.name);
      for (size_t v = 0; v < mesh.vertices; ++v) {
        const glm::vec3& p = positions[mesh.first_vertex + v];
        text += fmt::format("v {:.7g} {:.7g} {:.7g}\n", p.x, p.y, p.z);
      }
      if (layout_.normals)
        for (size_t v = 0; v < mesh.vertices; ++v) {
          const glm::vec3& n = normals[mesh.first_vertex + v];
          text += fmt::format("vn {:.7g} {:.7g} {:.7g}\n", n.x, n.y, n.z);
        }
      // vt indices must run with v indices: a mesh without UVs still writes one (0 0) per vertex.
      if (uvs_)
        for (size_t v = 0; v < mesh.vertices; ++v) {
          const glm::vec2 uv = mesh.uvs.empty() ? glm::vec2(0.0f, 1.0f) : mesh.uvs[v];
          text += fmt::format("vt {:.7g} {:.7g}\n", uv.x,
                              1.0f - uv.y);  // OBJ's V points up, glTF's down
        }
      const bool uvs = uvs_;
      for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        text += "f";
        for (int k = 0; k < 3; ++k) {
          const size_t index = mesh.first_vertex + mesh.indices[i + k] + 1;
          if (uvs && layout_.normals)
            text += fmt::format(" {0}/{0}/{0}", index);
          else if (uvs)
            text += fmt::format(" {0}/{0}", index);
          else if (layout_.normals)
            text += fmt::format(" {0}//{0}", index);
          else
            text += fmt::format(" {}", index);
        }
        text += "\n";
      }
      file.write(text);
      text.clear();
    }
    file.write(text);
    file.commit();
  }
  void finish() override {}

 private:
  std::filesystem::path path_;
  CacheLayout layout_;
  bool uvs_ = false;
};

}  // namespace

std::unique_ptr<CacheWriter> open_obj_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout) {
  return std::make_unique<ObjWriter>(path, layout);
}

}  // namespace skinbake
