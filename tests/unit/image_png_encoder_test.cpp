// The PNG encoder (lib/image/png_encoder.cpp), driven through the image codec module as
// image_io.cpp drives it, and checked by an independent decoder: OpenImageIO's PNG reader
// (libpng, which verifies every chunk's CRC and zlib's Adler-32 of the rows).

#include <gtest/gtest.h>
#include <zlib.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "image/image_codec.h"
#include "image/image_io.h"
#include "import/load_scene.h"
#include "render/render_sequence.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

struct Chunk {
  std::string type;
  std::size_t size = 0;
  bool crc_ok = false;
};

std::uint32_t get32(const unsigned char* p) {
  return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}

// The file's chunks in order; fails the test when the signature or a length is wrong.
std::vector<Chunk> chunks_of(const std::vector<unsigned char>& png) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<Chunk> chunks;
  EXPECT_TRUE(png.size() >= 8 && std::equal(kSignature, kSignature + 8, png.begin()));
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    Chunk chunk;
    chunk.size = get32(&png[at]);
    if (at + 12 + chunk.size > png.size()) break;
    chunk.type.assign(reinterpret_cast<const char*>(&png[at + 4]), 4);
    const uLong crc = crc32_z(0, &png[at + 4], 4 + chunk.size);
    chunk.crc_ok = crc == get32(&png[at + 8 + chunk.size]);
    chunks.push_back(chunk);
    at += 12 + chunk.size;
  }
  EXPECT_EQ(at, png.size()) << "bytes after the last whole chunk";
  return chunks;
}

std::vector<unsigned char> encode(const EncodeInput& input) {
  std::vector<unsigned char> png;
  const std::string why = image_codec().encode("x.png", input, "", png);
  EXPECT_EQ(why, "");
  return png;
}

EncodeInput colour_input(int w, int h, int channels, const std::vector<std::uint8_t>& bytes,
                         int level) {
  EncodeInput input;
  input.format = ImageFormat::kPng;
  input.width = w, input.height = h, input.channels = channels;
  input.bytes = bytes.data();
  input.png_compression = level;
  return input;
}

// A rendered frame's kind of content: a flat background with a noisy, shaded shape in it.
std::vector<std::uint8_t> frame_like(int w, int h, int channels, unsigned seed) {
  std::mt19937 random(seed);
  std::vector<std::uint8_t> bytes(std::size_t(w) * h * channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        const bool inside = (x - w / 2) * (x - w / 2) + (y - h / 2) * (y - h / 2) < w * h / 9;
        bytes[(std::size_t(y) * w + x) * channels + c] =
            inside ? std::uint8_t(x * 3 + y * 5 + c * 40 + random() % 7)
                   : std::uint8_t(c == 3 ? 255 : 118);
      }
  return bytes;
}

template <typename T>
std::vector<T> decode(const std::vector<unsigned char>& png, OIIO::TypeDesc type, int& channels,
                      std::string* colour_space = nullptr) {
  OIIO::Filesystem::IOMemReader reader(png.data(), png.size());
  // As stored: OpenImageIO would otherwise multiply colour by the (straight) alpha.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  // With a configuration, OpenImageIO 2.4 takes the proxy from it, not from the argument.
  OIIO::Filesystem::IOProxy* proxy = &reader;
  config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  auto in = OIIO::ImageInput::open("x.png", &config);
  if (!in) {
    ADD_FAILURE() << "OpenImageIO cannot open it: " << OIIO::geterror();
    return {};
  }
  const OIIO::ImageSpec& spec = in->spec();
  channels = spec.nchannels;
  if (colour_space) *colour_space = spec.get_string_attribute("oiio:ColorSpace");
  std::vector<T> samples(std::size_t(spec.width) * spec.height * spec.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, type, samples.data())) << in->geterror();
  return samples;
}

TEST(PngEncoder, EveryLevelAndChannelCountDecodesToTheSameBytes) {
  for (int channels = 1; channels <= 4; ++channels)
    for (int level = 0; level <= 9; ++level) {
      SCOPED_TRACE(testing::Message() << channels << " channels, level " << level);
      const auto bytes = frame_like(37, 23, channels, 7 * level + channels);
      const auto png = encode(colour_input(37, 23, channels, bytes, level));
      int decoded_channels = 0;
      std::string colour_space;
      EXPECT_EQ(decode<std::uint8_t>(png, OIIO::TypeDesc::UINT8, decoded_channels, &colour_space),
                bytes);
      EXPECT_EQ(decoded_channels, channels);
      EXPECT_EQ(colour_space, "sRGB");
    }
}

