// Offscreen rendering of a posed scene: skin on the GPU (GpuSkinner's transform feedback), draw
// the skinned vertices straight from its buffers into a multisampled framebuffer, resolve, and
// read back a linear float image. Needs a current GL context that outlives the renderer.
#pragma once

#include <array>
#include <map>
#include <vector>

#include "core/diagnostics.h"
#include "gl/gl_objects.h"
#include "image/image.h"
#include "render/camera.h"
#include "skin/gpu_skinner.h"

namespace skinbake {

enum class Shading { kLit, kNormals, kUnlit };
Shading parse_shading(const std::string& name);  // "lit" | "normals" | "unlit"; throws InputError

struct RenderSettings {
  int width = 1024, height = 1024;
  int msaa = 4;  // samples per pixel (1 = none)
  Shading shading = Shading::kLit;
  SkinningMethod skinning = SkinningMethod::kLinear;
  glm::vec4 background{0.18f, 0.18f, 0.18f, 1.0f};  // linear RGBA; alpha 0 = transparent
  // When set (one list per scene mesh, one linear colour per vertex), these colours replace the
  // materials: no texture, base colour factor 1 (the weight-visualisation pass).
  std::vector<std::vector<glm::vec4>> vertex_colors;
  // Per mesh, with vertex_colors: true where the colours' red channel is a weight in [0, 1] to be
  // interpolated across each triangle and mapped through Turbo per fragment. Interpolating the
  // colours instead shows hues that are on no point of the scale (Turbo is not monotonic in RGB).
  std::vector<bool> map_weight;
  // With map_weight: iso-lines every 1 / contours of the weight, 2-4 pixels wide (0: none).
  int contours = 0;
};

class Renderer {
 public:
  // Uploads every mesh of `scene` (skinned and rigid) and decodes its textures (a texture that
  // cannot be decoded is a warning in `diagnostics`; its materials use their factor alone).
  Renderer(const Scene& scene, const RenderSettings& settings, Diagnostics& diagnostics);

  // World-space bounds of every mesh at `pose` (from the GPU-skinned vertices).
  Bounds bounds(const Pose& pose);

  // Draws the scene at `pose` seen by `camera` and starts reading it back into a pixel buffer
  // object; at most kFramesInFlight frames may be queued before retrieve().
  void submit(const Pose& pose, const Camera& camera);
  // Waits for the oldest queued frame and returns it; depth holds eye-space distance (0 where
  // nothing was drawn).
  Image retrieve();
  int in_flight() const { return in_flight_; }
  static constexpr int kFramesInFlight = 2;

  // submit() then retrieve(): one frame, no overlap.
  Image render(const Pose& pose, const Camera& camera) {
    submit(pose, camera);
    return retrieve();
  }

  int samples() const { return samples_; }

 private:
  struct MeshDraw {
    size_t first_vertex = 0, vertices = 0, triangles = 0;
    gl::Buffer indices, uvs, colors;
    int texture = -1;  // index into textures_, -1 none
    glm::vec4 factor{1.0f};
    bool map_weight = false;  // RenderSettings::map_weight
  };
  const Scene& scene_;
  RenderSettings settings_;
  GpuSkinner skinner_;
  std::vector<MeshDraw> draws_;
  std::map<int, gl::Texture> textures_;  // by scene image index
  gl::Program program_;
  gl::VertexArray vao_;
  gl::Framebuffer msaa_fbo_, resolve_fbo_;
  gl::Renderbuffer msaa_color_, msaa_distance_, msaa_depth_, resolve_color_, resolve_distance_,
      resolve_depth_;
  int samples_ = 1;
  struct Readback {
    gl::Buffer color, distance;  // pixel buffer objects
    gl::Fence done;
  };
  std::array<Readback, kFramesInFlight> readbacks_;
  int next_readback_ = 0, in_flight_ = 0;
  std::vector<glm::vec3> scratch_positions_, scratch_normals_;
};

}  // namespace skinbake
