#include "render/renderer.h"

#include <algorithm>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include "core/error.h"
#include "gl/gl_context.h"
#include "gl/shader_source.h"
#include "image/image_io.h"
#include "render/texture_mipmaps.h"

namespace skinbake {

Shading parse_shading(const std::string& name) {
  if (name == "lit") return Shading::kLit;
  if (name == "normals") return Shading::kNormals;
  if (name == "unlit") return Shading::kUnlit;
  throw InputError(fmt::format("--shading must be lit, normals or unlit, not '{}'", name));
}

namespace {

enum Attribute : GLuint { kPosition = 0, kNormal, kUv, kColor, kJointIds, kJointWeights };

// The pass targets' formats (normal + depth, ids, uv), on colour attachments 2-4 of their
// framebuffer after the colour (0) and the eye distance (1).
constexpr GLenum kPassFormats[] = {GL_RGBA32F, GL_RG16UI, GL_RG32F};

// `source` with `#define name` after its #version line.
std::string with_define(const std::string& source, const std::string& name) {
  const size_t line_end = source.find('\n');
  return source.substr(0, line_end + 1) + "#define " + name + "\n" + source.substr(line_end + 1);
}

// Which pass targets the passes write: normal + depth, ids (joint, mesh), uv. Only those are
// made, drawn to and read back: llvmpipe pays for each target per sample, so a render
// with one pass pays for one target, not three.
std::array<bool, 3> pass_targets(const PassSet& passes) {
  return {passes.depth || passes.normal, passes.joint || passes.mesh, passes.uv};
}

// The draw's buffers: colour if asked for, the eye distance if asked for, then the pass targets
// in use. GL_NONE drops a fragment output, and must stand for every attachment left out (GL 3.3
// calls a draw buffer naming a missing attachment incomplete).
void set_draw_buffers(bool distance, const std::array<bool, 3>& targets = {}, bool color = true) {
  std::vector<GLenum> buffers = {color ? GLenum{GL_COLOR_ATTACHMENT0} : GLenum{GL_NONE},
                                 distance ? GLenum{GL_COLOR_ATTACHMENT1} : GLenum{GL_NONE}};
  if (targets[0] || targets[1] || targets[2])
    for (GLenum i = 0; i < 3; ++i)
      buffers.push_back(targets[i] ? GL_COLOR_ATTACHMENT2 + i : GL_NONE);
  glDrawBuffers(static_cast<GLsizei>(buffers.size()), buffers.data());
}

void check_framebuffer(const char* what) {
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw GlContextError(fmt::format("this GL cannot make the {} framebuffer", what));
}

gl::Renderbuffer make_renderbuffer(int samples, GLenum format, int width, int height) {
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  glBindRenderbuffer(GL_RENDERBUFFER, id);
  if (samples > 1)
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
  else
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
  return gl::Renderbuffer(id);
}

// `distance` may be 0: no eye-distance plane.
gl::Framebuffer make_framebuffer(GLuint color, GLuint distance, GLuint depth) {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  glBindFramebuffer(GL_FRAMEBUFFER, id);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  if (distance)
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, distance);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  set_draw_buffers(distance != 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw GlContextError("this GL cannot make the render framebuffer (RGBA16F + R32F + depth)");
  return gl::Framebuffer(id);
}

}  // namespace

Renderer::Renderer(const Scene& scene, const RenderSettings& settings, Diagnostics& diagnostics)
    : scene_(scene),
      settings_(settings),
      diagnostics_(diagnostics),
      skinner_(scene, all_meshes(scene), settings.skinning) {
  const bool passes = settings.passes.any();
  pass_targets_ = pass_targets(settings.passes);
  if (passes) {
    if (settings.passes.mesh && scene.meshes.size() >= 0xffff)
      throw InputError(fmt::format("{}: has {} meshes; the mesh pass numbers at most 65534",
                                   scene.source, scene.meshes.size()));
    if (settings.passes.joint && pass_joint_nodes(scene).size() >= kNoJoint)
      throw InputError(fmt::format("{}: has {} joints; the joint pass numbers at most 65534",
                                   scene.source, pass_joint_nodes(scene).size()));
  }
  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(settings.msaa, 1, std::max(1, static_cast<int>(max_samples)));
  views_ = std::max(1, settings.views);

  // Without MSAA one draw writes the colour, the eye distance and the passes. With it the
  // distance and the passes get a single-sampled draw of their own of the same skinned vertices
  // (centre_draw_): multisampled float targets cost llvmpipe per sample, and a resolve after,
  // for values that must not be averaged anyway. Its program computes them with the same code as
  // a render without MSAA, so neither depends on --msaa (tested byte for byte), and stops there
  // (SKINBAKE_CENTRE_DRAW): nothing reads its colour, and llvmpipe shades and samples the texture
  // for an output no target takes (a tenth of the CPU time of a 512x512 render with every pass).
  centre_draw_ = samples_ > 1 && (settings.distance || passes);
  // The normal + depth target holds the distance as its fourth channel: no target of its own.
  distance_target_ = settings.distance && !pass_targets_[0];
  auto make_program = [&](bool with_passes, bool centre) {
    // The joint pass alone needs the geometry stage (render.geom): the others leave it out.
    const bool joint = with_passes && settings.passes.joint;
    auto source = [&](const char* name) {
      std::string text = shader_source(name);
      if (joint) text = with_define(text, "SKINBAKE_JOINT_PASS");
      if (centre) text = with_define(text, "SKINBAKE_CENTRE_DRAW");
      return with_passes ? with_define(text, "SKINBAKE_PASSES") : text;
    };
    const gl::Shader vertex =
        gl::compile_shader(GL_VERTEX_SHADER, source("render.vert"), "render.vert");
    const gl::Shader fragment =
        gl::compile_shader(GL_FRAGMENT_SHADER, source("render.frag"), "render.frag");
    auto bind_attributes = [](GLuint program) {
      glBindAttribLocation(program, kPosition, "a_world_position");
      glBindAttribLocation(program, kNormal, "a_world_normal");
      glBindAttribLocation(program, kUv, "a_uv");
      glBindAttribLocation(program, kColor, "a_color");
      glBindAttribLocation(program, kJointIds, "a_joint_ids");
      glBindAttribLocation(program, kJointWeights, "a_joint_weights");
    };
    if (!joint) return gl::link_program({&vertex, &fragment}, bind_attributes, "render");
    const gl::Shader geometry =
        gl::compile_shader(GL_GEOMETRY_SHADER, source("render.geom"), "render.geom");
    return gl::link_program({&vertex, &geometry, &fragment}, bind_attributes, "render");
  };
  program_ = make_program(passes && !centre_draw_, false);
  if (centre_draw_) centre_program_ = make_program(passes, true);
  vao_ = gl::make_vertex_array();
  const std::vector<std::vector<VertexJoints>> vertex_joints =
      settings.passes.joint ? pass_vertex_joints(scene) : std::vector<std::vector<VertexJoints>>{};

  const std::vector<size_t> firsts = skinner_.first_vertices();
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    MeshDraw draw;
    draw.first_vertex = firsts[m];
    draw.vertices = mesh.positions.size();
    draw.triangles = mesh.indices.size() / 3;
    draw.factor = mesh.material.base_color_factor;
    auto upload = [](GLenum target, const void* data, size_t bytes) {
      gl::Buffer buffer = gl::make_buffer();
      glBindBuffer(target, buffer.id());
      glBufferData(target, static_cast<GLsizeiptr>(bytes), data, GL_STATIC_DRAW);
      return buffer;
    };
    glBindVertexArray(vao_.id());  // element buffer bindings live in a VAO
    draw.indices = upload(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.data(), mesh.indices.size() * 4);
    if (!mesh.uv0.empty()) draw.uvs = upload(GL_ARRAY_BUFFER, mesh.uv0.data(), mesh.uv0.size() * 8);
    const bool override_colors = !settings.vertex_colors.empty();
    if (override_colors) {
      const std::vector<glm::vec4>& colors = settings.vertex_colors.at(m);
      if (colors.size() != mesh.positions.size())
        throw std::logic_error("vertex colour override of the wrong size");
      draw.colors = upload(GL_ARRAY_BUFFER, colors.data(), colors.size() * 16);
      draw.factor = glm::vec4(1.0f);
      draw.map_weight = m < settings.map_weight.size() && settings.map_weight[m];
    } else if (!mesh.colors.empty()) {
      draw.colors = upload(GL_ARRAY_BUFFER, mesh.colors.data(), mesh.colors.size() * 16);
    }
    // Decoded at the first submit() (load_textures): the set-up here need not wait for the
    // image codec.
    const int image = override_colors ? -1 : mesh.material.base_color_texture;
    if (image >= 0 && image < static_cast<int>(scene.images.size()) && !mesh.uv0.empty() &&
        !scene.images[image].encoded.empty())
      draw.texture = image;
    if (settings.passes.joint && mesh.skinned()) {
      const std::vector<VertexJoints>& joints = vertex_joints[m];
      std::vector<std::uint32_t> ids;
      std::vector<glm::vec4> weights;
      for (const VertexJoints& v : joints) {
        ids.insert(ids.end(), v.ids.begin(), v.ids.end());
        weights.push_back(v.weights);
      }
      draw.joint_ids = upload(GL_ARRAY_BUFFER, ids.data(), ids.size() * 4);
      draw.joint_weights = upload(GL_ARRAY_BUFFER, weights.data(), weights.size() * 16);
    } else if (settings.passes.joint && !vertex_joints[m].empty()) {
      draw.rigid_joint = vertex_joints[m][0].ids[0];
    }
    draws_.push_back(std::move(draw));
  }
  glBindVertexArray(0);

