#include "render/camera_rig.h"

#include <regex>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_file.h"

namespace skinbake {

namespace {

glm::dvec3 read_vec3(const nlohmann::json& entry, const char* key, const std::string& where) {
  const nlohmann::json& v = entry.at(key);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw InputError(fmt::format("{}: \"{}\" is not [x, y, z]", where, key));
  const glm::dvec3 p(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    throw InputError(fmt::format("{}: \"{}\" is not finite", where, key));
  return p;
}

}  // namespace

std::vector<CameraSpec> read_camera_rig(const std::filesystem::path& path) {
  const nlohmann::json rig = read_json_file(path);
  if (!rig.is_object() || !rig.contains("cameras") || !rig["cameras"].is_array() ||
      rig["cameras"].empty())
    throw InputError(fmt::format("{}: has no \"cameras\" list", path.string()));
  if (rig["cameras"].size() > static_cast<size_t>(kMaxCameras))
    throw InputError(fmt::format("{}: lists {} cameras, more than {}", path.string(),
                                 rig["cameras"].size(), kMaxCameras));
  static const std::regex plain_name("[A-Za-z0-9][A-Za-z0-9_.-]{0,63}");
  std::vector<CameraSpec> cameras;
  std::set<std::string> names;
  for (size_t i = 0; i < rig["cameras"].size(); ++i) {
    const nlohmann::json& entry = rig["cameras"][i];
    const std::string where = fmt::format("{}: cameras[{}]", path.string(), i);
    if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string())
      throw InputError(where + ": has no \"name\"");
    CameraSpec camera;
    camera.name = entry["name"].get<std::string>();
    if (!std::regex_match(camera.name, plain_name) || camera.name == "annotations")
      throw InputError(
          fmt::format("{}: name '{}' is not a folder name (letters, digits, '_', '-', '.'; not "
                      "'annotations')",
                      where, camera.name));
    if (!names.insert(camera.name).second)
      throw InputError(fmt::format("{}: name '{}' is used twice", where, camera.name));
    if (entry.contains("fov")) {
      if (!entry["fov"].is_number() || !(entry["fov"].get<double>() > 1.0) ||
          !(entry["fov"].get<double>() < 179.0))
        throw InputError(where + ": \"fov\" is outside 1..179 degrees");
      camera.fov = entry["fov"].get<double>();
    }
    if (entry.contains("view")) {
      if (!entry["view"].is_string() || entry["view"].get<std::string>().empty())
        throw InputError(where + ": \"view\" is not a --camera value");
      if (entry.contains("position") || entry.contains("target"))
        throw InputError(where + ": has both \"view\" and a position/target");
      camera.view = entry["view"].get<std::string>();
    } else {
      if (!entry.contains("position") || !entry.contains("target"))
        throw InputError(where + ": needs \"view\", or \"position\" and \"target\"");
      camera.position = read_vec3(entry, "position", where);
      camera.target = read_vec3(entry, "target", where);
      if (entry.contains("up")) camera.up = read_vec3(entry, "up", where);
      const glm::dvec3 forward = camera.target - camera.position;
      if (glm::length(forward) < 1e-9)
        throw InputError(where + ": \"position\" and \"target\" are the same point");
      if (glm::length(camera.up) < 1e-9 ||
          glm::length(glm::cross(glm::normalize(forward), glm::normalize(camera.up))) < 1e-6)
        throw InputError(where + ": \"up\" is zero or along the view direction");
    }
    cameras.push_back(camera);
  }
  return cameras;
}

}  // namespace skinbake
