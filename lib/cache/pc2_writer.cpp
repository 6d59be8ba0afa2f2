// Point Cache 2 (Blender's Mesh Cache modifier, 3ds Max, Houdini), little-endian:
// char[12] "POINTCACHE2\0", int32 version 1, int32 points, float32 start frame,
// float32 sample rate (1 = one sample per frame), int32 samples; then samples x points x xyz.
#include <stdexcept>

#include "cache/atomic_file.h"
#include "cache/byte_order.h"
#include "cache/cache_writers.h"

namespace skinbake {
namespace {

class Pc2Writer : public CacheWriter {
 public:
  Pc2Writer(const std::filesystem::path& path, const CacheLayout& layout)
      : file_(path), layout_(layout) {
    std::string header("POINTCACHE2\0", 12);
    put_i32(header, 1, false);
    put_i32(header, static_cast<std::int32_t>(layout.vertices), false);
    put_f32(header, static_cast<float>(layout.first_frame), false);
    put_f32(header, 1.0f, false);
    put_i32(header, layout.frame_count, false);
    file_.write(header);
  }
  void write_frame(int, double, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3>) override {
    buffer_.clear();
    for (const glm::vec3& p : positions)
      for (int c = 0; c < 3; ++c) put_f32(buffer_, p[c], false);
    file_.write(buffer_);
    ++written_;
  }
  void finish() override {
    if (written_ != layout_.frame_count)
      throw std::logic_error("PC2: frame count differs from the header");
    file_.commit();
  }

 private:
  AtomicFile file_;
  CacheLayout layout_;
  std::string buffer_;
  int written_ = 0;
};

}  // namespace

std::unique_ptr<CacheWriter> open_pc2_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout) {
  return std::make_unique<Pc2Writer>(path, layout);
}

}  // namespace skinbake
