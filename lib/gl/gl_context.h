// Offscreen OpenGL 3.3 core contexts without a window or display: EGL (a GPU through
// EGL_EXT_platform_device, or Mesa's surfaceless platform / software device) and OSMesa. Both
// libraries are opened at run time (dlopen), so one binary holds both backends, a system without
// libOSMesa still runs EGL, and only one GL implementation's symbols are ever in the process:
// every gl* call goes through the glad loader, fed by the chosen backend's GetProcAddress.
#pragma once

#include <memory>
#include <string>

#include "core/error.h"

namespace skinbake {

enum class GlBackend { kAuto, kEgl, kOsmesa };

// Parses "auto", "egl" or "osmesa" (throws InputError otherwise).
GlBackend parse_gl_backend(const std::string& name);

struct GlOptions {
  GlBackend backend = GlBackend::kAuto;
  int device = -1;  // EGL device index (as enumerated by EGL_EXT_device_enumeration); -1 = choose
};

// What was made current, for --verbose and output metadata.
struct GlContextInfo {
  std::string backend;  // "egl-device", "egl-surfaceless" or "osmesa"
  int device = -1;      // EGL device index, when backend is egl-device
  std::string renderer, version, vendor;
};

// No usable GL context (exit code 3); the message lists each attempt and why it failed.
class GlContextError : public Error {
 public:
  explicit GlContextError(const std::string& message) : Error(ExitCode::kNoGlContext, message) {}
};

// A current GL context on the calling thread, released when destroyed. One per process at a time.
class GlContext {
 public:
  virtual ~GlContext() = default;
  const GlContextInfo& info() const { return info_; }

 protected:
  GlContextInfo info_;
};

// Tries backends in order (auto: hardware EGL device, then EGL surfaceless/software, then
// OSMesa), makes the first that gives GL 3.3 core current, and loads the GL entry points.
// Library paths can be overridden with SKINBAKE_LIBEGL and SKINBAKE_LIBOSMESA.
std::unique_ptr<GlContext> create_gl_context(const GlOptions& options);

}  // namespace skinbake
