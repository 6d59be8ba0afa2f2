#include "render/camera.h"

#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include <fmt/format.h>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"

namespace skinbake {

glm::dmat4 Camera::view() const {
  return glm::lookAt(position, target, up);
}

glm::dmat4 Camera::projection(double aspect) const {
  return glm::perspective(glm::radians(fov_y), aspect, near, far);
}

bool is_named_view(const std::string& name) {
  for (const char* view : {"auto", "three-quarter", "front", "back", "left", "right", "top"})
    if (name == view) return true;
  return false;
}

Camera frame_bounds(const Bounds& bounds, const std::string& view, double fov_y, double aspect) {
  glm::dvec3 direction;  // from the target towards the camera
  glm::dvec3 up(0, 1, 0);
  if (view == "auto" || view == "three-quarter")
    direction = glm::normalize(glm::dvec3(0.7, 0.35, 1.0));
  else if (view == "front")
    direction = {0, 0, 1};
  else if (view == "back")
    direction = {0, 0, -1};
  else if (view == "left")
    direction = {-1, 0, 0};
  else if (view == "right")
    direction = {1, 0, 0};
  else if (view == "top")
    direction = {0, 1, 0}, up = {0, 0, -1};
  else
    throw InputError(fmt::format(
        "--camera must be auto, front, back, left, right, top or three-quarter, not '{}'", view));
  Camera camera;
  camera.fov_y = fov_y;
  const glm::dvec3 center = bounds.empty() ? glm::dvec3(0) : bounds.center();
  const double radius = bounds.empty() ? 1.0 : std::max(bounds.radius(), 1e-4);
  // The sphere fits the narrower of the vertical and horizontal fields of view, with a margin.
  const double half_y = glm::radians(fov_y) / 2, half_x = std::atan(std::tan(half_y) * aspect);
  const double distance = radius * 1.1 / std::sin(std::min(half_x, half_y));
  camera.target = center;
  camera.position = center + direction * distance;
  camera.up = up;
  camera.near = std::max(distance - radius * 1.5, distance * 1e-3);
  camera.far = distance + radius * 1.5;
  return camera;
}

namespace {

// Comma-separated numbers after `prefix` in `spec`; throws InputError naming `what`.
std::vector<double> numbers(const std::string& spec, size_t from, const std::string& what) {
  std::vector<double> out;
  size_t at = from;
  while (at <= spec.size()) {
    const size_t comma = std::min(spec.find(',', at), spec.size());
    const std::string item = spec.substr(at, comma - at);
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(value))
      throw InputError(fmt::format("{} '{}': '{}' is not a number", what, spec, item));
    out.push_back(value);
    at = comma + 1;
  }
  return out;
}

}  // namespace

std::optional<Orbit> parse_orbit(const std::string& spec) {
  const std::string prefix = "orbit:";
  if (spec.rfind(prefix, 0) != 0) return std::nullopt;
  const std::vector<double> v = numbers(spec, prefix.size(), "--camera");
  if (v.size() > 2 || (v.size() == 2 && std::abs(v[1]) >= 90))
    throw InputError(fmt::format(
        "--camera '{}' must be orbit:DEG_PER_S[,ELEVATION] with |ELEVATION| < 90", spec));
  Orbit orbit;
  orbit.degrees_per_second = v[0];
  if (v.size() == 2) orbit.elevation = v[1];
  return orbit;
}

Camera look_at_camera(const Bounds& bounds, const glm::dvec3& position, const glm::dvec3& target,
                      const glm::dvec3& up, double fov_y) {
  Camera camera;
  camera.position = position;
  camera.target = target;
  camera.up = glm::normalize(up);
  camera.fov_y = fov_y;
  const double reach = glm::length(bounds.center() - position) + bounds.radius() * 1.5;
  camera.near = std::max(reach * 1e-4, 1e-3);
  camera.far = reach;
  return camera;
}

Camera orbit_camera(const Bounds& bounds, const Orbit& orbit, double time, double fov_y,
                    double aspect) {
  Camera camera = frame_bounds(bounds, "front", fov_y, aspect);
  const double distance = glm::length(camera.position - camera.target);
  const double azimuth = glm::radians(orbit.degrees_per_second * time);
  const double elevation = glm::radians(orbit.elevation);
  camera.position = camera.target + distance * glm::dvec3(std::cos(elevation) * std::sin(azimuth),
                                                          std::sin(elevation),
                                                          std::cos(elevation) * std::cos(azimuth));
  return camera;
}

std::optional<Jitter> parse_jitter(const std::string& spec) {
  if (spec.empty()) return std::nullopt;
  const std::vector<double> v = numbers(spec, 0, "--camera-jitter");
  if (v.size() > 3 || v[0] < 0 || v[0] != std::floor(v[0]) || (v.size() > 1 && v[1] < 0) ||
      (v.size() > 2 && v[2] < 0))
    throw InputError(fmt::format(
        "--camera-jitter '{}' must be SEED[,POS_SIGMA,ANGLE_SIGMA] (a whole seed, sigmas >= 0)",
        spec));
  Jitter jitter;
  jitter.seed = static_cast<std::uint64_t>(v[0]);
  if (v.size() > 1) jitter.position_sigma = v[1];
  if (v.size() > 2) jitter.angle_sigma = v[2];
  return jitter;
}

Camera jitter_camera(const Camera& camera, const Jitter& jitter, int frame) {
  // One generator per frame, seeded from (seed, frame): frames do not depend on each other, so
  // a shard or a resumed run jitters each frame as the whole run does.
  std::seed_seq seed{static_cast<std::uint32_t>(jitter.seed),
                     static_cast<std::uint32_t>(jitter.seed >> 32),
                     static_cast<std::uint32_t>(frame)};
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Camera out = camera;
  const double distance = glm::length(camera.position - camera.target);
  const glm::dvec3 offset(normal(random), normal(random), normal(random));
  out.position += offset * (jitter.position_sigma * distance);
  // Turn the view direction by small angles about the camera's right and up axes.
  const glm::dvec3 forward = glm::normalize(camera.target - camera.position);
  const glm::dvec3 right = glm::normalize(glm::cross(forward, camera.up));
  const glm::dvec3 up = glm::cross(right, forward);
  const double yaw = glm::radians(jitter.angle_sigma) * normal(random);
  const double pitch = glm::radians(jitter.angle_sigma) * normal(random);
  out.target = out.position + (forward + right * std::tan(yaw) + up * std::tan(pitch)) * distance;
  return out;
}

}  // namespace skinbake
