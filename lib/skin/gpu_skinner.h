// GPU skinning through transform feedback: the same math as the CPU reference (morph targets,
// then linear blend or dual-quaternion skinning; shaders/skinning.glsl), for a set of meshes,
// with two frames in flight so that reading frame k back overlaps skinning frame k + 1. Static
// vertex data (morph deltas included, in a buffer texture: no fixed target limit) are uploaded
// once; per frame only the joint data (7 RGBA32F texels per joint, in a buffer texture: no fixed
// joint limit) and the list of targets with a non-zero weight move.
#pragma once

#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "anim/sampler.h"
#include "gl/gl_objects.h"
#include "scene/scene.h"
#include "skin/skinning_method.h"

namespace skinbake {

class GpuSkinner {
 public:
  static constexpr int kFramesInFlight = 2;

  // Uploads `meshes` (indices into scene.meshes, in output order); rigid meshes are moved by
  // their node's world matrix. A GL context must be current and outlive the skinner; `scene`
  // must outlive it too.
  GpuSkinner(const Scene& scene, std::vector<int> meshes,
             SkinningMethod method = SkinningMethod::kLinear);

  size_t vertex_count() const { return total_vertices_; }
  int in_flight() const { return in_flight_; }

  // Queues skinning at `pose`; at most kFramesInFlight frames may be queued before retrieve().
  void submit(const Pose& pose);

  // Waits for the oldest queued frame and copies its world-space positions and unit normals
  // (zero where a mesh has none) out, vertices of the meshes in order.
  void retrieve(std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals);

  // The GPU buffers of the oldest queued frame (tightly packed vec3 per vertex, in mesh order),
  // for drawing straight from them; discard() then drops that frame without reading it back.
  struct Output {
    GLuint positions = 0, normals = 0;
  };
  Output oldest_output() const;
  void discard();

  // First vertex of each uploaded mesh in the output buffers, in the order given.
  std::vector<size_t> first_vertices() const;

 private:
  struct MeshBuffers {
    int mesh = -1;
    size_t first_vertex = 0, vertices = 0;
    int joint_base = 0;  // first palette entry of its skin (or of its rigid node)
    bool has_normals = false;
    gl::VertexArray vao;
    gl::Buffer positions, normals, joints, weights;
    gl::Buffer morph_deltas;  // 2 RGBA32F texels per vertex and target (shaders/skinning.glsl)
    gl::Texture morph_texture;
  };
  struct Slot {
    gl::Buffer joint_data;
    gl::Texture joint_texture;
    gl::Buffer out_positions, out_normals;
    gl::Fence done;
  };

  const Scene& scene_;
  SkinningMethod method_;
  std::vector<MeshBuffers> meshes_;
  std::vector<int> skin_base_;  // palette base per skin, -1 when no selected mesh uses it
  int palette_size_ = 0;        // joints in the per-frame palette
  size_t total_vertices_ = 0;
  gl::Program program_;
  // Surfaceless contexts have no default framebuffer, and drawing without a complete one is an
  // error even with rasterization discarded: a 1x1 target stands in.
  gl::Framebuffer framebuffer_;
  gl::Renderbuffer colour_;
  GLint joint_base_uniform_ = -1, morph_first_uniform_ = -1, morph_count_uniform_ = -1,
        morph_vertices_uniform_ = -1;
  std::array<Slot, kFramesInFlight> slots_;
  int next_slot_ = 0, in_flight_ = 0;
  std::vector<float> texels_;                     // staging for the per-frame palette
  std::vector<std::pair<int, int>> morph_lists_;  // per mesh: first texel, count of active targets
};

}  // namespace skinbake
