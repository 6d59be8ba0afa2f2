// A 256-colour palette for one image (median cut), for GIF frames: each frame gets its own, so a
// streamed GIF needs no second pass over the frames.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace skinbake {

struct PalettedImage {
  std::array<std::uint32_t, 256> palette{};  // 0xFFRRGGBB; unused entries 0
  std::vector<std::uint8_t> indices;         // one per pixel
};

// Quantizes `rgb` (pixels * 3 bytes) to at most 256 colours: a histogram at 5 bits per channel,
// split by median cut along each box's longest side; each colour is its box's mean.
PalettedImage median_cut(const std::uint8_t* rgb, std::size_t pixels);

}  // namespace skinbake
