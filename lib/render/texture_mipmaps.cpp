#include "render/texture_mipmaps.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glad/gl.h>

#include "image/image_io.h"

namespace skinbake {

namespace {

// One level below a w x h level whose channel c of texel (x, y) in linear light is
// value(index, c), index = y * w + x: the means into `linear`, their codes into `out`.
template <typename Value>
void next_level(const Value& value, int w, int h, std::vector<float>& linear, MipLevel& out) {
  out.width = std::max(1, w / 2);
  out.height = std::max(1, h / 2);
  linear.resize(static_cast<std::size_t>(out.width) * out.height * 4);
  out.rgba.resize(linear.size());
  for (int y = 0; y < out.height; ++y) {
    // A side of 1 has one texel, taken twice.
    const std::size_t row0 = static_cast<std::size_t>(std::min(2 * y, h - 1)) * w;
    const std::size_t row1 = static_cast<std::size_t>(std::min(2 * y + 1, h - 1)) * w;
    for (int x = 0; x < out.width; ++x) {
      const std::size_t x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
      const std::size_t to = (static_cast<std::size_t>(y) * out.width + x) * 4;
      for (int c = 0; c < 4; ++c) {
        const float mean = 0.25f * (value(row0 + x0, c) + value(row0 + x1, c) +
                                    value(row1 + x0, c) + value(row1 + x1, c));
        linear[to + c] = mean;
        out.rgba[to + c] =
            c == 3 ? static_cast<std::uint8_t>(std::lround(mean * 255.0f)) : linear_to_srgb8(mean);
      }
    }
  }
}

}  // namespace

std::vector<MipLevel> srgb_mipmaps(const std::uint8_t* rgba, int width, int height) {
  static const std::array<float, 256> kDecode = [] {
    std::array<float, 256> table{};
    for (int code = 0; code < 256; ++code) table[code] = srgb_to_linear(code / 255.0f);
    return table;
  }();
  std::vector<MipLevel> levels;
  if (width <= 1 && height <= 1) return levels;
  // Level 1 straight from the codes (no float copy of the largest level), the rest from the
  // unrounded level above.
  std::vector<float> above, below;
  next_level(
      [&](std::size_t texel, int c) {
        const std::uint8_t code = rgba[texel * 4 + c];
        return c == 3 ? code / 255.0f : kDecode[code];
      },
      width, height, above, levels.emplace_back());
  while (levels.back().width > 1 || levels.back().height > 1) {
    const int w = levels.back().width, h = levels.back().height;
    next_level([&](std::size_t texel, int c) { return above[texel * 4 + c]; }, w, h, below,
               levels.emplace_back());
    std::swap(above, below);
  }
  return levels;
}

void upload_srgb_texture(const std::uint8_t* rgba, int width, int height) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               rgba);
  const std::vector<MipLevel> levels = srgb_mipmaps(rgba, width, height);
  for (size_t level = 0; level < levels.size(); ++level)
    glTexImage2D(GL_TEXTURE_2D, static_cast<GLint>(level + 1), GL_SRGB8_ALPHA8, levels[level].width,
                 levels[level].height, 0, GL_RGBA, GL_UNSIGNED_BYTE, levels[level].rgba.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, static_cast<GLint>(levels.size()));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
}

}  // namespace skinbake