  const int w = settings.width, h = settings.height;
  // The eye distance and the passes: on the resolve framebuffer with the colour, or on the
  // centre framebuffer (centre_draw_).
  resolve_color_ = make_renderbuffer(1, GL_RGBA16F, w, h);
  if (distance_target_) resolve_distance_ = make_renderbuffer(1, GL_R32F, w, h);
  resolve_depth_ = make_renderbuffer(1, GL_DEPTH_COMPONENT24, w, h);
  resolve_fbo_ = make_framebuffer(resolve_color_.id(), centre_draw_ ? 0 : resolve_distance_.id(),
                                  resolve_depth_.id());
  const std::array<bool, 3>& targets = pass_targets_;
  auto attach_planes = [&] {  // on attachments 2-4, after the colour (0) and the distance (1)
    gl::Renderbuffer* const planes[] = {&pass_normal_depth_, &pass_ids_, &pass_uv_};
    for (size_t i = 0; i < 3; ++i) {
      if (!targets[i]) continue;
      *planes[i] = make_renderbuffer(1, kPassFormats[i], w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT2 + static_cast<GLenum>(i),
                                GL_RENDERBUFFER, planes[i]->id());
    }
  };
  if (passes && !centre_draw_) {
    attach_planes();
    set_draw_buffers(distance_target_, targets);
    check_framebuffer("render pass (RGBA32F + RG16UI + RG32F)");
  }
  if (samples_ > 1) {
    msaa_color_ = make_renderbuffer(samples_, GL_RGBA16F, w, h);
    msaa_depth_ = make_renderbuffer(samples_, GL_DEPTH_COMPONENT24, w, h);
    msaa_fbo_ = make_framebuffer(msaa_color_.id(), 0, msaa_depth_.id());
  }
  if (centre_draw_) {  // the distance, the planes and a depth buffer; no colour
    GLuint id = 0;
    glGenFramebuffers(1, &id);
    centre_fbo_ = gl::Framebuffer(id);
    glBindFramebuffer(GL_FRAMEBUFFER, id);
    if (distance_target_)
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER,
                                resolve_distance_.id());
    attach_planes();
    centre_depth_ = make_renderbuffer(1, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              centre_depth_.id());
    set_draw_buffers(distance_target_, targets, /*color=*/false);
    check_framebuffer("eye distance and render pass (R32F + RGBA32F + RG16UI + RG32F)");
  }
  // What a background pixel reads back as (the clear colour through RGBA16F), for the pixels
  // outside a frame's drawn rectangle, which are not read back (retrieve_views()).
  glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_.id());
  glClearBufferfv(GL_COLOR, 0, glm::value_ptr(clear_color()));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, 1, 1, GL_RGBA, GL_FLOAT, background_read_.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  readbacks_.resize(static_cast<size_t>(kFramesInFlight) * views_);
  auto pixel_buffer = [&](gl::Buffer& buffer, int bytes_per_pixel) {
    buffer = gl::make_buffer();
    glBindBuffer(GL_PIXEL_PACK_BUFFER, buffer.id());
    glBufferData(GL_PIXEL_PACK_BUFFER, static_cast<GLsizeiptr>(w) * h * bytes_per_pixel, nullptr,
                 GL_STREAM_READ);
  };
  for (Readback& slot : readbacks_) {
    pixel_buffer(slot.color, 16);
    if (distance_target_) pixel_buffer(slot.distance, 4);
    if (targets[0]) pixel_buffer(slot.normal_depth, 16);
    if (targets[1]) pixel_buffer(slot.ids, 4);
    if (targets[2]) pixel_buffer(slot.uv, 8);
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  SKINBAKE_GL_CHECK("setting up the renderer");
}

