// `skinbake merge`: combines the outputs of N shards (jobs/shard.h) into what one process doing
// every frame writes, byte for byte: manifest.json for image and OBJ sequences (the frames are
// already in place), the single cache for PC2, MDD and NPY. Nothing is written unless the parts
// come from the same asset and options and cover the selection exactly once.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace skinbake {

struct MergeReport {
  std::filesystem::path written;  // the merged cache, or the merged manifest.json
  int shards = 0, frames = 0;
};

// `output`: a render/weights folder (or its manifest.json), or a cache path (.pc2, .mdd, .npy,
// .obj). `parts`: shard manifests or shard caches, or folders to take every shard of `output`
// from. Throws InputError (exit 2) naming missing, repeated or mismatched shards, OutputError
// when the result cannot be written.
MergeReport merge_shards(const std::filesystem::path& output,
                         const std::vector<std::filesystem::path>& parts);

}  // namespace skinbake
