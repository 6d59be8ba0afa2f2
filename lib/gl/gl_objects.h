// RAII owners for the GL objects skinbake creates, and GL error checking. Every object is
// deleted with its owner; moving transfers ownership. A GL context must be current.
#pragma once

#include <functional>
#include <initializer_list>
#include <string>
#include <utility>

#include <glad/gl.h>

namespace skinbake::gl {

// An owned GL name with its delete function (glDeleteBuffers, glDeleteProgram, ...).
template <void (*Delete)(GLuint)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  GLuint id() const { return id_; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void delete_buffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_texture(GLuint id);
void delete_shader(GLuint id);
void delete_program(GLuint id);
void delete_framebuffer(GLuint id);
void delete_renderbuffer(GLuint id);

using Buffer = Handle<delete_buffer>;
using VertexArray = Handle<delete_vertex_array>;
using Texture = Handle<delete_texture>;
using Shader = Handle<delete_shader>;
using Program = Handle<delete_program>;
using Framebuffer = Handle<delete_framebuffer>;
using Renderbuffer = Handle<delete_renderbuffer>;

Buffer make_buffer();
VertexArray make_vertex_array();
Texture make_texture();

// A fence (GLsync), deleted with its owner.
class Fence {
 public:
  Fence() = default;
  ~Fence() { reset(); }
  Fence(Fence&& other) noexcept : sync_(std::exchange(other.sync_, nullptr)) {}
  Fence& operator=(Fence&& other) noexcept {
    if (this != &other) {
      reset();
      sync_ = std::exchange(other.sync_, nullptr);
    }
    return *this;
  }
  Fence(const Fence&) = delete;
  Fence& operator=(const Fence&) = delete;
  // Inserts a fence after the commands issued so far.
  void insert();
  // Blocks until the GPU has passed the fence (no-op when none is set).
  void wait();
  void reset();

 private:
  GLsync sync_ = nullptr;
};

// Compiles `source` as a shader of `type`; throws GlError with the compiler log and `name`.
Shader compile_shader(GLenum type, const std::string& source, const std::string& name);

// Links `shaders` into a program; `before_link` may bind attribute locations or transform
// feedback varyings. Throws GlContextError with the linker log and `name`.
Program link_program(std::initializer_list<const Shader*> shaders,
                     const std::function<void(GLuint)>& before_link, const std::string& name);

// Throws GlContextError if glGetError reports an error; `what` names the operation. Checked in
// debug builds through SKINBAKE_GL_CHECK (release builds skip the round trip).
void check_error(const char* what);

}  // namespace skinbake::gl

#ifdef NDEBUG
#define SKINBAKE_GL_CHECK(what) ((void)0)
#else
#define SKINBAKE_GL_CHECK(what) ::skinbake::gl::check_error(what)
#endif
