// glTF and GLB through the importer the CLI uses (load_scene, with scene validation), then one
// CPU-skinned pose of the first clip, so that what import accepted is also safe to evaluate.
#include "anim/sampler.h"
#include "core/error.h"
#include "fuzz_input.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::string(reinterpret_cast<const char*>(data), 4) == "glTF";
  const auto path = skinbake::fuzz::input_file(glb ? ".glb" : ".gltf", data, size);
  try {
    skinbake::Diagnostics diagnostics;
    const skinbake::Scene scene = skinbake::load_scene(path.string(), diagnostics);
    const skinbake::Pose pose = scene.clips.empty()
                                    ? skinbake::rest_pose(scene)
                                    : skinbake::sample_clip(scene, scene.clips[0], 0.5);
    skinbake::cpu_pose_meshes(scene, pose);
  } catch (const skinbake::Error&) {
  }
  return 0;
}