void Renderer::load_textures() {
  if (textures_loaded_) return;
  textures_loaded_ = true;
  std::set<int> failed;  // scene image indices, each warned about once
  for (MeshDraw& draw : draws_) {
    const int image = draw.texture;
    if (image < 0) continue;
    if (!textures_.count(image) && !failed.count(image)) {
      try {
        const DecodedImage decoded =
            decode_texture(scene_.images[image], fmt::format("{}: image {}", scene_.source, image));
        gl::Texture texture = gl::make_texture();
        glBindTexture(GL_TEXTURE_2D, texture.id());
        upload_srgb_texture(decoded.rgba.data(), decoded.width, decoded.height);
        textures_.emplace(image, std::move(texture));
      } catch (const InputError& e) {
        diagnostics_.warn(std::string(e.what()) + "; the base colour factor is used alone");
        failed.insert(image);
      }
    }
    if (!textures_.count(image)) draw.texture = -1;
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  SKINBAKE_GL_CHECK("uploading the textures");
}

Bounds Renderer::bounds(const Pose& pose) {
  skinner_.submit(pose);
  ++skinning_passes_;
  skinner_.retrieve(scratch_positions_, scratch_normals_);
  Bounds bounds;
  for (const glm::vec3& p : scratch_positions_) bounds.add(glm::dvec3(p));
  return bounds;
}

void Renderer::submit(const Pose& pose, const std::vector<Camera>& cameras,
                      const std::vector<PixelRect>& drawn) {
  load_textures();
  if (in_flight_ == kFramesInFlight)
    throw std::logic_error("Renderer::submit with every readback in flight");
  if (cameras.empty() || static_cast<int>(cameras.size()) > views_)
    throw std::logic_error("Renderer::submit with more cameras than RenderSettings::views");
  if (!drawn.empty() && drawn.size() != cameras.size())
    throw std::logic_error("Renderer::submit with drawn rectangles not one per camera");
  skinner_.submit(pose);
  ++skinning_passes_;
  const GpuSkinner::Output skinned = skinner_.oldest_output();
  for (size_t c = 0; c < cameras.size(); ++c)
    draw_view(cameras[c], skinned.positions, skinned.normals,
              next_readback_ * views_ + static_cast<int>(c), drawn.empty() ? nullptr : &drawn[c]);
  skinner_.discard();
  cameras_in_slot_[next_readback_] = static_cast<int>(cameras.size());
  done_[next_readback_].insert();
  glFlush();
  SKINBAKE_GL_CHECK("rendering a frame");
  next_readback_ = (next_readback_ + 1) % kFramesInFlight;
  ++in_flight_;
}

void Renderer::confine(const std::vector<PixelRect>& areas) {
  if (in_flight_ != 0) throw std::logic_error("Renderer::confine with frames in flight");
  areas_ = areas;
  if (samples_ == 1) return;  // the draw goes to the full-size resolve targets
  int w = 1, h = 1;
  for (const PixelRect& area : areas) w = std::max(w, area.width), h = std::max(h, area.height);
  if (static_cast<int>(areas.size()) < views_) w = settings_.width, h = settings_.height;
  msaa_color_ = make_renderbuffer(samples_, GL_RGBA16F, w, h);
  msaa_depth_ = make_renderbuffer(samples_, GL_DEPTH_COMPONENT24, w, h);
  msaa_fbo_ = make_framebuffer(msaa_color_.id(), 0, msaa_depth_.id());
  SKINBAKE_GL_CHECK("confining the multisampled targets");
}

void Renderer::draw_meshes(const gl::Program& program, bool passes, const glm::mat4& view,
                           const glm::mat4& view_projection, GLuint positions, GLuint normals) {
  const GLuint id = program.id();
  glUseProgram(id);
  glUniformMatrix4fv(glGetUniformLocation(id, "u_view_projection"), 1, GL_FALSE,
                     glm::value_ptr(view_projection));
  glUniformMatrix4fv(glGetUniformLocation(id, "u_view"), 1, GL_FALSE, glm::value_ptr(view));
  glUniform1i(glGetUniformLocation(id, "u_shading"), static_cast<int>(settings_.shading));
  glUniform1i(glGetUniformLocation(id, "u_base_color_texture"), 0);
  const GLint factor_location = glGetUniformLocation(id, "u_base_color_factor");
  const GLint has_texture_location = glGetUniformLocation(id, "u_has_texture");
  const GLint map_weight_location = glGetUniformLocation(id, "u_map_weight");
  const GLint mesh_id_location = glGetUniformLocation(id, "u_mesh_id");
  glUniform1i(glGetUniformLocation(id, "u_contours"), settings_.contours);
  const bool joint = passes && settings_.passes.joint;
  glBindVertexArray(vao_.id());
  for (size_t m = 0; m < draws_.size(); ++m) {
    const MeshDraw& draw = draws_[m];
    if (draw.triangles == 0) continue;
    const auto offset = reinterpret_cast<const void*>(draw.first_vertex * 12);
    glBindBuffer(GL_ARRAY_BUFFER, positions);
    glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, 0, offset);
    glEnableVertexAttribArray(kPosition);
    glBindBuffer(GL_ARRAY_BUFFER, normals);
    glVertexAttribPointer(kNormal, 3, GL_FLOAT, GL_FALSE, 0, offset);
    glEnableVertexAttribArray(kNormal);
    if (draw.uvs.id()) {
      glBindBuffer(GL_ARRAY_BUFFER, draw.uvs.id());
      glVertexAttribPointer(kUv, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(kUv);
    } else {
      glDisableVertexAttribArray(kUv);
      glVertexAttrib2f(kUv, 0.0f, 0.0f);
    }
    if (draw.colors.id()) {
      glBindBuffer(GL_ARRAY_BUFFER, draw.colors.id());
      glVertexAttribPointer(kColor, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(kColor);
    } else {
      glDisableVertexAttribArray(kColor);
      glVertexAttrib4f(kColor, 1.0f, 1.0f, 1.0f, 1.0f);
    }
    if (joint) {
      if (draw.joint_ids.id()) {
        glBindBuffer(GL_ARRAY_BUFFER, draw.joint_ids.id());
        glVertexAttribIPointer(kJointIds, 4, GL_UNSIGNED_INT, 0, nullptr);
        glEnableVertexAttribArray(kJointIds);
        glBindBuffer(GL_ARRAY_BUFFER, draw.joint_weights.id());
        glVertexAttribPointer(kJointWeights, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(kJointWeights);
      } else {  // rigid: one joint (or none) for the whole mesh
        glDisableVertexAttribArray(kJointIds);
        glVertexAttribI4ui(kJointIds, draw.rigid_joint, 0, 0, 0);
        glDisableVertexAttribArray(kJointWeights);
        glVertexAttrib4f(kJointWeights, 1.0f, 0.0f, 0.0f, 0.0f);
      }
    }
    if (passes) glUniform1ui(mesh_id_location, static_cast<GLuint>(m + 1));
    glUniform4fv(factor_location, 1, glm::value_ptr(draw.factor));
    glUniform1i(has_texture_location, draw.texture >= 0);
    glUniform1i(map_weight_location, draw.map_weight);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, draw.texture >= 0 ? textures_.at(draw.texture).id() : 0);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, draw.indices.id());
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(draw.triangles * 3), GL_UNSIGNED_INT,
                   nullptr);
  }
  glBindVertexArray(0);
}

