#include "image/image_io.h"

#include "image/image_codec.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>

#include <fmt/format.h>
#include <unistd.h>

#include "cache/atomic_file.h"
#include "core/dynamic_library.h"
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

namespace {

// thresholds[v]: the least linear value whose code is v (v = 1..255), found by bisection over
// the bit patterns of positive floats (ordered like their values) on linear_to_srgb itself, so
// the tables agree with it exactly; bucket[i]: the code of i / 4096. The curve is steepest at 0
// (12.92 x 255 codes per unit), so the walk up from bucket[i] takes at most one step.
struct SrgbTables {
  static constexpr int kBuckets = 4096;
  float thresholds[257];
  std::uint8_t bucket[kBuckets + 1];

  static long code(float x) { return std::lround(linear_to_srgb(x) * 255.0f); }
  static float from_bits(std::uint32_t bits) {
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }

  SrgbTables() {
    const float one = 1.0f;
    std::uint32_t one_bits;
    std::memcpy(&one_bits, &one, sizeof one);
    thresholds[0] = 0.0f;
    for (int v = 1; v <= 255; ++v) {
      std::uint32_t lo = 0, hi = one_bits;  // code(lo) < v <= code(hi)
      while (hi - lo > 1) {
        const std::uint32_t mid = lo + (hi - lo) / 2;
        (code(from_bits(mid)) >= v ? hi : lo) = mid;
      }
      thresholds[v] = from_bits(hi);
    }
    thresholds[256] = 2.0f;  // above every value that gets this far
    for (int i = 0; i <= kBuckets; ++i)
      bucket[i] = static_cast<std::uint8_t>(code(static_cast<float>(i) / kBuckets));
  }

  // Inlined in write_image's loop: a call per sample (and the static's guard) cost as much.
  std::uint8_t encode(float linear) const {
    if (!(linear > 0.0f)) return 0;  // NaN too
    if (linear >= 1.0f) return 255;
    int v = bucket[static_cast<int>(linear * kBuckets)];
    v += linear >= thresholds[v + 1];  // at most one step, taken without a branch
    return static_cast<std::uint8_t>(v);
  }
};

const SrgbTables& srgb_tables() {
  static const SrgbTables tables;
  return tables;
}

}  // namespace

std::uint8_t linear_to_srgb8(float linear) {
  return srgb_tables().encode(linear);
}

float srgb_to_linear(float s) {
  return s <= 0.04045f ? s / 12.92f : std::pow((s + 0.055f) / 1.055f, 2.4f);
}

glm::vec3 srgb_to_linear(glm::vec3 srgb) {
  return {srgb_to_linear(srgb.r), srgb_to_linear(srgb.g), srgb_to_linear(srgb.b)};
}

namespace {

// Where the codec module may be: SKINBAKE_IMAGE_CODEC, then where the install puts it relative to
// the executable (PREFIX/bin/skinbake -> PREFIX/lib/skinbake/), then where this build put it.
std::vector<std::filesystem::path> codec_candidates() {
  if (const char* env = std::getenv("SKINBAKE_IMAGE_CODEC"); env && *env) return {env};
  std::vector<std::filesystem::path> paths;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec)
    paths.push_back(
        (exe.parent_path() / SKINBAKE_IMAGE_CODEC_FROM_BIN / kImageCodecFile).lexically_normal());
  paths.push_back(SKINBAKE_IMAGE_CODEC_BUILD_PATH);
  return paths;
}

// The module and its table. DynamicLibrary never dlclose()s, so the module stays mapped after
// this is destroyed at exit.
struct LoadedCodec {
  std::unique_ptr<DynamicLibrary> library;
  const ImageCodec* table = nullptr;
};

LoadedCodec load_codec() {
  const auto candidates = codec_candidates();
  std::string why = "not found";
  for (const auto& path : candidates) {
    std::error_code ec;
    if (candidates.size() > 1 && !std::filesystem::exists(path, ec)) continue;
    try {
      LoadedCodec loaded;
      loaded.library = std::make_unique<DynamicLibrary>(path.string(), nullptr);
      loaded.table = loaded.library->symbol<const ImageCodec* (*)()>(kImageCodecSymbol)();
      if (loaded.table->abi != kImageCodecAbi)
        throw std::runtime_error(fmt::format("{} is from another skinbake build (ABI {}, not {})",
                                             path.string(), loaded.table->abi, kImageCodecAbi));
      return loaded;
    } catch (const std::runtime_error& e) {
      why = e.what();
      break;
    }
  }
  throw OutputError(
      fmt::format("cannot load the image codec module {} ({}): image files need it; set "
                  "SKINBAKE_IMAGE_CODEC to its path",
                  kImageCodecFile, why));
}

const ImageCodec& codec() {
  return image_codec();
}

}  // namespace

// The codec, loaded at the first image read or write (image_codec.h says why not before).
const ImageCodec& image_codec() {
  static const LoadedCodec loaded = load_codec();
  return *loaded.table;
}

void check_png_compression(int level) {
  if (level < 0 || level > 9)
    throw InputError(fmt::format("--png-compression must be 0 to 9, not {}", level));
}

