// PNG encoding for the image codec module (image_codec.h): rows filtered with PNG's "up" filter,
// deflated by ISA-L's igzip at the fast level and by zlib at the others, framed in PNG chunks.
//
// Why not OpenImageIO's PNG writer, which decodes every PNG skinbake reads: it writes through
// libpng, and libpng deflates only with zlib. A rendered 1024² frame then cost 16-22 ms of CPU,
// which on a two-core machine came straight out of llvmpipe's drawing time (issue 11, "Render at
// drawing speed"); igzip deflates the same rows about eight times faster, to files a fifth to a
// third larger (bench/PERFORMANCE.md "igzip"). The container itself is a handful of fixed chunks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace skinbake {

// Samples to store, rows top to bottom, channels interleaved: 1 grey, 2 grey + alpha, 3 RGB,
// 4 RGBA (straight alpha).
struct PngPixels {
  int width = 0, height = 0, channels = 0;
  const std::uint8_t* bytes = nullptr;   // 8-bit samples; or
  const std::uint16_t* words = nullptr;  // 16-bit samples, in the host's byte order
  // Colour images get PNG's sRGB chunk (with the gAMA and cHRM chunks the PNG specification asks
  // for beside it); data images (ids, vertex animation textures) get no colour space at all.
  bool srgb = true;
};

// Encodes `pixels` as a PNG file into `encoded` (replacing what it held); the same pixels and
// level give the same bytes in every process. `level` 0-9 is --png-compression: 0 stores the rows
// uncompressed, 1 is igzip's level 0 (fast), 2-9 zlib's levels 2-9 (smaller, slower). Returns ""
// on success, else a one-line reason.
std::string encode_png(const PngPixels& pixels, int level, std::vector<unsigned char>& encoded);

}  // namespace skinbake
