// The render camera: a perspective look-at camera that frames a bounding box from a named view.
#pragma once

#include <cstdint>
#include <optional>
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

// A camera at `position` looking at `target` with `up` (world space), its near and far planes
// set so that `bounds` lies between them seen from there.
Camera look_at_camera(const Bounds& bounds, const glm::dvec3& position, const glm::dvec3& target,
                      const glm::dvec3& up, double fov_y);

// Whether `name` is one of the views frame_bounds() knows.
bool is_named_view(const std::string& name);

// A turntable: `--camera orbit:DEG_PER_S[,ELEVATION]` (degrees per second of clip time; elevation
// in degrees above the horizon, default 15). Starts at the front (+Z) and turns counter-clockwise
// seen from above for a positive rate.
struct Orbit {
  double degrees_per_second = 0, elevation = 15.0;
};
// The orbit `spec` describes, or nullopt when it does not start with "orbit:"; throws
// InputError when it does but is malformed.
std::optional<Orbit> parse_orbit(const std::string& spec);
// The orbit's camera at `time` seconds: around the bounds' centre at frame_bounds()'s distance,
// so the auto framing holds at every angle.
Camera orbit_camera(const Bounds& bounds, const Orbit& orbit, double time, double fov_y,
                    double aspect);

// Deterministic per-frame camera jitter for datasets: `--camera-jitter SEED[,POS,ANGLE]`, POS the
// standard deviation of the position offset as a fraction of the camera's distance (default
// 0.02), ANGLE that of the view direction's turn in degrees (default 1). Same seed and frame, same
// camera.
struct Jitter {
  std::uint64_t seed = 0;
  double position_sigma = 0.02, angle_sigma = 1.0;
};
std::optional<Jitter> parse_jitter(const std::string& spec);  // "" -> nullopt; throws InputError
Camera jitter_camera(const Camera& camera, const Jitter& jitter, int frame);

}  // namespace skinbake
