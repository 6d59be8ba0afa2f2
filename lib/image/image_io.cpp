#include "image/image_io.h"

#include <algorithm>
#include <cmath>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

#include "core/error.h"

namespace skinbake {

ImageFormat parse_image_format(const std::string& name) {
  if (name == "png") return ImageFormat::kPng;
  if (name == "exr") return ImageFormat::kExr;
  if (name == "tif" || name == "tiff") return ImageFormat::kTiff;
  if (name == "jpg" || name == "jpeg") return ImageFormat::kJpeg;
  throw InputError(fmt::format("--format must be png, exr, tif or jpg, not '{}'", name));
}

const char* image_extension(ImageFormat format) {
  switch (format) {
    case ImageFormat::kPng:
      return ".png";
    case ImageFormat::kExr:
      return ".exr";
    case ImageFormat::kTiff:
      return ".tif";
    case ImageFormat::kJpeg:
      return ".jpg";
  }
  return "";
}

float linear_to_srgb(float linear) {
  const float c = std::clamp(linear, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

glm::vec3 srgb_to_linear(glm::vec3 srgb) {
  return {srgb_to_linear(srgb.r), srgb_to_linear(srgb.g), srgb_to_linear(srgb.b)};
}

void write_image(const std::filesystem::path& path, ImageFormat format, const Image& image,
                 bool with_depth) {
  // The extension tells OpenImageIO the format; the temporary name keeps it at the end.
  std::filesystem::path temp =
      path.parent_path() /
      fmt::format(".{}.tmp-{}{}", path.stem().string(), getpid(), image_extension(format));
  auto out = OIIO::ImageOutput::create(temp.string());
  if (!out)
    throw OutputError(fmt::format("{}: OpenImageIO cannot write this format: {}", path.string(),
                                  OIIO::geterror()));
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  bool ok = false;
  if (format == ImageFormat::kExr) {
    const bool depth = with_depth && image.depth.size() == pixels;
    OIIO::ImageSpec spec(image.width, image.height, depth ? 5 : 4, OIIO::TypeDesc::HALF);
    spec.channelnames = {"R", "G", "B", "A"};
    if (depth) {
      spec.channelnames.push_back("Z");
      spec.z_channel = 4;
    }
    spec.alpha_channel = 3;
    spec.attribute("compression", "zip");
    std::vector<float> data(pixels * spec.nchannels);
    for (size_t p = 0; p < pixels; ++p) {
      for (int c = 0; c < 4; ++c) data[p * spec.nchannels + c] = image.rgba[p * 4 + c];
      if (depth) data[p * spec.nchannels + 4] = image.depth[p];
    }
    ok = out->open(temp.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, data.data());
  } else {
    const int channels = format == ImageFormat::kJpeg ? 3 : 4;  // JPEG has no alpha
    OIIO::ImageSpec spec(image.width, image.height, channels, OIIO::TypeDesc::UINT8);
    if (channels == 4) spec.alpha_channel = 3;
    spec.attribute("oiio:ColorSpace", "sRGB");
    if (format == ImageFormat::kJpeg) spec.attribute("Compression", "jpeg:95");
    std::vector<std::uint8_t> data(pixels * channels);
    for (size_t p = 0; p < pixels; ++p) {
      for (int c = 0; c < 3; ++c)
        data[p * channels + c] =
            static_cast<std::uint8_t>(std::lround(linear_to_srgb(image.rgba[p * 4 + c]) * 255.0f));
      if (channels == 4)
        data[p * channels + 3] = static_cast<std::uint8_t>(
            std::lround(std::clamp(image.rgba[p * 4 + 3], 0.0f, 1.0f) * 255.0f));
    }
    ok = out->open(temp.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, data.data());
  }
  const bool closed = out->close();
  if (!ok || !closed) {
    const std::string why = out->geterror();
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw OutputError(fmt::format("{}: cannot be written: {}", path.string(),
                                  why.empty() ? "unknown error" : why));
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec)
    throw OutputError(
        fmt::format("{}: cannot be renamed into place: {}", path.string(), ec.message()));
}

DecodedImage decode_texture(const TextureImage& texture, const std::string& what) {
  if (texture.encoded.empty()) throw InputError(fmt::format("{}: texture has no data", what));
  OIIO::Filesystem::IOMemReader reader(texture.encoded.data(), texture.encoded.size());
  // The name only lets OpenImageIO guess the format; the bytes come from the reader.
  std::string name = texture.uri.empty() ? "texture" : texture.uri;
  if (texture.mime_type == "image/png")
    name += ".png";
  else if (texture.mime_type == "image/jpeg")
    name += ".jpg";
  auto in = OIIO::ImageInput::open(name, nullptr, &reader);
  if (!in)
    throw InputError(fmt::format("{}: texture cannot be decoded: {}", what, OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  DecodedImage image;
  image.width = spec.width;
  image.height = spec.height;
  std::vector<std::uint8_t> data(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, data.data()))
    throw InputError(fmt::format("{}: texture cannot be decoded: {}", what, in->geterror()));
  image.rgba.resize(static_cast<size_t>(spec.width) * spec.height * 4, 255);
  for (size_t p = 0; p < static_cast<size_t>(spec.width) * spec.height; ++p) {
    const std::uint8_t* src = &data[p * spec.nchannels];
    std::uint8_t* dst = &image.rgba[p * 4];
    if (spec.nchannels >= 3)
      dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
    else
      dst[0] = dst[1] = dst[2] = src[0];
    if (spec.nchannels == 4)
      dst[3] = src[3];
    else if (spec.nchannels == 2)
      dst[3] = src[1];
  }
  return image;
}

}  // namespace skinbake
