#include "cache/flat_cache.h"

#include <stdexcept>

#include "cache/byte_order.h"

namespace skinbake {

FlatCacheWriter::FlatCacheWriter(const std::filesystem::path& path, const std::string& header,
                                 int frame_count, bool big_endian)
    : file_(path), frame_count_(frame_count), big_endian_(big_endian) {
  file_.write(header);
}

void FlatCacheWriter::write_frame(std::span<const glm::vec3> points) {
  buffer_.clear();
  for (const glm::vec3& p : points)
    for (int c = 0; c < 3; ++c) put_f32(buffer_, p[c], big_endian_);
  file_.write(buffer_);
  ++written_;
}

void FlatCacheWriter::finish() {
  if (written_ != frame_count_)
    throw std::logic_error(file_.path().string() + ": frame count differs from its header");
  file_.commit();
}

}  // namespace skinbake
