#include "render/camera.h"

#include <cmath>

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

}  // namespace skinbake
