// The boundary between libskinbake and its image codec module (libskinbake_image_codec.so), the
// only code that links OpenImageIO. Debian's OpenImageIO maps about 260 shared libraries (OpenCV,
// FFmpeg, GDAL, ...) before main() and triples start-up time and memory, so the module is
// dlopen()ed at the first image read or write (image_io.cpp) and `info`, `bake` and cache `diff`
// never map it. The module only encodes and decodes; where files go, what sizes are allowed and
// how errors surface stay in image_io.cpp.
//
// Both sides are built together from this header (same compiler, same libstdc++), so the table
// passes C++ types; kImageCodecAbi changes whenever a signature does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "image/image.h"

namespace skinbake {

// Pixels ready to store, rows top to bottom: 8-bit sRGB with straight alpha for PNG and TIFF
// (RGBA) and JPEG (RGB); linear floats with associated alpha for EXR (RGBA, or RGBAZ: stored as
// half-float).
struct EncodeInput {
  ImageFormat format = ImageFormat::kPng;
  int width = 0, height = 0, channels = 0;
  const std::uint8_t* bytes = nullptr;  // 8-bit formats
  const float* floats = nullptr;        // EXR
  int png_compression = 1;              // 0-9 (png_encoder.h)
  // Data textures (vertex animation textures): values stored as they are, with no colour space
  // or alpha convention, from `floats` (EXR: float32 or half) or `words` (16-bit PNG).
  enum class Data { kNone, kHalf, kFloat, kUint16 } data = Data::kNone;
  const std::uint16_t* words = nullptr;
  std::vector<std::string> channel_names = {};  // data only; empty: OpenImageIO's defaults
  std::string exr_compression = "zip";          // data only: OpenImageIO's name[:level]
};

// What a decoder declares before any pixel is allocated.
struct ImageHeader {
  int width = 0, height = 0, channels = 0;
  std::size_t bytes_per_sample = 0;  // as stored in the file
  std::string format;                // OpenImageIO's format name ("png", "openexr", ...)
};

// Called with the header before anything is allocated for the pixels; refuses the image by
// throwing (the exception passes through the module to the caller).
using HeaderCheck = std::function<void(const ImageHeader&)>;

// 8-bit pixels with the channels the file has.
struct Image8 {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> data;
};

// A video being encoded (FFmpeg's libraries, in the module: OpenImageIO already maps them).
struct VideoEncoder;
struct VideoSettings {
  std::string container;  // "mp4" (H.264, yuv420p), "webm" (VP9, yuv420p) or "gif"
  int width = 0, height = 0;
  double fps = 30.0;
  int crf = -1;  // H.264 / VP9 constant quality; -1: the codec's default here (23 / 31)
};
// One frame: `rgb` (width * height * 3, sRGB) for mp4 and webm; for gif `indices` (one byte a
// pixel) into `palette` (256 entries 0xAARRGGBB).
struct VideoFrame {
  const std::uint8_t* rgb = nullptr;
  const std::uint8_t* indices = nullptr;
  const std::uint32_t* palette = nullptr;
};

// Every function returns "" on success, else a one-line reason (without the file name).
struct ImageCodec {
  int abi = 0;
  // Encodes `input` into `encoded`. `name` picks the encoder by extension; TIFF is encoded through
  // the file `scratch` (libtiff seeks back over what it wrote), read back, checked and removed.
  std::string (*encode)(const std::string& name, const EncodeInput& input,
                        const std::string& scratch, std::vector<unsigned char>& encoded);
  // Decodes every channel of the file at `path` as floats.
  std::string (*decode_file)(const std::string& path, const HeaderCheck& check, FileImage& image);
  // Decodes `size` bytes as 8-bit; `name` lets the decoder guess the format by extension.
  std::string (*decode_memory)(const std::string& name, const unsigned char* bytes,
                               std::size_t size, const HeaderCheck& check, Image8& image);
  // Starts encoding a video into the file `path`; `encoder` is set on success.
  std::string (*video_open)(const std::string& path, const VideoSettings& settings,
                            VideoEncoder*& encoder);
  // Encodes the next frame (frames are numbered in the order they come).
  std::string (*video_write)(VideoEncoder* encoder, const VideoFrame& frame);
  // Flushes the encoder and writes the container's trailer when `finish`, then frees `encoder`
  // (always: also after an error, and without finish to abandon the file).
  std::string (*video_close)(VideoEncoder* encoder, bool finish);
  // Draws one line of `text` into `image` (linear, associated alpha), `size` pixels tall, in
  // linear `colour` over what is there, with the left end of its baseline at (x, y), or the
  // right end when `align_right`. `font`: a TrueType file.
  std::string (*draw_text)(Image& image, int x, int y, const std::string& text, int size,
                           const float* colour, bool align_right, const std::string& font);
};

inline constexpr int kImageCodecAbi = 5;
inline constexpr const char* kImageCodecFile = "libskinbake_image_codec.so";

// The loaded module's table (image_io.cpp loads it at the first call); throws OutputError when
// the module cannot be loaded.
const ImageCodec& image_codec();

// The module's one exported symbol.
inline constexpr const char* kImageCodecSymbol = "skinbake_image_codec";
extern "C" const ImageCodec* skinbake_image_codec();

}  // namespace skinbake
