#include "support/image_read.h"

#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

namespace skinbake::test {

ReadImage read_image(const std::filesystem::path& path, bool as_stored) {
  OIIO::ImageSpec config;
  if (as_stored) config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path.string(), &config);
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ReadImage image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
    throw std::runtime_error("cannot read " + path.string() + ": " + in->geterror());
  return image;
}

std::vector<bool> silhouette(const ReadImage& image, const float background[3]) {
  std::vector<bool> mask(static_cast<size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      bool differs = false;
      for (int c = 0; c < 3; ++c)
        differs = differs || std::abs(image.at(x, y, c) - background[c]) > 2.0f / 255.0f;
      mask[static_cast<size_t>(y) * image.width + x] = differs;
    }
  return mask;
}

}  // namespace skinbake::test
