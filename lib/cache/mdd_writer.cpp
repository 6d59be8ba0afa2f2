// MDD (LightWave / Blender / Houdini), big-endian: int32 frames, int32 points,
// float32 times[frames] in seconds, then frames x points x xyz.
#include "cache/byte_order.h"
#include "cache/cache_writers.h"
#include "cache/flat_cache.h"

namespace skinbake {
namespace {

class MddWriter : public CacheWriter {
 public:
  MddWriter(const std::filesystem::path& path, const CacheLayout& layout)
      : cache_(path, header(layout), layout.frame_count, /*big_endian=*/true) {}
  void write_frame(int, double, std::span<const glm::vec3> positions,
                   std::span<const glm::vec3>) override {
    cache_.write_frame(positions);
  }
  void finish() override { cache_.finish(); }

 private:
  static std::string header(const CacheLayout& layout) {
    std::string header;
    put_i32(header, layout.frame_count, true);
    put_i32(header, static_cast<std::int32_t>(layout.vertices), true);
    for (int k = 0; k < layout.frame_count; ++k)
      put_f32(header, static_cast<float>((layout.first_frame + k) / layout.fps), true);
    return header;
  }
  FlatCacheWriter cache_;
};

}  // namespace

std::unique_ptr<CacheWriter> open_mdd_writer(const std::filesystem::path& path,
                                             const CacheLayout& layout) {
  return std::make_unique<MddWriter>(path, layout);
}

}  // namespace skinbake
