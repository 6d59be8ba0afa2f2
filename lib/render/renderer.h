// Offscreen rendering of a posed scene: skin on the GPU (GpuSkinner's transform feedback), draw
// the skinned vertices straight from its buffers into a multisampled framebuffer, resolve, and
// read back a linear float image, and with RenderSettings::passes the render passes of the same
// skinned vertices (render/passes.h). One skinning serves every camera of a frame. Needs a
// current GL context that outlives the renderer.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "core/diagnostics.h"
#include "gl/gl_objects.h"
#include "image/image.h"
#include "render/camera.h"
#include "render/passes.h"
#include "render/screen_rect.h"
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
  // Render passes (multiple render targets), exact at pixel centres and never averaged: drawn
  // with the colour without MSAA, and by a single-sampled draw of their own with it.
  PassSet passes;
  int views = 1;  // the most cameras one submit() draws
  // Whether images carry Image::depth, the eye distance (EXR --depth and annotations read it),
  // at pixel centres like the passes, never averaged across samples. Without it the draw has one
  // target less to store and read back.
  bool distance = true;
};

class Renderer {
 public:
  // Uploads every mesh of `scene` (skinned and rigid). Its textures are decoded at the first
  // submit(), which needs the image codec (a texture that cannot be decoded is a warning in
  // `diagnostics`, which must outlive the renderer; its materials use their factor alone).
  Renderer(const Scene& scene, const RenderSettings& settings, Diagnostics& diagnostics);

  // World-space bounds of every mesh at `pose` (from the GPU-skinned vertices).
  Bounds bounds(const Pose& pose);

  // Skins the scene once at `pose`, draws it seen by each of `cameras` (at most
  // RenderSettings::views) and starts reading the images back into pixel buffer objects; at most
  // kFramesInFlight frames may be queued before retrieve(). `drawn`, when given, holds per camera
  // the rectangle outside which its image is background (screen_rect.h): the colour is resolved
  // (MSAA) and every target read back there only, and retrieve fills the rest with what a
  // background pixel reads back as, which gives the same bytes for less work.
  void submit(const Pose& pose, const std::vector<Camera>& cameras,
              const std::vector<PixelRect>& drawn = {});
  void submit(const Pose& pose, const Camera& camera) { submit(pose, std::vector{camera}); }
  // Confines every later submit() to `areas`, one per camera (GL window coordinates, inside the
  // image; cameras past its end keep the whole image): each camera's `drawn` rectangles must lie
  // in its area, outside which its images are background. With MSAA the multisampled targets
  // shrink to the largest area and each camera draws at its own area's place in them, so that
  // llvmpipe clears and bins that much of the image per frame instead of all of it. Nothing may
  // be in flight.
  void confine(const std::vector<PixelRect>& areas);
  // Waits for the oldest queued frame and returns its images, one per camera; depth holds
  // eye-space distance (0 where nothing was drawn), or is empty without RenderSettings::distance.
  // With passes, `passes` gets one PassPlanes per camera.
  std::vector<Image> retrieve_views(std::vector<PassPlanes>* passes = nullptr);
  Image retrieve(PassPlanes* passes = nullptr);  // a frame submitted with one camera
  int in_flight() const { return in_flight_; }
  static constexpr int kFramesInFlight = 2;

  // submit() then retrieve(): one frame, no overlap.
  Image render(const Pose& pose, const Camera& camera, PassPlanes* passes = nullptr) {
    submit(pose, camera);
    return retrieve(passes);
  }

  int samples() const { return samples_; }
  // How many times the scene was skinned on the GPU (bounds() and submit() each count one).
  int skinning_passes() const { return skinning_passes_; }

 private:
  struct MeshDraw {
    size_t first_vertex = 0, vertices = 0, triangles = 0;
    gl::Buffer indices, uvs, colors;
    int texture = -1;  // scene image index (textures_' key), -1 none
    glm::vec4 factor{1.0f};
    bool map_weight = false;              // RenderSettings::map_weight
    gl::Buffer joint_ids, joint_weights;  // passes: VertexJoints, skinned meshes only
    std::uint32_t rigid_joint = 0;        // passes: the id of a rigid mesh's node
  };
  void draw_view(const Camera& camera, GLuint positions, GLuint normals, int slot,
                 const PixelRect* drawn);
  // Every mesh with `program` into the bound framebuffer; `passes`: the program writes the
  // pass targets too (SKINBAKE_PASSES).
  void draw_meshes(const gl::Program& program, bool passes, const glm::mat4& view,
                   const glm::mat4& view_projection, GLuint positions, GLuint normals);
  // Decodes and uploads the textures, once.
  void load_textures();
  const Scene& scene_;
  RenderSettings settings_;
  Diagnostics& diagnostics_;
  GpuSkinner skinner_;
  std::vector<MeshDraw> draws_;
  std::map<int, gl::Texture> textures_;  // by scene image index
  bool textures_loaded_ = false;
  // program_ draws the colour (and without MSAA the distance and the passes); centre_program_
  // the distance and the passes alone (centre_draw_).
  gl::Program program_, centre_program_;
  gl::VertexArray vao_;
  gl::Framebuffer msaa_fbo_, resolve_fbo_;
  gl::Renderbuffer msaa_color_, msaa_depth_, resolve_color_, resolve_distance_, resolve_depth_;
  // Passes: which of the three targets exist (normal + depth, ids, uv): those the passes need.
  // They and the eye distance are single-sampled: on resolve_fbo_ without MSAA, and with it on
  // centre_fbo_ (with its own depth buffer), drawn after the colour (centre_draw_).
  std::array<bool, 3> pass_targets_{};
  bool centre_draw_ = false;
  bool distance_target_ = false;  // the eye distance has a target of its own (attachment 1)
  gl::Framebuffer centre_fbo_;
  gl::Renderbuffer pass_normal_depth_, pass_ids_, pass_uv_, centre_depth_;
  int samples_ = 1, views_ = 1;
  struct Readback {
    gl::Buffer color, distance;        // pixel buffer objects
    gl::Buffer normal_depth, ids, uv;  // passes
    PixelRect read;                    // the pixels read into them; the others are background
  };
  // The background colour as cleared (associated alpha, image/image.h), and as a background
  // pixel of the colour target reads back.
  glm::vec4 clear_color() const {
    return {glm::vec3(settings_.background) * settings_.background.a, settings_.background.a};
  }
  std::array<float, 4> background_read_{};
  // kFramesInFlight frames of `views_` cameras each: readbacks_[frame slot * views_ + camera].
  std::vector<Readback> readbacks_;
  std::array<gl::Fence, kFramesInFlight> done_;
  std::array<int, kFramesInFlight> cameras_in_slot_{};
  int next_readback_ = 0, in_flight_ = 0, skinning_passes_ = 0;
  std::vector<glm::vec3> scratch_positions_, scratch_normals_;
  std::vector<PixelRect> areas_;  // confine()
};

}  // namespace skinbake