void Renderer::draw_view(const Camera& camera, GLuint positions, GLuint normals, int slot_index,
                         const PixelRect* drawn) {
  const bool passes = settings_.passes.any();
  const bool passes_with_colour = passes && !centre_draw_;
  const int w = settings_.width, h = settings_.height;
  const double aspect = static_cast<double>(w) / h;
  const glm::mat4 view = glm::mat4(camera.view());
  const glm::mat4 view_projection = glm::mat4(camera.projection(aspect) * camera.view());
  const std::array<bool, 3>& targets = pass_targets_;
  const float zeros[4] = {0, 0, 0, 0};
  auto clear_pass_targets = [&] {  // draw buffers 2-4, as set_draw_buffers numbers them
    const GLuint no_ids[4] = {0, 0, 0, 0};
    if (targets[0]) glClearBufferfv(GL_COLOR, 2, zeros);
    if (targets[1]) glClearBufferuiv(GL_COLOR, 3, no_ids);
    if (targets[2]) glClearBufferfv(GL_COLOR, 4, zeros);
  };

  const PixelRect whole{0, 0, w, h};
  const std::size_t view_index = static_cast<std::size_t>(slot_index % views_);
  const PixelRect area = view_index < areas_.size() ? areas_[view_index] : whole;
  const PixelRect r = intersection(drawn ? *drawn : whole, area);
  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 1 ? msaa_fbo_.id() : resolve_fbo_.id());
  // Multisampled, the area's corner is the targets' origin: the same projection, shifted by
  // whole pixels (confine()).
  if (samples_ > 1)
    glViewport(-area.x, -area.y, w, h);
  else
    glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // back faces are drawn, lit with the flipped normal
  if (samples_ > 1) glEnable(GL_MULTISAMPLE);
  const glm::vec4 bg = clear_color();
  glClearBufferfv(GL_COLOR, 0, glm::value_ptr(bg));
  if (distance_target_ && !centre_draw_) glClearBufferfv(GL_COLOR, 1, zeros);
  if (passes_with_colour) clear_pass_targets();
  glClear(GL_DEPTH_BUFFER_BIT);
  draw_meshes(program_, passes_with_colour, view, view_projection, positions, normals);

  if (samples_ > 1) {  // resolve the colour
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_.id());
    // llvmpipe resolves with a full-screen shader pass: 17 ms of a 1024x1024 frame at MSAA 4,
    // most of it over background. Outside `drawn` nothing is resolved, nor read back.
    if (!r.empty())
      glBlitFramebuffer(r.x - area.x, r.y - area.y, r.x - area.x + r.width, r.y - area.y + r.height,
                        r.x, r.y, r.x + r.width, r.y + r.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  if (centre_draw_) {  // the distance and the passes at pixel centres, as without MSAA
    glBindFramebuffer(GL_FRAMEBUFFER, centre_fbo_.id());
    glViewport(0, 0, w, h);
    if (distance_target_) glClearBufferfv(GL_COLOR, 1, zeros);
    clear_pass_targets();
    glClear(GL_DEPTH_BUFFER_BIT);
    draw_meshes(centre_program_, passes, view, view_projection, positions, normals);
  }

  // Start the readback into this slot's pixel buffers; retrieve() waits for it, so the next
  // frame can be drawn meanwhile.
  // Only the drawn rectangle is read, at its place in the full-frame buffers; retrieve_views()
  // fills the rest with what a background pixel holds.
  Readback& slot = readbacks_[slot_index];
  slot.read = r;
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, w);
  auto read = [&](GLuint fbo, GLenum attachment, GLuint buffer, GLenum format, GLenum type,
                  std::size_t pixel_bytes) {
    if (r.empty()) return;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
    glReadBuffer(attachment);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, buffer);
    const std::size_t offset = (static_cast<std::size_t>(r.y) * w + r.x) * pixel_bytes;
    glReadPixels(r.x, r.y, r.width, r.height, format, type,
                 reinterpret_cast<void*>(static_cast<std::uintptr_t>(offset)));
  };
  read(resolve_fbo_.id(), GL_COLOR_ATTACHMENT0, slot.color.id(), GL_RGBA, GL_FLOAT, 16);
  const GLuint centre = centre_draw_ ? centre_fbo_.id() : resolve_fbo_.id();
  if (distance_target_) read(centre, GL_COLOR_ATTACHMENT1, slot.distance.id(), GL_RED, GL_FLOAT, 4);
  if (passes) {
    if (targets[0])
      read(centre, GL_COLOR_ATTACHMENT2, slot.normal_depth.id(), GL_RGBA, GL_FLOAT, 16);
    if (targets[1])
      read(centre, GL_COLOR_ATTACHMENT3, slot.ids.id(), GL_RG_INTEGER, GL_UNSIGNED_SHORT, 4);
    if (targets[2]) read(centre, GL_COLOR_ATTACHMENT4, slot.uv.id(), GL_RG, GL_FLOAT, 8);
  }
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
}

