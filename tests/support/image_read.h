// Reading rendered images back in tests (OpenImageIO), and comparing them.
#pragma once

#include <filesystem>
#include <vector>

namespace skinbake::test {

struct ReadImage {
  int width = 0, height = 0, channels = 0;
  std::vector<float> pixels;  // width * height * channels; 8-bit values scaled to 0..1
  float at(int x, int y, int c) const {
    return pixels[(static_cast<size_t>(y) * width + x) * channels + c];
  }
};

// Throws std::runtime_error when the file cannot be read. OpenImageIO multiplies the colour of
// files with straight alpha (PNG, TIFF) by their alpha on reading; `as_stored` keeps it as stored.
ReadImage read_image(const std::filesystem::path& path, bool as_stored = false);

// Pixels whose colour differs from `background` (RGB) by more than 2/255 in some channel.
std::vector<bool> silhouette(const ReadImage& image, const float background[3]);

}  // namespace skinbake::test
