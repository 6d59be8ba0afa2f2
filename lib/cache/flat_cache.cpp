#include "cache/flat_cache.h"

#include <bit>
#include <stdexcept>

#include "cache/atomic_file.h"
#include "cache/byte_order.h"

namespace skinbake {
namespace {

class FlatCacheWriter : public CacheWriter {
 public:
  FlatCacheWriter(const std::filesystem::path& path, const std::string& header, int frame_count,
                  bool big_endian)
      : file_(path), frame_count_(frame_count), big_endian_(big_endian) {
    file_.write(header);
  }
  void write_frame(int, double, std::span<const glm::vec3> points,
                   std::span<const glm::vec3>) override {
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "glm::vec3 is three packed floats");
    const auto* floats = reinterpret_cast<const float*>(points.data());
    if (big_endian_ == (std::endian::native == std::endian::big)) {
      file_.write(floats, 4 * 3 * points.size());  // already in the file's byte order
    } else {
      buffer_.clear();
      put_f32s(buffer_, floats, 3 * points.size(), big_endian_);
      file_.write(buffer_);
    }
    ++written_;
  }
  void finish() override {
    if (written_ != frame_count_)
      throw std::logic_error(file_.path().string() + ": frame count differs from its header");
    file_.commit();
  }

 private:
  AtomicFile file_;
  int frame_count_ = 0, written_ = 0;
  bool big_endian_ = false;
  std::string buffer_;
};

}  // namespace

std::unique_ptr<CacheWriter> open_flat_cache_writer(const std::filesystem::path& path,
                                                    const std::string& header, int frame_count,
                                                    bool big_endian) {
  return std::make_unique<FlatCacheWriter>(path, header, frame_count, big_endian);
}

}  // namespace skinbake
