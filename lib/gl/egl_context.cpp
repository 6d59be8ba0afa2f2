// EGL contexts: a device from EGL_EXT_device_enumeration on EGL_EXT_platform_device (a GPU on a
// render node, e.g. NVIDIA headless), or Mesa's EGL_MESA_platform_surfaceless. Both make the
// context current without a surface (EGL_KHR_surfaceless_context): rendering goes to FBOs.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <fmt/format.h>

#include "core/dynamic_library.h"
#include "gl/gl_backends.h"

namespace skinbake::gl_detail {
namespace {

struct Egl {
  DynamicLibrary library{"libEGL.so.1", "SKINBAKE_LIBEGL"};
  PFNEGLGETPROCADDRESSPROC GetProcAddress =
      library.symbol<PFNEGLGETPROCADDRESSPROC>("eglGetProcAddress");
  PFNEGLQUERYSTRINGPROC QueryString = library.symbol<PFNEGLQUERYSTRINGPROC>("eglQueryString");
  PFNEGLINITIALIZEPROC Initialize = library.symbol<PFNEGLINITIALIZEPROC>("eglInitialize");
  PFNEGLTERMINATEPROC Terminate = library.symbol<PFNEGLTERMINATEPROC>("eglTerminate");
  PFNEGLBINDAPIPROC BindAPI = library.symbol<PFNEGLBINDAPIPROC>("eglBindAPI");
  PFNEGLCHOOSECONFIGPROC ChooseConfig = library.symbol<PFNEGLCHOOSECONFIGPROC>("eglChooseConfig");
  PFNEGLCREATECONTEXTPROC CreateContext =
      library.symbol<PFNEGLCREATECONTEXTPROC>("eglCreateContext");
  PFNEGLDESTROYCONTEXTPROC DestroyContext =
      library.symbol<PFNEGLDESTROYCONTEXTPROC>("eglDestroyContext");
  PFNEGLMAKECURRENTPROC MakeCurrent = library.symbol<PFNEGLMAKECURRENTPROC>("eglMakeCurrent");
  PFNEGLGETERRORPROC GetError = library.symbol<PFNEGLGETERRORPROC>("eglGetError");

  template <typename F>
  F extension(const char* name) const {
    auto p = reinterpret_cast<F>(GetProcAddress(name));
    if (!p) throw std::runtime_error(fmt::format("EGL has no {}", name));
    return p;
  }
  std::string error() const { return fmt::format("EGL error 0x{:04x}", GetError()); }
  bool client_extension(const char* name) const {
    const char* list = QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    return list && std::string(" ").append(list).append(" ").find(std::string(" ") + name + " ") !=
                       std::string::npos;
  }
};

// glad's loader callback: a free function that reaches the EGL of the current context.
const Egl* g_current_egl = nullptr;
void* egl_get_proc(const char* name) {
  return reinterpret_cast<void*>(g_current_egl->GetProcAddress(name));
}

class EglContext : public GlContext {
 public:
  EglContext(std::unique_ptr<Egl> egl, EGLDisplay display, const std::string& backend, int device)
      : egl_(std::move(egl)), display_(display) {
    info_.backend = backend;
    info_.device = device;
    EGLint major = 0, minor = 0;
    if (!egl_->Initialize(display_, &major, &minor))
      throw std::runtime_error("eglInitialize failed (" + egl_->error() + ")");
    initialized_ = true;
    if (!egl_->BindAPI(EGL_OPENGL_API)) throw std::runtime_error("this EGL has no desktop OpenGL");
    // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which surfaceless displays never offer: ask for
    // none.
    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!egl_->ChooseConfig(display_, config_attribs, &config, 1, &count) || count == 0)
      throw std::runtime_error("no EGL config for desktop OpenGL");
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                      3,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    context_ = egl_->CreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT)
      throw std::runtime_error("no OpenGL 3.3 core context (" + egl_->error() + ")");
    if (!egl_->MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw std::runtime_error("cannot make the context current without a surface (" +
                               egl_->error() + ")");
    g_current_egl = egl_.get();
    load_gl(egl_get_proc, info_);
  }
  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      egl_->MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      egl_->DestroyContext(display_, context_);
    }
    if (initialized_) egl_->Terminate(display_);
    if (g_current_egl == egl_.get()) g_current_egl = nullptr;
  }

 private:
  std::unique_ptr<Egl> egl_;
  EGLDisplay display_;
  EGLContext context_ = EGL_NO_CONTEXT;
  bool initialized_ = false;
};

}  // namespace

std::unique_ptr<GlContext> create_egl_device_context(int device) {
  auto egl = std::make_unique<Egl>();
  if (!egl->client_extension("EGL_EXT_device_enumeration") &&
      !egl->client_extension("EGL_EXT_device_base"))
    throw std::runtime_error("EGL cannot enumerate devices (no EGL_EXT_device_enumeration)");
  auto query_devices = egl->extension<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
  auto query_device_string =
      egl->extension<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
  auto get_platform_display =
      egl->extension<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count) || count == 0)
    throw std::runtime_error("EGL lists no devices");
  std::vector<EGLDeviceEXT> devices(count);
  query_devices(count, devices.data(), &count);
  auto is_software = [&](EGLDeviceEXT d) {
    const char* ext = query_device_string(d, EGL_EXTENSIONS);
    return ext && std::string(ext).find("EGL_MESA_device_software") != std::string::npos;
  };
  int chosen = device;
  if (chosen >= count)
    throw std::runtime_error(
        fmt::format("--device {} does not exist (EGL lists {})", device, count));
  if (chosen < 0) {
    for (int i = 0; i < count && chosen < 0; ++i)
      if (!is_software(devices[i])) chosen = i;
    if (chosen < 0)
      throw std::runtime_error(fmt::format("EGL lists {} device(s), all software", count));
  }
  const EGLDisplay display =
      get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[chosen], nullptr);
  if (display == EGL_NO_DISPLAY)
    throw std::runtime_error(fmt::format("no display on EGL device {}", chosen));
  return std::make_unique<EglContext>(std::move(egl), display, "egl-device", chosen);
}

std::unique_ptr<GlContext> create_egl_surfaceless_context() {
  auto egl = std::make_unique<Egl>();
  if (!egl->client_extension("EGL_MESA_platform_surfaceless"))
    throw std::runtime_error("EGL has no EGL_MESA_platform_surfaceless");
  auto get_platform_display =
      egl->extension<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  const EGLDisplay display =
      get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) throw std::runtime_error("no surfaceless EGL display");
  return std::make_unique<EglContext>(std::move(egl), display, "egl-surfaceless", -1);
}

}  // namespace skinbake::gl_detail
