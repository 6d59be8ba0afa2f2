#include "render/texture_mipmaps.h"

#include <algorithm>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "core/error.h"
#include "gl/gl_context.h"
#include "gl/gl_objects.h"
#include "image/image_io.h"

namespace skinbake {
namespace {

std::vector<std::uint8_t> random_rgba(int width, int height, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> code(0, 255);
  std::vector<std::uint8_t> rgba(static_cast<size_t>(width) * height * 4);
  for (std::uint8_t& c : rgba) c = static_cast<std::uint8_t>(code(random));
  return rgba;
}

TEST(TextureMipmaps, AveragesInLinearLightNotInCodes) {
  // A black and a white column: the mean of their light is 0.5, code 188, not code 128 (the mean
  // of the codes, which would darken every minified edge). Alpha is linear: the mean of 0, 255.
  const std::vector<std::uint8_t> rgba = {0, 0, 0, 0, 255, 255, 255, 255,
                                          0, 0, 0, 0, 255, 255, 255, 255};
  const std::vector<MipLevel> levels = srgb_mipmaps(rgba.data(), 2, 2);
  ASSERT_EQ(levels.size(), 1u);
  EXPECT_EQ(levels[0].width, 1);
  EXPECT_EQ(levels[0].height, 1);
  EXPECT_EQ(linear_to_srgb8(0.5f), 188);
  EXPECT_EQ(levels[0].rgba, (std::vector<std::uint8_t>{188, 188, 188, 128}));
}

TEST(TextureMipmaps, HalvesEachSideDownToOneTexel) {
  const std::vector<std::uint8_t> rgba = random_rgba(5, 3, 1);
  const std::vector<MipLevel> levels = srgb_mipmaps(rgba.data(), 5, 3);
  ASSERT_EQ(levels.size(), 2u);  // 5x3 -> 2x1 -> 1x1, as GL sizes the levels
  EXPECT_EQ(levels[0].width, 2);
  EXPECT_EQ(levels[0].height, 1);
  EXPECT_EQ(levels[1].width, 1);
  EXPECT_EQ(levels[1].height, 1);
  for (const MipLevel& level : levels)
    EXPECT_EQ(level.rgba.size(), static_cast<size_t>(level.width) * level.height * 4);
  EXPECT_TRUE(srgb_mipmaps(rgba.data(), 1, 1).empty());
  // A 1-texel-wide strip keeps its width: 1x4 -> 1x2 -> 1x1.
  EXPECT_EQ(srgb_mipmaps(rgba.data(), 1, 4).size(), 2u);
}

TEST(TextureMipmaps, AUniformTextureKeepsItsCodeAtEveryLevel) {
  for (int code = 0; code < 256; ++code) {
    const std::vector<std::uint8_t> rgba(8 * 4 * 4, static_cast<std::uint8_t>(code));
    for (const MipLevel& level : srgb_mipmaps(rgba.data(), 8, 4))
      for (std::uint8_t c : level.rgba) ASSERT_EQ(c, code) << level.width << "x" << level.height;
  }
}

// What the driver's glGenerateMipmap gives the same texture, level by level, read back.
std::vector<std::vector<std::uint8_t>> driver_mipmaps(const std::vector<std::uint8_t>& rgba,
                                                      int width, int height, int levels) {
  gl::Texture texture = gl::make_texture();
  glBindTexture(GL_TEXTURE_2D, texture.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               rgba.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  std::vector<std::vector<std::uint8_t>> out;
  for (int level = 1; level <= levels; ++level) {
    const int w = std::max(1, width >> level), h = std::max(1, height >> level);
    std::vector<std::uint8_t> pixels(static_cast<size_t>(w) * h * 4);
    glGetTexImage(GL_TEXTURE_2D, level, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    out.push_back(std::move(pixels));
  }
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  return out;
}

TEST(TextureMipmaps, MatchesTheDriversOwnMipmapsWithinOneCode) {
  std::unique_ptr<GlContext> context;
  try {
    context = create_gl_context({});
  } catch (const Error& e) {
    GTEST_SKIP() << "no GL context: " << e.what();
  }
  constexpr int kWidth = 64, kHeight = 32;
  const std::vector<std::uint8_t> rgba = random_rgba(kWidth, kHeight, 7);
  const std::vector<MipLevel> ours = srgb_mipmaps(rgba.data(), kWidth, kHeight);
  ASSERT_EQ(ours.size(), 6u);
  const auto driver = driver_mipmaps(rgba, kWidth, kHeight, 6);
  for (size_t level = 0; level < ours.size(); ++level) {
    SCOPED_TRACE(level + 1);
    ASSERT_EQ(ours[level].rgba.size(), driver[level].size());
    int worst = 0;
    for (size_t i = 0; i < driver[level].size(); ++i)
      worst = std::max(worst, std::abs(int(ours[level].rgba[i]) - int(driver[level][i])));
    // The driver filters each level from the rounded one above, and encodes sRGB by its own
    // approximation: llvmpipe is one code apart at most, at every level. A filter in codes
    // rather than in light is 24 to 60 codes apart on these random texels (checked).
    EXPECT_LE(worst, 1) << context->info().renderer;
  }
}

}  // namespace
}  // namespace skinbake
