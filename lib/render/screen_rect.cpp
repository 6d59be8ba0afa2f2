#include "render/screen_rect.h"

#include <algorithm>
#include <cmath>

namespace skinbake {

PixelRect screen_rect(const std::vector<glm::vec3>& positions, const Camera& camera, int width,
                      int height, int margin) {
  const PixelRect whole{0, 0, width, height};
  if (positions.empty()) return {};
  const glm::dmat4 to_clip = camera.projection(static_cast<double>(width) / height) * camera.view();
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (const glm::vec3& p : positions) {
    const glm::dvec4 clip = to_clip * glm::dvec4(glm::dvec3(p), 1.0);
    // A segment between points in front of the eye projects to the segment between their
    // projections, whatever the near plane clips of it; one that reaches behind does not.
    if (!(clip.w > 1e-12)) return whole;
    const double x = (clip.x / clip.w * 0.5 + 0.5) * width;
    const double y = (clip.y / clip.w * 0.5 + 0.5) * height;
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  }
  // Far outside the image the doubles would not fit an int: clip first.
  const double x0 = std::clamp(std::floor(lo_x) - margin, 0.0, double(width));
  const double y0 = std::clamp(std::floor(lo_y) - margin, 0.0, double(height));
  const double x1 = std::clamp(std::ceil(hi_x) + margin, 0.0, double(width));
  const double y1 = std::clamp(std::ceil(hi_y) + margin, 0.0, double(height));
  if (x1 <= x0 || y1 <= y0) return {};
  return {static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(x1 - x0),
          static_cast<int>(y1 - y0)};
}

PixelRect intersection(const PixelRect& a, const PixelRect& b) {
  const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const int x1 = std::min(a.x + a.width, b.x + b.width);
  const int y1 = std::min(a.y + a.height, b.y + b.height);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

PixelRect bounding(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  return {x0, y0, std::max(a.x + a.width, b.x + b.width) - x0,
          std::max(a.y + a.height, b.y + b.height) - y0};
}

}  // namespace skinbake
