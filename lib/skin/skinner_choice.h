// Which skinner runs (`--skinner auto|gpu|cpu|reference`) and why. auto takes the GPU only where a
// hardware GL driver runs it: a software rasterizer (llvmpipe, softpipe, swrast) is slower than
// the fast CPU skinner (skin/fast_skinner.h), and a machine with no GPU device node cannot have a
// hardware driver, so auto does not even open GL there.
#pragma once

#include <string>

namespace skinbake {

enum class SkinnerKind {
  kAuto,       // GPU on a hardware driver, else the fast CPU skinner
  kGpu,        // offscreen GL (exit 3 without a context)
  kCpu,        // the fast CPU skinner
  kReference,  // the double-precision CPU reference (cpu_skinner.h)
};

// "auto" | "gpu" | "cpu" | "reference"; throws InputError otherwise.
SkinnerKind parse_skinner(const std::string& name);
const char* skinner_name(SkinnerKind kind);

// Whether GL_RENDERER names a software rasterizer (Mesa llvmpipe, softpipe, swrast; SwiftShader).
bool is_software_renderer(const std::string& renderer);

// Whether any device node a hardware GL driver opens exists (/dev/dri/renderD*, /dev/nvidia*).
bool gpu_device_node_present();

}  // namespace skinbake
