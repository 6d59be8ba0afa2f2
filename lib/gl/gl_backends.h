// The backend constructors behind create_gl_context(); each throws std::runtime_error with the
// reason it could not give a context.
#pragma once

#include <memory>

#include "gl/gl_context.h"

namespace skinbake::gl_detail {

// An EGL context on device `device` (-1: the first hardware device; software devices are skipped).
std::unique_ptr<GlContext> create_egl_device_context(int device);
// An EGL context on Mesa's surfaceless platform (a render node if any, else llvmpipe).
std::unique_ptr<GlContext> create_egl_surfaceless_context();
std::unique_ptr<GlContext> create_osmesa_context();

// Loads the GL entry points through `get_proc` and checks for 3.3 core; fills info's GL strings.
void load_gl(void* (*get_proc)(const char*), GlContextInfo& info);

}  // namespace skinbake::gl_detail
