#include "gl/gl_objects.h"

#include <fmt/format.h>

#include "gl/gl_context.h"

namespace skinbake::gl {

void delete_buffer(GLuint id) {
  glDeleteBuffers(1, &id);
}
void delete_vertex_array(GLuint id) {
  glDeleteVertexArrays(1, &id);
}
void delete_texture(GLuint id) {
  glDeleteTextures(1, &id);
}
void delete_shader(GLuint id) {
  glDeleteShader(id);
}
void delete_program(GLuint id) {
  glDeleteProgram(id);
}
void delete_framebuffer(GLuint id) {
  glDeleteFramebuffers(1, &id);
}
void delete_renderbuffer(GLuint id) {
  glDeleteRenderbuffers(1, &id);
}

Buffer make_buffer() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  return Buffer(id);
}

VertexArray make_vertex_array() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  return VertexArray(id);
}

Texture make_texture() {
  GLuint id = 0;
  glGenTextures(1, &id);
  return Texture(id);
}

void Fence::insert() {
  reset();
  sync_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
}

void Fence::wait() {
  if (!sync_) return;
  GLbitfield flags = GL_SYNC_FLUSH_COMMANDS_BIT;
  for (;;) {
    const GLenum status = glClientWaitSync(sync_, flags, 1'000'000'000);  // 1 s slices
    if (status == GL_ALREADY_SIGNALED || status == GL_CONDITION_SATISFIED) break;
    if (status == GL_WAIT_FAILED)
      throw GlContextError("waiting for the GPU failed (glClientWaitSync)");
    flags = 0;
  }
  reset();
}

void Fence::reset() {
  if (sync_) glDeleteSync(sync_);
  sync_ = nullptr;
}

Shader compile_shader(GLenum type, const std::string& source, const std::string& name) {
  Shader shader(glCreateShader(type));
  const char* text = source.c_str();
  glShaderSource(shader.id(), 1, &text, nullptr);
  glCompileShader(shader.id());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetShaderInfoLog(shader.id(), sizeof(log), nullptr, log);
    std::string first(log);
    first = first.substr(0, first.find('\n'));
    throw GlContextError(fmt::format("shader {} does not compile on this GL: {}", name, first));
  }
  return shader;
}

Program link_program(std::initializer_list<const Shader*> shaders,
                     const std::function<void(GLuint)>& before_link, const std::string& name) {
  Program program(glCreateProgram());
  for (const Shader* shader : shaders) glAttachShader(program.id(), shader->id());
  if (before_link) before_link(program.id());
  glLinkProgram(program.id());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    glGetProgramInfoLog(program.id(), sizeof(log), nullptr, log);
    std::string first(log);
    throw GlContextError(fmt::format("program {} does not link on this GL: {}", name,
                                     first.substr(0, first.find('\n'))));
  }
  return program;
}

void check_error(const char* what) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR)
    throw GlContextError(fmt::format("GL error 0x{:04x} in {}", error, what));
}

}  // namespace skinbake::gl