std::future<void> prefetch_image_codec() {
  return std::async(std::launch::async, [] {
    try {
      codec();
    } catch (const Error&) {
      // reported by the first call that needs the codec
    }
  });
}

namespace {

// Encodes into memory, then writes with every write checked and fsynced (AtomicFile):
// OpenImageIO's writers do not all report a short write on a full disk.
WrittenFile encode_and_write(const std::filesystem::path& path, const EncodeInput& input) {
  const std::filesystem::path scratch =
      temporary_name(path.parent_path() / (path.filename().string() + ".encode"), getpid());
  std::vector<unsigned char> encoded;
  const std::string why = codec().encode(path.string(), input, scratch.string(), encoded);
  if (!why.empty()) throw OutputError(fmt::format("{}: cannot be encoded: {}", path.string(), why));
  AtomicFile file(path);
  file.write(encoded.data(), encoded.size());
  file.commit();
  return WrittenFile{encoded.size(), sha256_hex(encoded.data(), encoded.size())};
}

// rgba_to_srgb8 for a channel count known at compile time, so that the copies below are one move.
template <int channels>
void to_srgb8(const float* rgba, size_t pixels, std::uint8_t* bytes) {
  const SrgbTables& srgb = srgb_tables();
  for (size_t p = 0; p < pixels; ++p, rgba += 4, bytes += channels) {
    // A rendered frame is mostly background, where a pixel repeats its left neighbour bit for
    // bit: its bytes are the neighbour's, without the division and the four table walks.
    if (p > 0 && std::memcmp(rgba, rgba - 4, 4 * sizeof(float)) == 0) {
      std::memcpy(bytes, bytes - channels, channels);
      continue;
    }
    const float alpha = rgba[3];
    const float unassociate = channels == 4 && alpha > 0.0f && alpha < 1.0f ? 1 / alpha : 1;
    for (int c = 0; c < 3; ++c) bytes[c] = srgb.encode(rgba[c] * unassociate);
    if (channels == 4)  // alpha is linear: rounded to the nearest of 256 levels
      bytes[3] = !(alpha > 0.0f) ? 0
                 : alpha >= 1.0f ? 255
                                 : static_cast<std::uint8_t>(alpha * 255.0f + 0.5f);
  }
}

}  // namespace

void rgba_to_srgb8(const float* rgba, size_t pixels, int channels, std::uint8_t* out) {
  (channels == 4 ? to_srgb8<4> : to_srgb8<3>)(rgba, pixels, out);
}

WrittenFile write_image(const std::filesystem::path& path, ImageFormat format, const Image& image,
                        bool with_depth, int png_compression) {
  check_png_compression(png_compression);
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  EncodeInput input{format, image.width, image.height, 4, nullptr, nullptr, png_compression};
  std::vector<float> floats;
  std::unique_ptr<std::uint8_t[]> bytes;
  if (format == ImageFormat::kExr) {
    input.channels = with_depth && image.depth.size() == pixels ? 5 : 4;
    input.floats = image.rgba.data();
    if (input.channels == 5) {  // interleaved with the depth
      floats.resize(pixels * 5);
      for (size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 4; ++c) floats[p * 5 + c] = image.rgba[p * 4 + c];
        floats[p * 5 + 4] = image.depth[p];
      }
      input.floats = floats.data();
    }
  } else {
    input.channels = format == ImageFormat::kJpeg ? 3 : 4;  // JPEG has no alpha
    // Not value-initialized: every byte is written below, and zeroing the 4 MB of a 1024x1024
    // frame first was one more pass over memory, page faults included.
    bytes = std::make_unique_for_overwrite<std::uint8_t[]>(pixels * input.channels);
    rgba_to_srgb8(image.rgba.data(), pixels, input.channels, bytes.get());
    input.bytes = bytes.get();
  }
  return encode_and_write(path, input);
}

void draw_text(Image& image, int x, int y, const std::string& text, int size, glm::vec4 colour,
               bool align_right) {
  const char* env = std::getenv("SKINBAKE_FONT");
  const std::string font =
      env && *env ? env : "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";  // fonts-dejavu-core
  const std::string why = codec().draw_text(image, x, y, text, size, &colour[0], align_right, font);
  if (!why.empty()) throw OutputError(why);
}

WrittenFile write_data_texture(const std::filesystem::path& path, DataTextureFormat format,
                               int width, int height, int channels,
                               const std::vector<float>& values,
                               const std::vector<std::string>& channel_names,
                               const std::string& exr_compression) {
  using Data = EncodeInput::Data;
  EncodeInput input{format == DataTextureFormat::kPng16 ? ImageFormat::kPng : ImageFormat::kExr,
                    width,
                    height,
                    channels,
                    nullptr,
                    values.data(),
                    kDefaultPngCompression};
  input.data = format == DataTextureFormat::kPng16      ? Data::kUint16
               : format == DataTextureFormat::kExrFloat ? Data::kFloat
                                                        : Data::kHalf;
  std::vector<std::uint16_t> words;
  if (format == DataTextureFormat::kPng16) {
    words.resize(values.size());
    for (size_t i = 0; i < values.size(); ++i)
      words[i] =
          static_cast<std::uint16_t>(std::lround(std::clamp(values[i], 0.0f, 1.0f) * 65535.0f));
    input.words = words.data();
    input.floats = nullptr;
  }
  input.channel_names = channel_names;
  input.exr_compression = exr_compression;
  return encode_and_write(path, input);
}

