// OSMesa contexts, for Mesa builds that still ship libOSMesa (Debian 12 does; Mesa 25.1 removed
// it). osmesa.h is not included: it pulls in <GL/gl.h>, whose gl* declarations would collide
// with glad's; the few constants and entry points used are declared here, values from osmesa.h.
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/dynamic_library.h"
#include "gl/gl_backends.h"

namespace skinbake::gl_detail {
namespace {

using OSMesaContextHandle = struct osmesa_context*;
using CreateContextAttribs = OSMesaContextHandle (*)(const int* attribs, OSMesaContextHandle share);
using DestroyContext = void (*)(OSMesaContextHandle);
using MakeCurrent = unsigned char (*)(OSMesaContextHandle, void* buffer, unsigned type, int width,
                                      int height);
using GetProcAddress = void* (*)(const char* name);

constexpr int kOsmesaFormat = 0x22, kOsmesaRgba = 0x1908, kOsmesaDepthBits = 0x30,
              kOsmesaProfile = 0x33, kOsmesaCoreProfile = 0x34, kOsmesaMajor = 0x36,
              kOsmesaMinor = 0x37;
constexpr unsigned kGlUnsignedByte = 0x1401;

GetProcAddress g_get_proc = nullptr;
void* osmesa_get_proc(const char* name) {
  return g_get_proc(name);
}

class OsmesaContext : public GlContext {
 public:
  OsmesaContext() : library_("libOSMesa.so.8", "SKINBAKE_LIBOSMESA") {
    auto create = library_.symbol<CreateContextAttribs>("OSMesaCreateContextAttribs");
    destroy_ = library_.symbol<DestroyContext>("OSMesaDestroyContext");
    auto make_current = library_.symbol<MakeCurrent>("OSMesaMakeCurrent");
    g_get_proc = library_.symbol<GetProcAddress>("OSMesaGetProcAddress");
    const int attribs[] = {kOsmesaFormat,
                           kOsmesaRgba,
                           kOsmesaDepthBits,
                           0,
                           kOsmesaProfile,
                           kOsmesaCoreProfile,
                           kOsmesaMajor,
                           3,
                           kOsmesaMinor,
                           3,
                           0};
    context_ = create(attribs, nullptr);
    if (!context_) throw std::runtime_error("OSMesa gives no OpenGL 3.3 core context");
    // OSMesa needs a colour buffer to make current; rendering goes to FBOs, so 1x1 will do.
    if (!make_current(context_, buffer_.data(), kGlUnsignedByte, 1, 1))
      throw std::runtime_error("OSMesaMakeCurrent failed");
    info_.backend = "osmesa";
    load_gl(osmesa_get_proc, info_);
  }
  ~OsmesaContext() override {
    if (context_) destroy_(context_);
  }

 private:
  DynamicLibrary library_;
  DestroyContext destroy_ = nullptr;
  OSMesaContextHandle context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(4);
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() {
  return std::make_unique<OsmesaContext>();
}

}  // namespace skinbake::gl_detail
