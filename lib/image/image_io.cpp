#include "image/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

#include "cache/atomic_file.h"
#include "core/error.h"
#include "core/memory_budget.h"
#include "core/sha256.h"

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

WrittenFile write_image(const std::filesystem::path& path, ImageFormat format, const Image& image,
                        bool with_depth) {
  // Encoded into memory, then written with every write checked and fsynced (AtomicFile):
  // OpenImageIO's writers do not all report a short write on a full disk.
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out)
    throw OutputError(fmt::format("{}: OpenImageIO cannot write this format: {}", path.string(),
                                  OIIO::geterror()));
  // TIFF goes through a scratch file: libtiff seeks back over what it wrote, and OpenImageIO
  // 2.4's memory proxy then loses the directory. The scratch file is read back and checked.
  const bool in_memory = format != ImageFormat::kTiff && out->supports("ioproxy");
  const std::filesystem::path scratch =
      temporary_name(path.parent_path() / (path.filename().string() + ".encode"), getpid());
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  if (in_memory) out->set_ioproxy(&memory);
  const std::string target = in_memory ? path.string() : scratch.string();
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
    ok = out->open(target, spec) && out->write_image(OIIO::TypeDesc::FLOAT, data.data());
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
    ok = out->open(target, spec) && out->write_image(OIIO::TypeDesc::UINT8, data.data());
  }
  const bool closed = out->close();
  if (!in_memory) {
    std::ifstream in(scratch, std::ios::binary);
    encoded.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    in.close();
    const bool decodes = ok && closed && !check_image_file(scratch, image.width, image.height);
    std::error_code ec;
    std::filesystem::remove(scratch, ec);
    ok = ok && decodes;
  }
  if (!ok || !closed || encoded.empty()) {
    const std::string why = out->geterror();
    throw OutputError(fmt::format("{}: cannot be encoded: {}", path.string(),
                                  why.empty() ? "unknown error" : why));
  }
  AtomicFile file(path);
  file.write(encoded.data(), encoded.size());
  file.commit();
  return WrittenFile{encoded.size(), sha256_hex(encoded.data(), encoded.size())};
}

namespace {

// A header can declare any size: refuse, before allocating, what no skinbake render can be,
// what the memory budget cannot hold, and what the file is too small to decode to. Only PNG has a
// hard bound on the last: deflate expands at most 1032:1 (zlib's technical details), and a PNG
// row is one filter byte plus its samples.
void check_declared_size(const OIIO::ImageInput& in, std::size_t encoded_bytes,
                         std::size_t decoded_bytes_per_sample, const std::string& what) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.width < 1 || spec.height < 1 || spec.width > kMaxImageSize ||
      spec.height > kMaxImageSize || spec.nchannels < 1 || spec.nchannels > 16)
    throw InputError(fmt::format("{}: declares a {}x{}x{} image, beyond {}x{}x16", what, spec.width,
                                 spec.height, spec.nchannels, kMaxImageSize, kMaxImageSize));
  const std::size_t samples = std::size_t(spec.width) * spec.height * spec.nchannels;
  if (std::string(in.format_name()) == "png") {
    constexpr std::size_t kMaxDeflateRatio = 1032;
    const std::size_t raw = std::size_t(spec.height) *
                            (1 + std::size_t(spec.width) * spec.nchannels * spec.format.size());
    if (raw / kMaxDeflateRatio > encoded_bytes)
      throw InputError(fmt::format(
          "{}: declares a {}x{}x{} PNG image, which {} bytes cannot hold (deflate expands at most "
          "{}:1)",
          what, spec.width, spec.height, spec.nchannels, encoded_bytes, kMaxDeflateRatio));
  }
  check_memory_budget(
      samples * decoded_bytes_per_sample,
      fmt::format("{}: a {}x{}x{} image", what, spec.width, spec.height, spec.nchannels));
}

// OpenEXR allocates each header attribute at the size the file declares before reading it (a
// 348-byte file asked for gigabytes: fuzz_image_reader). Walk the header(s) first and refuse an
// attribute that runs past the end of the file. Layout: magic, version (bit 12: multi-part, then
// headers until an empty one), then per attribute "name\0type\0" and a little-endian int32 size.
void check_exr_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(64 * 1024, '\0');  // attributes beyond this are checked by OpenEXR's own reads
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.size() < 8 || head.compare(0, 4, "\x76\x2f\x31\x01") != 0) return;
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  const bool multipart = (static_cast<unsigned char>(head[5]) & 0x10) != 0;
  size_t at = 8;
  auto read_name = [&](std::string& name) {
    const size_t end = head.find('\0', at);
    if (end == std::string::npos) return false;
    name = head.substr(at, end - at);
    at = end + 1;
    return true;
  };
  for (;;) {  // headers
    bool empty_header = true;
    for (;;) {  // attributes
      std::string name, type;
      if (!read_name(name)) return;
      if (name.empty()) break;
      empty_header = false;
      if (!read_name(type) || at + 4 > head.size()) return;
      const auto* b = reinterpret_cast<const unsigned char*>(head.data() + at);
      const std::int64_t size =
          static_cast<std::int32_t>(b[0] | b[1] << 8 | b[2] << 16 | std::uint32_t(b[3]) << 24);
      at += 4;
      if (size < 0 ||
          static_cast<std::uintmax_t>(size) > file_bytes - std::min<std::uintmax_t>(at, file_bytes))
        throw InputError(fmt::format(
            "{}: unreadable image: EXR attribute '{}' declares {} bytes, past the end of the file",
            path.string(), name.substr(0, 32), size));
      at += static_cast<size_t>(size);
      if (at > head.size()) return;
    }
    if (!multipart || empty_header) return;
  }
}

}  // namespace

FileImage read_image_file(const std::filesystem::path& path) {
  check_exr_header(path);
  auto in = OIIO::ImageInput::open(path.string());
  if (!in)
    throw InputError(fmt::format("{}: unreadable image: {}", path.string(), OIIO::geterror()));
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path, ec);
  check_declared_size(*in, ec ? 0 : static_cast<std::size_t>(file_bytes), sizeof(float),
                      path.string());
  const OIIO::ImageSpec& spec = in->spec();
  FileImage image{spec.width, spec.height, spec.nchannels, {}};
  image.data.resize(size_t(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.data.data()))
    throw InputError(fmt::format("{}: unreadable image: {}", path.string(), in->geterror()));
  return image;
}

std::optional<std::string> check_image_file(const std::filesystem::path& path, int width,
                                            int height) {
  try {
    const FileImage image = read_image_file(path);
    if (image.width != width || image.height != height)
      return fmt::format("is {}x{}, not {}x{}", image.width, image.height, width, height);
  } catch (const InputError& e) {
    return e.what();
  }
  return std::nullopt;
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
  // Per sample at most: one byte decoded, and four RGBA bytes for its pixel.
  check_declared_size(*in, texture.encoded.size(), 5, what + ": texture");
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
