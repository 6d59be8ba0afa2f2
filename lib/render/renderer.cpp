#include "render/renderer.h"

#include <stdexcept>

#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>

#include "core/error.h"
#include "gl/gl_context.h"
#include "gl/shader_source.h"
#include "image/image_io.h"

namespace skinbake {

Shading parse_shading(const std::string& name) {
  if (name == "lit") return Shading::kLit;
  if (name == "normals") return Shading::kNormals;
  if (name == "unlit") return Shading::kUnlit;
  throw InputError(fmt::format("--shading must be lit, normals or unlit, not '{}'", name));
}

namespace {

enum Attribute : GLuint { kPosition = 0, kNormal, kUv, kColor };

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

gl::Framebuffer make_framebuffer(GLuint color, GLuint distance, GLuint depth) {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  glBindFramebuffer(GL_FRAMEBUFFER, id);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, distance);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, buffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw GlContextError("this GL cannot make the render framebuffer (RGBA16F + R32F + depth)");
  return gl::Framebuffer(id);
}

}  // namespace

Renderer::Renderer(const Scene& scene, const RenderSettings& settings, Diagnostics& diagnostics)
    : scene_(scene), settings_(settings), skinner_(scene, all_meshes(scene), settings.skinning) {
  const gl::Shader vertex =
      gl::compile_shader(GL_VERTEX_SHADER, shader_source("render.vert"), "render.vert");
  const gl::Shader fragment =
      gl::compile_shader(GL_FRAGMENT_SHADER, shader_source("render.frag"), "render.frag");
  program_ = gl::link_program(
      {&vertex, &fragment},
      [](GLuint program) {
        glBindAttribLocation(program, kPosition, "a_world_position");
        glBindAttribLocation(program, kNormal, "a_world_normal");
        glBindAttribLocation(program, kUv, "a_uv");
        glBindAttribLocation(program, kColor, "a_color");
      },
      "render");
  vao_ = gl::make_vertex_array();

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
    const int image = override_colors ? -1 : mesh.material.base_color_texture;
    if (image >= 0 && image < static_cast<int>(scene.images.size()) && !mesh.uv0.empty()) {
      if (!textures_.count(image) && !scene.images[image].encoded.empty()) {
        try {
          const DecodedImage decoded =
              decode_texture(scene.images[image], fmt::format("{}: image {}", scene.source, image));
          gl::Texture texture = gl::make_texture();
          glBindTexture(GL_TEXTURE_2D, texture.id());
          glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
          glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, decoded.width, decoded.height, 0, GL_RGBA,
                       GL_UNSIGNED_BYTE, decoded.rgba.data());
          glGenerateMipmap(GL_TEXTURE_2D);
          glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
          glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
          textures_.emplace(image, std::move(texture));
        } catch (const InputError& e) {
          diagnostics.warn(std::string(e.what()) + "; the base colour factor is used alone");
        }
      }
      if (textures_.count(image)) draw.texture = image;
    }
    draws_.push_back(std::move(draw));
  }
  glBindVertexArray(0);

  GLint max_samples = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(settings.msaa, 1, std::max(1, static_cast<int>(max_samples)));
  const int w = settings.width, h = settings.height;
  resolve_color_ = make_renderbuffer(1, GL_RGBA16F, w, h);
  resolve_distance_ = make_renderbuffer(1, GL_R32F, w, h);
  resolve_depth_ = make_renderbuffer(1, GL_DEPTH_COMPONENT24, w, h);
  resolve_fbo_ = make_framebuffer(resolve_color_.id(), resolve_distance_.id(), resolve_depth_.id());
  if (samples_ > 1) {
    msaa_color_ = make_renderbuffer(samples_, GL_RGBA16F, w, h);
    msaa_distance_ = make_renderbuffer(samples_, GL_R32F, w, h);
    msaa_depth_ = make_renderbuffer(samples_, GL_DEPTH_COMPONENT24, w, h);
    msaa_fbo_ = make_framebuffer(msaa_color_.id(), msaa_distance_.id(), msaa_depth_.id());
  }
  for (Readback& slot : readbacks_) {
    for (auto [buffer, channels] : {std::pair{&slot.color, 4}, std::pair{&slot.distance, 1}}) {
      *buffer = gl::make_buffer();
      glBindBuffer(GL_PIXEL_PACK_BUFFER, buffer->id());
      glBufferData(GL_PIXEL_PACK_BUFFER, static_cast<GLsizeiptr>(w) * h * channels * 4, nullptr,
                   GL_STREAM_READ);
    }
  }
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  SKINBAKE_GL_CHECK("setting up the renderer");
}

Bounds Renderer::bounds(const Pose& pose) {
  skinner_.submit(pose);
  skinner_.retrieve(scratch_positions_, scratch_normals_);
  Bounds bounds;
  for (const glm::vec3& p : scratch_positions_) bounds.add(glm::dvec3(p));
  return bounds;
}

