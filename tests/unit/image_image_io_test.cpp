#include "image/image_io.h"

#include <gtest/gtest.h>

#include "core/error.h"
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

TEST(ImageIo, SamePixelsGiveSameBytes) {
  test::TempDir dir;
  write_image(dir / "a.png", ImageFormat::kPng, flat(0.5f), false);
  write_image(dir / "b.png", ImageFormat::kPng, flat(0.5f), false);
  EXPECT_EQ(test::read_file(dir / "a.png"), test::read_file(dir / "b.png"));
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

}  // namespace
}  // namespace skinbake