WrittenFile write_id_image(const std::filesystem::path& path, int width, int height,
                           const std::vector<std::uint16_t>& ids, int png_compression) {
  EncodeInput input{ImageFormat::kPng, width, height, 1, nullptr, nullptr, png_compression};
  input.data = EncodeInput::Data::kUint16;
  input.words = ids.data();
  return encode_and_write(path, input);
}

namespace {

// A header can declare any size: refuse, before allocating, what no skinbake render can be,
// what the memory budget cannot hold, and what the file is too small to decode to. Only PNG has a
// hard bound on the last: deflate expands at most 1032:1 (zlib's technical details), and a PNG
// row is one filter byte plus its samples.
void check_declared_size(const ImageHeader& spec, std::size_t encoded_bytes,
                         std::size_t decoded_bytes_per_sample, const std::string& what) {
  if (spec.width < 1 || spec.height < 1 || spec.width > kMaxImageSize ||
      spec.height > kMaxImageSize || spec.channels < 1 || spec.channels > 16)
    throw InputError(fmt::format("{}: declares a {}x{}x{} image, beyond {}x{}x16", what, spec.width,
                                 spec.height, spec.channels, kMaxImageSize, kMaxImageSize));
  const std::size_t samples = std::size_t(spec.width) * spec.height * spec.channels;
  if (spec.format == "png") {
    constexpr std::size_t kMaxDeflateRatio = 1032;
    const std::size_t raw = std::size_t(spec.height) *
                            (1 + std::size_t(spec.width) * spec.channels * spec.bytes_per_sample);
    if (raw / kMaxDeflateRatio > encoded_bytes)
      throw InputError(fmt::format(
          "{}: declares a {}x{}x{} PNG image, which {} bytes cannot hold (deflate expands at most "
          "{}:1)",
          what, spec.width, spec.height, spec.channels, encoded_bytes, kMaxDeflateRatio));
  }
  check_memory_budget(
      samples * decoded_bytes_per_sample,
      fmt::format("{}: a {}x{}x{} image", what, spec.width, spec.height, spec.channels));
}

// OpenEXR allocates each header attribute at the size the file declares before reading it (a
// 348-byte file asked for gigabytes: fuzz_image_reader). Walk the header(s) first and refuse an
// attribute that runs past the end of the file. Layout: magic, version (bit 12: multi-part, then
// headers until an empty one), then per attribute "name\0type\0" and a little-endian int32 size.
void check_exr_header(const std::filesystem::path& path, std::uintmax_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string head(64 * 1024, '\0');  // attributes beyond this are checked by OpenEXR's own reads
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  if (head.size() < 8 || head.compare(0, 4, "\x76\x2f\x31\x01") != 0) return;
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
  std::error_code ec;
  std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  if (ec) file_bytes = 0;
  check_exr_header(path, file_bytes);
  auto check = [&](const ImageHeader& header) {
    check_declared_size(header, static_cast<std::size_t>(file_bytes), sizeof(float), path.string());
  };
  FileImage image;
  const std::string why = codec().decode_file(path.string(), check, image);
  if (!why.empty()) throw InputError(fmt::format("{}: {}", path.string(), why));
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
  // The name only lets the decoder guess the format; the bytes come from the asset.
  std::string name = texture.uri.empty() ? "texture" : texture.uri;
  if (texture.mime_type == "image/png")
    name += ".png";
  else if (texture.mime_type == "image/jpeg")
    name += ".jpg";
  // Per sample at most: one byte decoded, and four RGBA bytes for its pixel.
  auto check = [&](const ImageHeader& header) {
    check_declared_size(header, texture.encoded.size(), 5, what + ": texture");
  };
  Image8 decoded;
  const std::string why =
      codec().decode_memory(name, texture.encoded.data(), texture.encoded.size(), check, decoded);
  if (!why.empty()) throw InputError(fmt::format("{}: texture {}", what, why));
  DecodedImage image;
  image.width = decoded.width;
  image.height = decoded.height;
  image.rgba.resize(static_cast<size_t>(decoded.width) * decoded.height * 4, 255);
  for (size_t p = 0; p < static_cast<size_t>(decoded.width) * decoded.height; ++p) {
    const std::uint8_t* src = &decoded.data[p * decoded.channels];
    std::uint8_t* dst = &image.rgba[p * 4];
    if (decoded.channels >= 3)
      dst[0] = src[0], dst[1] = src[1], dst[2] = src[2];
    else
      dst[0] = dst[1] = dst[2] = src[0];
    if (decoded.channels == 4)
      dst[3] = src[3];
    else if (decoded.channels == 2)
      dst[3] = src[1];
  }
  return image;
}

}  // namespace skinbake
