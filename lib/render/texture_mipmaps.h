// The mipmap chain of a colour texture, computed on the CPU for upload: llvmpipe's
// glGenerateMipmap took 150 ms for one 1024x1024 texture (its blitter's first use), on the
// critical path of every textured render, where this takes a few milliseconds.
#pragma once

#include <cstdint>
#include <vector>

namespace skinbake {

struct MipLevel {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, encoded as the level above
};

// Levels 1, 2, ... down to 1x1 of a width x height RGBA8 image whose colour is sRGB-encoded and
// whose alpha is linear (GL_SRGB8_ALPHA8): each level floor(half) the size of the one above (at
// least 1), each texel the mean of the 2x2 texels above it (the last row or column of an odd
// size left out) in linear light, as GL asks of sRGB textures, and rounded to the nearest code.
// Each level is filtered from the unrounded level above. Empty for a 1x1 image.
std::vector<MipLevel> srgb_mipmaps(const std::uint8_t* rgba, int width, int height);

// Uploads that image as GL_SRGB8_ALPHA8 with its srgb_mipmaps() levels into the GL_TEXTURE_2D
// bound in the current context, and sets trilinear filtering.
void upload_srgb_texture(const std::uint8_t* rgba, int width, int height);

}  // namespace skinbake
