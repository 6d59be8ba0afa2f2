// The layout PC2, MDD and NPY share: a header, then every frame's points as float32 xyz in one
// byte order. One writer serves all three; each format only builds its header.
#pragma once

#include <memory>
#include <string>

#include "cache/cache_writer.h"

namespace skinbake {

// A CacheWriter that writes `header` to `path` (atomically: temporary name, renamed by finish()),
// then each frame's positions in `big_endian` order; finish() checks that `frame_count` frames
// came. Normals passed to write_frame() are ignored (NPY writes them through a second writer).
std::unique_ptr<CacheWriter> open_flat_cache_writer(const std::filesystem::path& path,
                                                    const std::string& header, int frame_count,
                                                    bool big_endian);

}  // namespace skinbake