TEST(PngEncoder, ColourImagesCarrySrgbAndEveryChunkItsCrc) {
  const auto bytes = frame_like(64, 48, 4, 1);
  const auto chunks = chunks_of(encode(colour_input(64, 48, 4, bytes, 2)));
  ASSERT_GE(chunks.size(), 6u);
  std::vector<std::string> types;
  for (const Chunk& chunk : chunks) {
    EXPECT_TRUE(chunk.crc_ok) << chunk.type;
    types.push_back(chunk.type);
  }
  EXPECT_EQ(types.front(), "IHDR");
  EXPECT_EQ(chunks.front().size, 13u);
  EXPECT_EQ(types[1], "sRGB");
  EXPECT_EQ(types[2], "gAMA");
  EXPECT_EQ(types[3], "cHRM");
  EXPECT_EQ(types.back(), "IEND");
}

TEST(PngEncoder, DataImagesAreSixteenBitWithoutAColourSpace) {
  std::mt19937 random(3);
  for (int channels = 1; channels <= 4; ++channels)
    for (int level : {0, 1, 2, 9}) {
      SCOPED_TRACE(testing::Message() << channels << " channels, level " << level);
      std::vector<std::uint16_t> words(std::size_t(19) * 11 * channels);
      for (std::uint16_t& w : words) w = std::uint16_t(random());
      words[0] = 0x0102;  // byte order: a big-endian file reads 258, a little-endian one 513
      EncodeInput input;
      input.format = ImageFormat::kPng;
      input.width = 19, input.height = 11, input.channels = channels;
      input.data = EncodeInput::Data::kUint16;
      input.words = words.data();
      input.png_compression = level;
      const auto png = encode(input);
      int decoded_channels = 0;
      EXPECT_EQ(decode<std::uint16_t>(png, OIIO::TypeDesc::UINT16, decoded_channels), words);
      EXPECT_EQ(decoded_channels, channels);
      // (OpenImageIO reports any PNG without a gAMA chunk as sRGB: the chunks tell.)
      for (const Chunk& chunk : chunks_of(png))
        EXPECT_TRUE(chunk.type == "IHDR" || chunk.type == "IDAT" || chunk.type == "IEND")
            << chunk.type;
    }
}

TEST(PngEncoder, LargeIncompressibleImagesSpanManyIdatChunks) {
  // 600 × 600 RGBA noise deflates to more than its 1.4 MB: several 256 KiB chunks, consecutive.
  std::mt19937 random(5);
  std::vector<std::uint8_t> bytes(std::size_t(600) * 600 * 4);
  for (std::uint8_t& b : bytes) b = std::uint8_t(random());
  for (int level : {1, 2, 3, 6}) {
    SCOPED_TRACE(testing::Message() << "level " << level);
    const auto png = encode(colour_input(600, 600, 4, bytes, level));
    int idat = 0, last_idat = -1, index = 0;
    for (const Chunk& chunk : chunks_of(png)) {
      if (chunk.type == "IDAT") {
        if (last_idat >= 0) {
          EXPECT_EQ(last_idat, index - 1) << "IDAT chunks must follow each other";
        }
        EXPECT_LE(chunk.size, 256u * 1024);
        EXPECT_TRUE(chunk.crc_ok);
        ++idat, last_idat = index;
      }
      ++index;
    }
    EXPECT_GE(idat, 6);
    int channels = 0;
    EXPECT_EQ(decode<std::uint8_t>(png, OIIO::TypeDesc::UINT8, channels), bytes);
  }
}

TEST(PngEncoder, RowsWiderThanABatchAndTallThinImages) {
  for (auto [w, h] : {std::pair{20000, 3}, std::pair{1, 3000}, std::pair{1, 1}}) {
    SCOPED_TRACE(testing::Message() << w << "x" << h);
    const auto bytes = frame_like(w, h, 4, unsigned(w + h));
    for (int level : {0, 1, 2, 7}) {
      int channels = 0;
      EXPECT_EQ(decode<std::uint8_t>(encode(colour_input(w, h, 4, bytes, level)),
                                     OIIO::TypeDesc::UINT8, channels),
                bytes);
    }
  }
}