namespace {

// Maps a pixel buffer of `channels` values of T per pixel and copies, for each pixel in image
// order (GL's rows run bottom to top), the channels [first, first + count) into `out`: those of
// the pixels in `read`, which is all the buffer holds of this frame, and `fill` (count values,
// or zeros when null) for the others.
template <typename T>
void copy_channels(GLuint buffer, int w, int h, int channels, int first, int count,
                   const PixelRect& read, const T* fill, std::vector<T>& out) {
  const size_t pixels = static_cast<size_t>(w) * h;
  glBindBuffer(GL_PIXEL_PACK_BUFFER, buffer);
  const auto* data = static_cast<const T*>(
      glMapBufferRange(GL_PIXEL_PACK_BUFFER, 0,
                       static_cast<GLsizeiptr>(pixels * channels * sizeof(T)), GL_MAP_READ_BIT));
  if (!data) throw GlContextError("cannot map the pixel buffer for readback");
  // Appended rather than sized and then overwritten: a frame's planes are fresh vectors, and
  // zero-filling one first wrote each of its bytes twice (memset was 1.2 % of a 1024² render's
  // CPU samples, on the thread that draws).
  out.clear();
  out.reserve(pixels * count);
  std::vector<T> background_row(static_cast<size_t>(w) * count, T{});
  if (fill)
    for (int x = 0; x < w; ++x) std::copy_n(fill, count, background_row.begin() + x * count);
  auto append_background = [&](int n) {
    out.insert(out.end(), background_row.begin(), background_row.begin() + n * count);
  };
  for (int y = 0; y < h; ++y) {
    const int gl_row = h - 1 - y;
    if (gl_row < read.y || gl_row >= read.y + read.height || read.empty()) {
      append_background(w);
      continue;
    }
    append_background(read.x);
    const T* from = data + (static_cast<size_t>(gl_row) * w + read.x) * channels + first;
    if (count == channels) {  // every channel: the row's pixels at once
      out.insert(out.end(), from, from + static_cast<size_t>(read.width) * channels);
    } else {
      for (int x = 0; x < read.width; ++x, from += channels)
        for (int c = 0; c < count; ++c) out.push_back(from[c]);
    }
    append_background(w - read.x - read.width);
  }
  glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
}

}  // namespace

