// The part of an image a draw can touch: the pixel rectangle around the projections of the
// skinned vertices, outside which a frame is background. The renderer resolves its multisampled
// colour and reads its targets back there only (renderer.h), since llvmpipe's resolve is a
// full-screen shader pass and its readback converts every pixel.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "render/camera.h"

namespace skinbake {

// In GL window coordinates (origin bottom left), whole pixels.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
  bool operator==(const PixelRect&) const = default;
};

// The rectangle of a width x height image that holds every pixel a triangle between world-space
// `positions` can cover seen by `camera` (its projection at width / height), widened by `margin`
// pixels for the samples at a pixel's edge and for the GPU's skinning, which rounds differently
// from the caller's; clipped to the image. The whole image when a point is at or behind the
// eye's plane (its projection is unbounded); empty when `positions` is.
PixelRect screen_rect(const std::vector<glm::vec3>& positions, const Camera& camera, int width,
                      int height, int margin = 2);

// The pixels in both; empty when they do not overlap.
PixelRect intersection(const PixelRect& a, const PixelRect& b);
// The smallest rectangle holding both; an empty one adds nothing.
PixelRect bounding(const PixelRect& a, const PixelRect& b);

}  // namespace skinbake
