// MDD (LightWave / Blender / Houdini), big-endian: int32 frames, int32 points,
// float32 times[frames] in seconds, then frames x points x xyz.
#include <stdexcept>

#include "cache/atomic_file.h"
#include "cache/byte_order.h"
#include "cache/cache_writers.h"

namespace skinbake {
namespace {

class MddWriter : public CacheWriter {
 public:
  MddWriter(const std::filesystem::path& path, const CacheLayout& layout)
      : file_(path), layout_(layout) {
    std::string header;
    put_i32(header, layout.frame_count, true);
    put_i32(header, static_cast<std::int32_t>(layout.vertices), true);
    for (int k = 0; k < layout.frame_count; ++k)
      put_f32(header, static_cast<float>((layout.first_frame + k) / layout.fps), true);
    file_.write(header);
  }
  void write_frame(int, double, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3>) override {
    buffer_.clear();
    for (const glm::vec3& p : positions)
      for (int c = 0; c < 3; ++c) put_f32(buffer_, p[c], true);
    file_.write(buffer_);
    ++written_;
  }
  void finish() override {
    if (written_ != layout_.frame_count)
      throw std::logic_error("MDD: frame count differs from the header");
    file_.commit();
  }

 private:
  AtomicFile file_;
  CacheLayout layout_;
  std::string buffer_;
  int written_ = 0;
};

}  // namespace

std::unique_ptr<CacheWriter> open_mdd_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout) {
  return std::make_unique<MddWriter>(path, layout);
}

}  // namespace skinbake