void Renderer::submit(const Pose& pose, const Camera& camera) {
  if (in_flight_ == kFramesInFlight)
    throw std::logic_error("Renderer::submit with every readback in flight");
  skinner_.submit(pose);
  const GpuSkinner::Output skinned = skinner_.oldest_output();
  const int w = settings_.width, h = settings_.height;
  const double aspect = static_cast<double>(w) / h;
  const glm::mat4 view = glm::mat4(camera.view());
  const glm::mat4 view_projection = glm::mat4(camera.projection(aspect) * camera.view());

  glBindFramebuffer(GL_FRAMEBUFFER, samples_ > 1 ? msaa_fbo_.id() : resolve_fbo_.id());
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // back faces are drawn, lit with the flipped normal
  if (samples_ > 1) glEnable(GL_MULTISAMPLE);
  // Images carry associated alpha (image/image.h), which MSAA resolve gives anyway.
  const glm::vec4 bg(glm::vec3(settings_.background) * settings_.background.a,
                     settings_.background.a);
  glClearBufferfv(GL_COLOR, 0, glm::value_ptr(bg));
  const float no_distance[4] = {0, 0, 0, 0};
  glClearBufferfv(GL_COLOR, 1, no_distance);
  glClear(GL_DEPTH_BUFFER_BIT);

  glUseProgram(program_.id());
  glUniformMatrix4fv(glGetUniformLocation(program_.id(), "u_view_projection"), 1, GL_FALSE,
                     glm::value_ptr(view_projection));
  glUniformMatrix4fv(glGetUniformLocation(program_.id(), "u_view"), 1, GL_FALSE,
                     glm::value_ptr(view));
  glUniform1i(glGetUniformLocation(program_.id(), "u_shading"),
              static_cast<int>(settings_.shading));
  glUniform1i(glGetUniformLocation(program_.id(), "u_base_color_texture"), 0);
  const GLint factor_location = glGetUniformLocation(program_.id(), "u_base_color_factor");
  const GLint has_texture_location = glGetUniformLocation(program_.id(), "u_has_texture");
  const GLint map_weight_location = glGetUniformLocation(program_.id(), "u_map_weight");
  glUniform1i(glGetUniformLocation(program_.id(), "u_contours"), settings_.contours);
  glBindVertexArray(vao_.id());
  for (const MeshDraw& draw : draws_) {
    if (draw.triangles == 0) continue;
    const auto offset = reinterpret_cast<const void*>(draw.first_vertex * 12);
    glBindBuffer(GL_ARRAY_BUFFER, skinned.positions);
    glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, 0, offset);
    glEnableVertexAttribArray(kPosition);
    glBindBuffer(GL_ARRAY_BUFFER, skinned.normals);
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
  skinner_.discard();

  if (samples_ > 1) {  // resolve both colour attachments
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_.id());
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_.id());
    for (GLenum attachment : {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1}) {
      glReadBuffer(attachment);
      const GLenum none = GL_NONE;
      const GLenum draw_buffers[] = {attachment == GL_COLOR_ATTACHMENT0 ? attachment : none,
                                     attachment == GL_COLOR_ATTACHMENT1 ? attachment : none};
      glDrawBuffers(2, draw_buffers);
      glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    const GLenum both[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, both);
  }

  // Start the readback into this slot's pixel buffers; retrieve() waits for it, so the next
  // frame can be drawn meanwhile.
  Readback& slot = readbacks_[next_readback_];
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_.id());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, slot.color.id());
  glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, nullptr);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, slot.distance.id());
  glReadPixels(0, 0, w, h, GL_RED, GL_FLOAT, nullptr);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  slot.done.insert();
  glFlush();
  SKINBAKE_GL_CHECK("rendering a frame");
  next_readback_ = (next_readback_ + 1) % kFramesInFlight;
  ++in_flight_;
}

Image Renderer::retrieve() {
  if (in_flight_ == 0) throw std::logic_error("Renderer::retrieve with nothing in flight");
  Readback& slot = readbacks_[(next_readback_ + kFramesInFlight - in_flight_) % kFramesInFlight];
  slot.done.wait();
  const int w = settings_.width, h = settings_.height;
  const size_t pixels = static_cast<size_t>(w) * h;
  Image image;
  image.width = w;
  image.height = h;
  image.rgba.resize(pixels * 4);
  image.depth.resize(pixels);
  // GL rows run bottom to top; images top to bottom.
  auto copy_rows = [&](GLuint buffer, size_t channels, float* out) {
    glBindBuffer(GL_PIXEL_PACK_BUFFER, buffer);
    const auto* data = static_cast<const float*>(glMapBufferRange(
        GL_PIXEL_PACK_BUFFER, 0, static_cast<GLsizeiptr>(pixels * channels * 4), GL_MAP_READ_BIT));
    if (!data) throw GlContextError("cannot map the pixel buffer for readback");
    for (int y = 0; y < h; ++y)
      std::copy_n(data + static_cast<size_t>(h - 1 - y) * w * channels,
                  static_cast<size_t>(w) * channels, out + static_cast<size_t>(y) * w * channels);
    glUnmapBuffer(GL_PIXEL_PACK_BUFFER);
  };
  copy_rows(slot.color.id(), 4, image.rgba.data());
  copy_rows(slot.distance.id(), 1, image.depth.data());
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  SKINBAKE_GL_CHECK("reading a frame back");
  --in_flight_;
  return image;
}

}  // namespace skinbake
