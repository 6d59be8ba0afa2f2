// The render camera: a perspective look-at camera that frames a bounding box from a named view.
#pragma once

#include <string>

#include <glm/glm.hpp>

namespace skinbake {

struct Bounds {
  glm::dvec3 lo{1e300}, hi{-1e300};
  void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  bool empty() const { return lo.x > hi.x; }
  glm::dvec3 center() const { return (lo + hi) * 0.5; }
  double radius() const { return glm::length(hi - lo) * 0.5; }
};

struct Camera {
  glm::dvec3 position{0, 0, 5}, target{0}, up{0, 1, 0};
  double fov_y = 40.0;  // degrees
  double near = 0.01, far = 100.0;
  glm::dmat4 view() const;
  glm::dmat4 projection(double aspect) const;
};

// A camera looking at `bounds` from `view` ("auto" = "three-quarter", "front" (+Z), "back",
// "left" (-X), "right", "top" (+Y)), Y up, far enough that the bounding sphere fits the smaller
// field of view of an image of `aspect` (width / height). Throws InputError for an unknown view.
Camera frame_bounds(const Bounds& bounds, const std::string& view, double fov_y, double aspect);

// Whether `name` is one of the views frame_bounds() knows.
bool is_named_view(const std::string& name);

}  // namespace skinbake
