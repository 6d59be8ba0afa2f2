#include "image/palette.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include <glm/glm.hpp>

namespace skinbake {
namespace {

glm::ivec3 colour(std::uint32_t argb) {
  return glm::ivec3((argb >> 16) & 255, (argb >> 8) & 255, argb & 255);
}

TEST(Palette, FewColoursComeBackExactly) {
  // 200 colours, each in a bin of its own: median cut keeps every one.
  std::vector<std::uint8_t> rgb;
  for (int i = 0; i < 200; ++i)
    for (int repeat = 0; repeat < 3; ++repeat)
      rgb.insert(rgb.end(), {static_cast<std::uint8_t>((i % 8) * 32),
                             static_cast<std::uint8_t>((i / 8 % 5) * 48),
                             static_cast<std::uint8_t>((i / 40) * 40)});
  const PalettedImage out = median_cut(rgb.data(), rgb.size() / 3);
  for (size_t p = 0; p < rgb.size() / 3; ++p) {
    const glm::ivec3 c = colour(out.palette[out.indices[p]]);
    EXPECT_EQ(c, glm::ivec3(rgb[3 * p], rgb[3 * p + 1], rgb[3 * p + 2])) << p;
  }
}

TEST(Palette, AFullGradientStaysCloseWithAtMost256Colours) {
  std::vector<std::uint8_t> rgb;
  for (int r = 0; r < 256; r += 3)
    for (int g = 0; g < 256; g += 5)
      for (int b = 0; b < 256; b += 17)
        rgb.insert(rgb.end(), {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                               static_cast<std::uint8_t>(b)});
  const PalettedImage out = median_cut(rgb.data(), rgb.size() / 3);
  std::set<std::uint8_t> used(out.indices.begin(), out.indices.end());
  EXPECT_LE(used.size(), 256u);
  EXPECT_GT(used.size(), 200u);
  double error = 0;
  for (size_t p = 0; p < rgb.size() / 3; ++p) {
    const glm::ivec3 c = colour(out.palette[out.indices[p]]);
    for (int k = 0; k < 3; ++k) error += std::abs(c[k] - rgb[3 * p + k]);
  }
  // 256 colours for 16 million: about 256^3 / 256 per box, so roughly +-10 per channel.
  EXPECT_LT(error / rgb.size(), 14.0);
}

}  // namespace
}  // namespace skinbake
