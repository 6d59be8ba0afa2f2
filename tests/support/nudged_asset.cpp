#include "support/nudged_asset.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <glm/gtc/quaternion.hpp>

#include "support/test_paths.h"

namespace skinbake::test {

void write_nudged_tube(const std::string& path, const std::string& joint, float degrees) {
  tinygltf::Model model;
  tinygltf::TinyGLTF io;
  std::string err, warn;
  ASSERT_TRUE(io.LoadASCIIFromFile(&model, &err, &warn,
                                   (source_dir() / "examples/tube/tube.gltf").string()))
      << err;
  const glm::quat nudge = glm::angleAxis(glm::radians(degrees), glm::vec3(0, 0, 1));
  int changed = 0;
  for (const auto& channel : model.animations[0].channels) {
    if (model.nodes[channel.target_node].name != joint || channel.target_path != "rotation")
      continue;
    const tinygltf::Accessor& accessor =
        model.accessors[model.animations[0].samplers[channel.sampler].output];
    const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
    float* q = reinterpret_cast<float*>(model.buffers[view.buffer].data.data() + view.byteOffset +
                                        accessor.byteOffset);
    for (size_t k = 0; k < accessor.count; ++k, q += 4) {
      const glm::quat turned = nudge * glm::quat(q[3], q[0], q[1], q[2]);
      q[0] = turned.x, q[1] = turned.y, q[2] = turned.z, q[3] = turned.w;
      ++changed;
    }
  }
  ASSERT_GT(changed, 0) << joint << " has no rotation keys";
  ASSERT_TRUE(io.WriteGltfSceneToFile(&model, path, true, true, true, false));
}

}  // namespace skinbake::test
