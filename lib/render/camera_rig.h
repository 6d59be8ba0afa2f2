// Several named cameras for one render (`render --cameras FILE.json`, README "Cameras"): each
// frame is skinned once and drawn from every camera into OUTDIR/<name>/.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace skinbake {

struct CameraSpec {
  std::string name;  // the output folder's name
  // What --camera takes (a named view, orbit:..., a node of the asset); empty: the look-at below.
  std::string view;
  glm::dvec3 position{0.0}, target{0.0}, up{0.0, 1.0, 0.0};  // world space, metres
  double fov = 0.0;  // vertical, degrees; 0: --fov (or the asset camera's)
};

// Reads {"cameras": [{"name": ..., "view": ...} | {"name": ..., "position": [x, y, z], "target":
// [x, y, z], "up": [x, y, z], "fov": degrees}, ...]}. Throws InputError naming the file and the
// entry: not JSON, no cameras, more than kMaxCameras, a name that is not a plain folder name or
// repeats, a look-at with no direction or an up along it, a field of view outside 1-179.
std::vector<CameraSpec> read_camera_rig(const std::filesystem::path& path);
inline constexpr int kMaxCameras = 64;

}  // namespace skinbake
