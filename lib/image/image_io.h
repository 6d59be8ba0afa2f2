// Image files through OpenImageIO: frames out (PNG/JPEG/TIFF 8-bit sRGB, EXR half-float linear)
// and textures in (any format OpenImageIO reads, from the bytes the importers kept). OpenImageIO
// itself sits in a module loaded at the first call that needs it (image_codec.h); when that
// module cannot be loaded, those calls throw OutputError.
#pragma once

#include <cstddef>
#include <filesystem>
#include <future>
#include <optional>
#include <string>

#include "image/image.h"
#include "scene/scene.h"

namespace skinbake {

// "png", "exr", "tif"/"tiff", "jpg"/"jpeg"; throws InputError otherwise.
ImageFormat parse_image_format(const std::string& name);
// The file extension, with the dot (".png").
const char* image_extension(ImageFormat format);

// What a write put on disk, for manifests and --resume checks.
struct WrittenFile {
  std::size_t bytes = 0;
  std::string sha256;
};

// PNG compression level (image/png_encoder.h: 0 stored, 1 igzip, 2-9 zlib) unless told
// otherwise: README "Performance" has size against time.
inline constexpr int kDefaultPngCompression = 1;
// Throws InputError unless `level` is a PNG compression level (0-9).
void check_png_compression(int level);

// Writes `image` to `path` atomically (cache/atomic_file.h: checked writes, fsync, rename).
// 8-bit formats hold sRGB-encoded colour; EXR holds linear half-float RGBA, plus Z when
// `with_depth` and the image has depth; PNG is deflated at `png_compression` (0-9). No time
// stamps or host names are written: same pixels, same bytes. Throws OutputError (InputError for a
// compression level out of range).
WrittenFile write_image(const std::filesystem::path& path, ImageFormat format, const Image& image,
                        bool with_depth, int png_compression = kDefaultPngCompression);

// How a data texture is stored: EXR half or float32 as given, or 16-bit PNG of values in [0, 1]
// (rounded to 0..65535).
enum class DataTextureFormat { kExrHalf, kExrFloat, kPng16 };

// Writes a data texture (vertex animation textures, render passes): `values` holds width *
// height * channels (1 to 4) samples, rows top to bottom, stored with no colour space;
// `channel_names` (EXR) one per channel, or empty for OpenImageIO's; `exr_compression` as
// OpenImageIO names it ("zip", "zip:1" for zlib level 1, "rle", ...). Atomic, like write_image.
// Throws OutputError.
WrittenFile write_data_texture(const std::filesystem::path& path, DataTextureFormat format,
                               int width, int height, int channels,
                               const std::vector<float>& values,
                               const std::vector<std::string>& channel_names = {},
                               const std::string& exr_compression = "zip");

// Writes one 16-bit grey PNG of `ids` (width * height, rows top to bottom) as they are: ID
// passes, where every value is a label and none is a colour. Atomic. Throws OutputError.
WrittenFile write_id_image(const std::filesystem::path& path, int width, int height,
                           const std::vector<std::uint16_t>& ids,
                           int png_compression = kDefaultPngCompression);

// Draws one line of `text` into `image`, `size` pixels tall, in linear `colour`, with the left
// end of its baseline at pixel (x, y) (the right end with `align_right`). The font is DejaVu Sans
// (Debian's fonts-dejavu-core), or the TrueType file SKINBAKE_FONT names. Throws OutputError when
// the font cannot be loaded.
void draw_text(Image& image, int x, int y, const std::string& text, int size, glm::vec4 colour,
               bool align_right = false);

// The largest image skinbake renders, and so reads back (per side).
inline constexpr int kMaxImageSize = 16384;

// Starts loading the image codec module on another thread, so that its 0.2-0.3 s of dynamic
// linking overlaps the caller's set-up (shaders, camera pass); the returned future waits for it.
// Call it after creating the GL context: dlopen() takes one process-wide lock, so Mesa's load
// would wait for all of this one. Errors are left for the first real image call to report.
std::future<void> prefetch_image_codec();

// Reads every pixel of an image file as floats. Throws InputError naming the file when it does
// not open, does not decode to its end, or declares a size beyond kMaxImageSize per side, 16
// channels, the memory budget (core/memory_budget.h) or, for PNG, what its bytes can inflate to
// (all checked before anything is allocated for it).
FileImage read_image_file(const std::filesystem::path& path);

// Why the image file at `path` is not a complete width x height image (it does not open, has
// another size, or does not decode to its end), or nullopt when it is.
std::optional<std::string> check_image_file(const std::filesystem::path& path, int width,
                                            int height);

// Decodes a texture the importer kept encoded; throws InputError naming `what` when it cannot.
DecodedImage decode_texture(const TextureImage& texture, const std::string& what);

// Linear to sRGB transfer function, [0, 1] -> [0, 1].
float linear_to_srgb(float linear);
// The 8-bit sRGB code of a linear value: lround(linear_to_srgb(linear) * 255), from tables (a
// 1024² frame has 3 M samples, and std::pow per sample cost more than deflating them). NaN -> 0.
std::uint8_t linear_to_srgb8(float linear);
// `pixels` linear RGBA samples with associated alpha (as rendered) to 8-bit sRGB codes in `out`
// (pixels * channels bytes): with 4 channels the alpha is kept, straight (undone in linear light
// before the encoding); with 3 the colour stays composited over black and alpha is dropped.
void rgba_to_srgb8(const float* rgba, std::size_t pixels, int channels, std::uint8_t* out);
// Its inverse, per channel.
float srgb_to_linear(float srgb);
glm::vec3 srgb_to_linear(glm::vec3 srgb);

}  // namespace skinbake