TEST(PngEncoder, LevelsAboveZeroCompressAndRepeatByteForByte) {
  const auto bytes = frame_like(256, 256, 4, 9);
  const auto stored = encode(colour_input(256, 256, 4, bytes, 0));
  EXPECT_GT(stored.size(), bytes.size());  // level 0: the rows as they are, plus framing
  for (int level = 1; level <= 9; ++level) {
    SCOPED_TRACE(testing::Message() << "level " << level);
    const auto png = encode(colour_input(256, 256, 4, bytes, level));
    EXPECT_LT(png.size(), stored.size() / 2);
    EXPECT_EQ(encode(colour_input(256, 256, 4, bytes, level)), png);
  }
}

// igzip's levels 1 and 2 hash the address of their state into the match search (png_encoder.cpp
// says where), so the same rows deflated to other bytes as the heap moved under them: frames of a
// shard differed from one process's. Only real frames showed it (synthetic ones, even upscaled
// renders, did not), so these are the tube example drawn at 1024², the frames that had differed.
// Before each encode the heap grows by a block of another size, so the encoder's state lies at
// another address; at every level every frame must give the same bytes every time. (With igzip's
// level 1 in place of level 0, this test saw differing frames.)
TEST(PngEncoder, SameBytesWhereverTheEncoderLies) {
  Diagnostics diagnostics;
  const Scene scene =
      load_scene((test::source_dir() / "examples/tube/tube.gltf").string(), diagnostics);
  test::TempDir dir;
  RenderSequenceOptions options;
  options.frames = "50-57";
  options.output_dir = dir.path();
  options.settings.width = options.settings.height = 1024;
  ASSERT_EQ(render_sequence(scene, options, diagnostics).rendered, 8);
  std::mt19937 random(13);
  std::vector<std::vector<char>> spacers;
  for (int frame = 50; frame <= 57; ++frame) {
    const auto file = dir.path() / fmt::format("frame_{:04d}.png", frame);
    const std::string written = test::read_file(file);
    const std::vector<unsigned char> png(written.begin(), written.end());
    int channels = 0;
    const auto bytes = decode<std::uint8_t>(png, OIIO::TypeDesc::UINT8, channels);
    ASSERT_EQ(channels, 4);
    for (int level : {1, 2}) {
      SCOPED_TRACE(testing::Message() << "frame " << frame << ", level " << level);
      const auto first = encode(colour_input(1024, 1024, 4, bytes, level));
      if (level == kDefaultPngCompression) {
        EXPECT_EQ(first, png) << "as render_sequence wrote it";
      }
      int differing = 0;
      for (int i = 0; i < (level == 1 ? 60 : 2); ++i) {
        spacers.emplace_back(16 * 1024 + random() % (112 * 1024));
        if (encode(colour_input(1024, 1024, 4, bytes, level)) != first) ++differing;
      }
      EXPECT_EQ(differing, 0);
    }
  }
}

TEST(PngEncoder, RefusesWhatPngCannotStore) {
  std::vector<std::uint8_t> bytes(5 * 4 * 4, 0);
  std::vector<unsigned char> png;
  EncodeInput input = colour_input(4, 4, 5, bytes, 2);
  EXPECT_EQ(image_codec().encode("x.png", input, "", png), "PNG stores 1 to 4 channels, not 5");
  input = colour_input(4, 4, 4, bytes, 10);
  EXPECT_EQ(image_codec().encode("x.png", input, "", png), "PNG compression level 10 is not 0-9");
  input = colour_input(4, 4, 4, bytes, 2);
  input.data = EncodeInput::Data::kHalf;
  EXPECT_EQ(image_codec().encode("x.png", input, "", png), "PNG stores integer samples only");
  input = colour_input(4, 4, 4, bytes, 2);
  input.bytes = nullptr;
  EXPECT_EQ(image_codec().encode("x.png", input, "", png),
            "the PNG encoder needs either 8-bit or 16-bit samples");
}

}  // namespace
}  // namespace skinbake
