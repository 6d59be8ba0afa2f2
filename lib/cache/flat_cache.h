// The layout PC2, MDD and NPY share: a header, then every frame's points as float32 xyz in one
// byte order. One writer serves all three; each format only builds its header.
#pragma once

#include <string>

#include "cache/atomic_file.h"
#include "cache/cache_writer.h"

namespace skinbake {

class FlatCacheWriter {
 public:
  // Writes `header` to `path` (atomically, see AtomicFile); frames follow in `big_endian` order.
  FlatCacheWriter(const std::filesystem::path& path, const std::string& header, int frame_count,
                  bool big_endian);
  void write_frame(std::span<const glm::vec3> points);
  // Checks that frame_count frames were written, then renames the file into place.
  void finish();

 private:
  AtomicFile file_;
  int frame_count_ = 0, written_ = 0;
  bool big_endian_ = false;
  std::string buffer_;
};

}  // namespace skinbake