std::vector<Image> Renderer::retrieve_views(std::vector<PassPlanes>* passes) {
  if (in_flight_ == 0) throw std::logic_error("Renderer::retrieve with nothing in flight");
  const int frame_slot = (next_readback_ + kFramesInFlight - in_flight_) % kFramesInFlight;
  done_[frame_slot].wait();
  const int w = settings_.width, h = settings_.height;
  std::vector<Image> images;
  if (passes) passes->clear();
  for (int c = 0; c < cameras_in_slot_[frame_slot]; ++c) {
    const Readback& slot = readbacks_[frame_slot * views_ + c];
    Image& image = images.emplace_back();
    image.width = w;
    image.height = h;
    const PixelRect& r = slot.read;
    copy_channels(slot.color.id(), w, h, 4, 0, 4, r, background_read_.data(), image.rgba);
    const float* none = nullptr;  // the distance and the passes are 0 on the background
    if (distance_target_)
      copy_channels(slot.distance.id(), w, h, 1, 0, 1, r, none, image.depth);
    else if (settings_.distance)  // the same value as the depth pass (render.frag)
      copy_channels(slot.normal_depth.id(), w, h, 4, 3, 1, r, none, image.depth);
    if (passes && settings_.passes.any()) {  // straight from the pixel buffers into the planes
      const PassSet& set = settings_.passes;
      PassPlanes& planes = passes->emplace_back();
      planes.width = w;
      planes.height = h;
      const std::uint16_t* no_id = nullptr;
      if (set.normal) copy_channels(slot.normal_depth.id(), w, h, 4, 0, 3, r, none, planes.normal);
      if (set.depth) copy_channels(slot.normal_depth.id(), w, h, 4, 3, 1, r, none, planes.depth);
      if (set.joint) copy_channels(slot.ids.id(), w, h, 2, 0, 1, r, no_id, planes.joint);
      if (set.mesh) copy_channels(slot.ids.id(), w, h, 2, 1, 1, r, no_id, planes.mesh);
      if (set.uv) copy_channels(slot.uv.id(), w, h, 2, 0, 2, r, none, planes.uv);
    }
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  SKINBAKE_GL_CHECK("reading a frame back");
  --in_flight_;
  return images;
}

Image Renderer::retrieve(PassPlanes* passes) {
  std::vector<PassPlanes> planes;
  std::vector<Image> images = retrieve_views(passes ? &planes : nullptr);
  if (passes && !planes.empty()) *passes = std::move(planes.front());
  return std::move(images.front());
}

}  // namespace skinbake
