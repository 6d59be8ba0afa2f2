#include "image/image_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "core/error.h"
#include "core/memory_budget.h"
#include "image/image_writer_pool.h"
#include "render/render_sequence.h"
#include "support/image_read.h"
#include "support/temp_dir.h"

namespace skinbake {
namespace {

Image flat(float value, int w = 4, int h = 2) {
  Image image;
  image.width = w;
  image.height = h;
  image.rgba.assign(static_cast<size_t>(w) * h * 4, value);
  for (size_t p = 3; p < image.rgba.size(); p += 4) image.rgba[p] = 1.0f;
  return image;
}

TEST(ImageIo, EightBitFilesAreSrgbAndExrIsLinear) {
  test::TempDir dir;
  write_image(dir / "a.png", ImageFormat::kPng, flat(0.21586f),
              false);  // linear 0.21586 = sRGB 128/255
  write_image(dir / "a.exr", ImageFormat::kExr, flat(0.21586f), false);
  EXPECT_NEAR(test::read_image(dir / "a.png").at(1, 1, 0), 128.0f / 255, 0.6f / 255);
  EXPECT_NEAR(test::read_image(dir / "a.exr").at(1, 1, 0), 0.21586f, 1e-3f);  // half float
  EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.04045f, 1e-5f);
  EXPECT_FLOAT_EQ(linear_to_srgb(1.0f), 1.0f);
}

TEST(ImageIo, TableDrivenSrgbCodesEqualTheTransferFunction) {
  // Every 61st float bit pattern from 0 to 1 (17 M values, each of the 255 steps many times),
  // plus the values around each code's threshold.
  const auto direct = [](float x) {
    return static_cast<int>(std::lround(linear_to_srgb(x) * 255.0f));
  };
  size_t checked = 0, wrong = 0;
  for (std::uint32_t bits = 0; bits <= 0x3f800000u; bits += 61) {
    float x;
    std::memcpy(&x, &bits, sizeof x);
    wrong += linear_to_srgb8(x) != direct(x);
    ++checked;
  }
  for (int v = 0; v < 256; ++v) {
    float x = srgb_to_linear((v + 0.5f) / 255.0f);
    for (int step = 0; step < 64; ++step, x = std::nextafter(x, 0.0f), ++checked)
      wrong += linear_to_srgb8(x) != direct(x);
  }
  EXPECT_EQ(wrong, 0u) << "of " << checked;
  EXPECT_EQ(linear_to_srgb8(-1.0f), 0);
  EXPECT_EQ(linear_to_srgb8(std::nanf("")), 0);
  EXPECT_EQ(linear_to_srgb8(1.0f), 255);
  EXPECT_EQ(linear_to_srgb8(7.0f), 255);
  EXPECT_EQ(linear_to_srgb8(0.21586f), 128);
}

TEST(ImageIo, SamePixelsGiveSameBytes) {
  test::TempDir dir;
  write_image(dir / "a.png", ImageFormat::kPng, flat(0.5f), false);
  write_image(dir / "b.png", ImageFormat::kPng, flat(0.5f), false);
  EXPECT_EQ(test::read_file(dir / "a.png"), test::read_file(dir / "b.png"));
}

// write_image copies a pixel's bytes from its left neighbour when their floats are equal: runs of
// repeats broken by pixels that differ in one channel only, or only in alpha, must each come out
// as their own sRGB codes with straight alpha (PNG and TIFF, both lossless), or composited over
// black with 3 channels.
TEST(ImageIo, EveryPixelIsEncodedOnItsOwnBetweenRepeats) {
  Image image;
  image.width = 29;
  image.height = 3;
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  image.rgba.resize(pixels * 4);
  // The stored (associated) values change one at a time, alpha on its own included.
  float pixel[4] = {0.1f, 0.2f, 0.3f, 1.0f};
  for (size_t p = 0; p < pixels; ++p) {
    if (p % 3 != 0) {  // otherwise the previous pixel again
      const size_t c = p % 4;
      pixel[c] = c == 3 ? (p % 8 < 4   ? 0.5f
                           : p % 8 < 6 ? 1.0f
                                       : 0.0f)
                        : std::fmod(pixel[c] + 0.137f, 0.5f);
    }
    std::copy_n(pixel, 4, &image.rgba[p * 4]);
  }
  test::TempDir dir;
  write_image(dir / "a.png", ImageFormat::kPng, image, false);
  write_image(dir / "a.tif", ImageFormat::kTiff, image, false);
  const test::ReadImage png = test::read_image(dir / "a.png", true);
  const test::ReadImage tif = test::read_image(dir / "a.tif", true);
  ASSERT_EQ(png.channels, 4);
  ASSERT_EQ(tif.channels, 4);
  std::vector<std::uint8_t> rgb(pixels * 3);  // as JPEG and video frames take them
  rgba_to_srgb8(image.rgba.data(), pixels, 3, rgb.data());
  size_t wrong = 0;
  for (size_t p = 0; p < pixels; ++p) {
    const int x = static_cast<int>(p % image.width), y = static_cast<int>(p / image.width);
    const float alpha = image.rgba[p * 4 + 3];
    for (int c = 0; c < 4; ++c) {
      const float linear = image.rgba[p * 4 + c];
      const int expected = c == 3                         ? static_cast<int>(alpha * 255 + 0.5f)
                           : alpha > 0.0f && alpha < 1.0f ? linear_to_srgb8(linear / alpha)
                                                          : linear_to_srgb8(linear);
      wrong += std::lround(png.at(x, y, c) * 255) != expected;
      wrong += std::lround(tif.at(x, y, c) * 255) != expected;
      if (c < 3) wrong += rgb[p * 3 + c] != linear_to_srgb8(linear);  // over black: as stored
    }
  }
  EXPECT_EQ(wrong, 0u);
}

TEST(ImageIo, WriterPoolWritesAndReportsErrors) {
  test::TempDir dir;
  {
    ImageWriterPool pool(2, 2);
    for (int i = 0; i < 8; ++i)
      pool.write(dir / ("f" + std::to_string(i) + ".png"), ImageFormat::kPng, flat(0.1f * i),
                 false);
    pool.finish();
  }
  for (int i = 0; i < 8; ++i)
    EXPECT_TRUE(std::filesystem::exists(dir / ("f" + std::to_string(i) + ".png")));
  ImageWriterPool pool(2, 2);
  pool.write(dir / "missing/dir/x.png", ImageFormat::kPng, flat(0.5f), false);
  EXPECT_THROW(pool.finish(), OutputError);
}

TEST(ImageIo, FrameFileNames) {
  EXPECT_EQ(frame_file_name("frame_%04d", 7, ImageFormat::kPng), "frame_0007.png");
  EXPECT_EQ(frame_file_name("shot%d_x", 12, ImageFormat::kExr), "shot12_x.exr");
  EXPECT_EQ(frame_file_name("%05d", 3, ImageFormat::kJpeg), "00003.jpg");
  EXPECT_EQ(frame_file_name("plain", 3, ImageFormat::kTiff), "plain_0003.tif");
}

// A PNG whose IHDR declares width x height RGBA8, with one IDAT chunk of `idat` bytes (valid
// chunk CRCs, so that the reader gets as far as the declared size).
std::string png_declaring(std::uint32_t width, std::uint32_t height, const std::string& idat) {
  auto be32 = [](std::uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
  };
  auto chunk = [&](const std::string& type_and_data) {
    std::uint32_t crc = 0xffffffffu;
    for (unsigned char c : type_and_data) {
      crc ^= c;
      for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return be32(std::uint32_t(type_and_data.size() - 4)) + type_and_data + be32(~crc);
  };
  return std::string("\x89PNG\r\n\x1a\n", 8) +
         chunk("IHDR" + be32(width) + be32(height) + std::string("\x08\x06\0\0\0", 5)) +
         chunk("IDAT" + idat);
}

TEST(ImageIo, PngDeclaringMoreThanItsBytesCanInflateToIsRefusedBeforeDecoding) {
  test::TempDir dir;
  const auto path = dir / "huge.png";
  // 16000 x 16000 x 4 bytes is within kMaxImageSize but needs at least 992 kB of deflate data.
  std::ofstream(path, std::ios::binary) << png_declaring(16000, 16000, std::string(200, '\0'));
  try {
    read_image_file(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("declares a 16000x16000x4 PNG image, which 245 bytes "
                                         "cannot hold"),
              std::string::npos)
        << e.what();
  }
}

TEST(ImageIo, ExrAttributePastTheEndOfTheFileIsRefusedBeforeOpenExrAllocatesIt) {
  test::TempDir dir;
  const auto path = dir / "frame.exr";
  write_image(path, ImageFormat::kExr, flat(0.5f), false);
  ASSERT_NO_THROW(read_image_file(path));
  std::string bytes = test::read_file(path);
  const std::string key("channels\0chlist\0", 16);
  const size_t at = bytes.find(key);
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at + key.size(), 4, std::string("\xff\xff\xff\x7f", 4));  // 2 GiB of channels
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  try {
    read_image_file(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "EXR attribute 'channels' declares 2147483647 bytes, past the end of the file"),
              std::string::npos)
        << e.what();
  }
}

TEST(ImageIo, ImageBeyondTheMemoryBudgetIsRefusedBeforeDecoding) {
  test::TempDir dir;
  const auto path = dir / "big.png";
  write_image(path, ImageFormat::kPng, flat(0.5f, 4096, 2048), false);  // flat: deflates well
  ASSERT_NO_THROW(read_image_file(path));
  set_memory_budget(std::size_t(64) << 20);  // the floats need 128 MiB
  try {
    read_image_file(path);
    set_memory_budget(0);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    set_memory_budget(0);
    EXPECT_NE(std::string(e.what()).find("needs 128 MiB, beyond the memory budget of 64 MiB"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace skinbake
