// Reading vertex caches back (PC2, MDD, NPY float32 (frames, points, 3), one OBJ's v lines), for
// comparisons. Throws InputError naming the file when it is not what its extension says.
#pragma once

#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

namespace skinbake {

struct CacheData {
  int points = 0;
  std::vector<std::vector<glm::vec3>> frames;
};

CacheData read_cache(const std::filesystem::path& path);

}  // namespace skinbake
