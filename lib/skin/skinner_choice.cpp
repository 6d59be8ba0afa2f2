#include "skin/skinner_choice.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

SkinnerKind parse_skinner(const std::string& name) {
  if (name == "auto") return SkinnerKind::kAuto;
  if (name == "gpu") return SkinnerKind::kGpu;
  if (name == "cpu") return SkinnerKind::kCpu;
  if (name == "reference") return SkinnerKind::kReference;
  throw InputError(fmt::format("--skinner must be auto, gpu, cpu or reference, not '{}'", name));
}

const char* skinner_name(SkinnerKind kind) {
  switch (kind) {
    case SkinnerKind::kAuto:
      return "auto";
    case SkinnerKind::kGpu:
      return "gpu";
    case SkinnerKind::kCpu:
      return "cpu";
    case SkinnerKind::kReference:
      return "reference";
  }
  return "?";
}

bool is_software_renderer(const std::string& renderer) {
  std::string lower = renderer;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* name : {"llvmpipe", "softpipe", "swrast", "swiftshader", "software rasterizer"})
    if (lower.find(name) != std::string::npos) return true;
  return false;
}

bool gpu_device_node_present() {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev/dri", ec))
    if (entry.path().filename().string().rfind("renderD", 0) == 0) return true;
  return std::filesystem::exists("/dev/nvidia0", ec) ||
         std::filesystem::exists("/dev/nvidiactl", ec);
}

}  // namespace skinbake
