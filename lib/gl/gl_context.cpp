#include "gl/gl_context.h"

#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <glad/gl.h>

#include "gl/gl_backends.h"

namespace skinbake {

GlBackend parse_gl_backend(const std::string& name) {
  if (name == "auto") return GlBackend::kAuto;
  if (name == "egl") return GlBackend::kEgl;
  if (name == "osmesa") return GlBackend::kOsmesa;
  throw InputError(fmt::format("--gl must be auto, egl or osmesa, not '{}'", name));
}

namespace gl_detail {

namespace {
void* g_get_proc_user = nullptr;
GLADapiproc load_with(void* userptr, const char* name) {
  return reinterpret_cast<GLADapiproc>(reinterpret_cast<void* (*)(const char*)>(userptr)(name));
}
}  // namespace

void load_gl(void* (*get_proc)(const char*), GlContextInfo& info) {
  g_get_proc_user = reinterpret_cast<void*>(get_proc);
  const int version = gladLoadGLUserPtr(load_with, g_get_proc_user);
  if (version == 0) throw std::runtime_error("the GL entry points could not be loaded");
  if (GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version) < 33)
    throw std::runtime_error(fmt::format("GL {}.{} is below the 3.3 core that skinbake needs",
                                         GLAD_VERSION_MAJOR(version), GLAD_VERSION_MINOR(version)));
  auto text = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  info.renderer = text(GL_RENDERER);
  info.version = text(GL_VERSION);
  info.vendor = text(GL_VENDOR);
}

}  // namespace gl_detail

std::unique_ptr<GlContext> create_gl_context(const GlOptions& options) {
  struct Attempt {
    const char* name;
    std::unique_ptr<GlContext> (*create)(int);
  };
  const Attempt device{"EGL device", [](int d) { return gl_detail::create_egl_device_context(d); }};
  const Attempt surfaceless{"EGL surfaceless",
                            [](int) { return gl_detail::create_egl_surfaceless_context(); }};
  const Attempt osmesa{"OSMesa", [](int) { return gl_detail::create_osmesa_context(); }};
  std::vector<Attempt> order;
  switch (options.backend) {
    case GlBackend::kAuto:
      order = options.device >= 0 ? std::vector<Attempt>{device}
                                  : std::vector<Attempt>{device, surfaceless, osmesa};
      break;
    case GlBackend::kEgl:
      order = options.device >= 0 ? std::vector<Attempt>{device}
                                  : std::vector<Attempt>{device, surfaceless};
      break;
    case GlBackend::kOsmesa:
      order = {osmesa};
      break;
  }
  std::string failures;
  for (const Attempt& attempt : order) {
    try {
      return attempt.create(options.device);
    } catch (const std::exception& e) {
      failures += fmt::format("{}{}: {}", failures.empty() ? "" : "; ", attempt.name, e.what());
    }
  }
  throw GlContextError("no usable OpenGL 3.3 core context (" + failures + ")");
}

}  // namespace skinbake
