// Image files through OpenImageIO: frames out (PNG/JPEG/TIFF 8-bit sRGB, EXR half-float linear)
// and textures in (any format OpenImageIO reads, from the bytes the importers kept).
#pragma once

#include <filesystem>
#include <string>

#include "image/image.h"
#include "scene/scene.h"

namespace skinbake {

enum class ImageFormat { kPng, kExr, kTiff, kJpeg };

// "png", "exr", "tif"/"tiff", "jpg"/"jpeg"; throws InputError otherwise.
ImageFormat parse_image_format(const std::string& name);
// The file extension, with the dot (".png").
const char* image_extension(ImageFormat format);

// Writes `image` to `path` atomically (temporary name, then rename). 8-bit formats hold
// sRGB-encoded colour; EXR holds linear half-float RGBA, plus Z when `with_depth` and the image
// has depth. No time stamps or host names are written: same pixels, same bytes. Throws OutputError.
void write_image(const std::filesystem::path& path, ImageFormat format, const Image& image,
                 bool with_depth);

// Decodes a texture the importer kept encoded; throws InputError naming `what` when it cannot.
DecodedImage decode_texture(const TextureImage& texture, const std::string& what);

// Linear to sRGB transfer function, [0, 1] -> [0, 1].
float linear_to_srgb(float linear);
// Its inverse, per channel.
float srgb_to_linear(float srgb);
glm::vec3 srgb_to_linear(glm::vec3 srgb);

}  // namespace skinbake
