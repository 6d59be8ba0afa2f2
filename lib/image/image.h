// Images as the renderer produces them and the writers take them: linear RGBA float, rows top
// to bottom, with an optional depth plane.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace skinbake {

enum class ImageFormat { kPng, kExr, kTiff, kJpeg };

struct Image {
  int width = 0, height = 0;
  // width * height * 4, linear, associated (premultiplied) alpha: what blending and MSAA resolve
  // give. EXR stores it so; 8-bit files get straight alpha, PNG's and TIFF's convention.
  std::vector<float> rgba;
  std::vector<float> depth;  // empty or width * height, eye-space distance in scene units
};

// 8-bit RGBA straight from a file, for textures.
// An image file's pixels as floats, every channel it has (what `diff` compares).
struct FileImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> data;  // width * height * channels, as stored
};

struct DecodedImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, as stored (sRGB for colour textures)
};

}  // namespace skinbake
