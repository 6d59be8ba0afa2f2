// GPU skinning against the CPU reference, on both offscreen backends (EGL surfaceless and
// OSMesa; CI has both through Mesa llvmpipe): every frame of every clip of every shared asset,
// the example and the hand-written rigs. Positions must agree within 1e-5 of the frame's
// bounding-box diagonal; unit normals within 1e-5.
#include "skin/gpu_skinner.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "anim/frame_range.h"
#include "gl/gl_context.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/broken_assets.h"
#include "support/checked_frames.h"
#include "support/gltf_json.h"
#include "support/morph_assets.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

std::vector<std::string> assets() {
  std::vector<std::string> files = {(test::source_dir() / "examples/tube/tube.gltf").string(),
                                    test::collada_rig().string()};
  for (const auto& f : test::loadable_shared_assets()) files.push_back(f.string());
  return files;
}

struct Worst {
  double position = 0.0, normal = 0.0;
};

// Compares every frame of every clip (or the rest pose) of `scene`, all meshes (every fourth under
// the sanitizer: test::checked_frames).
Worst compare(const Scene& scene, SkinningMethod method = SkinningMethod::kLinear) {
  std::vector<int> meshes;
  for (size_t m = 0; m < scene.meshes.size(); ++m) meshes.push_back(static_cast<int>(m));
  GpuSkinner gpu(scene, meshes, method);
  Worst worst;
  std::vector<glm::vec3> positions, normals;
  auto check = [&](const Pose& pose) {
    gpu.submit(pose);
    gpu.retrieve(positions, normals);
    const auto cpu = cpu_pose_meshes(scene, pose, method);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& mesh : cpu)
      for (const auto& p : mesh.positions)
        lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
    const double diagonal = std::max(glm::length(hi - lo), 1e-9);
    size_t v = 0;
    for (const auto& mesh : cpu) {
      for (size_t i = 0; i < mesh.positions.size(); ++i, ++v) {
        worst.position = std::max(
            worst.position,
            glm::length(glm::dvec3(positions[v]) - glm::dvec3(mesh.positions[i])) / diagonal);
        if (!mesh.normals.empty())
          worst.normal = std::max(worst.normal, double(glm::length(normals[v] - mesh.normals[i])));
      }
    }
  };
  if (scene.clips.empty()) check(rest_pose(scene));
  for (const Clip& clip : scene.clips) {
    const FrameRange range = frame_range(clip.duration, 30.0, "");
    for (int f : test::checked_frames(range)) check(sample_clip(scene, clip, range.time(f)));
  }
  return worst;
}

class GpuSkinnerTest : public testing::TestWithParam<GlBackend> {};

TEST_P(GpuSkinnerTest, MatchesTheCpuReferenceOnEveryAssetAndFrame) {
  const auto context = create_gl_context(GlOptions{GetParam(), -1});
  for (const std::string& file : assets()) {
    SCOPED_TRACE(file);
    Diagnostics diagnostics;
    const Scene scene = load_scene(file, diagnostics);
    const Worst worst = compare(scene);
    EXPECT_LE(worst.position, 1e-5);
    EXPECT_LE(worst.normal, 1e-5);
  }
}

TEST_P(GpuSkinnerTest, ThousandAndTwentyFourJointsAndEightInfluences) {
  // A chain of 1,024 joints, each 1 cm above its parent and turned a little; one vertex per
  // joint, plus vertices with 8 influences spread over the whole chain.
  const auto context = create_gl_context(GlOptions{GetParam(), -1});
  Scene scene;
  scene.source = "generated";
  constexpr int kJoints = 1024;
  Skin skin;
  for (int j = 0; j < kJoints; ++j) {
    Node node;
    node.name = "j" + std::to_string(j);
    node.parent = j - 1;
    node.rest.translation = glm::vec3(0, j ? 0.01f : 0.0f, 0);
    if (j > 0) scene.nodes[j - 1].children.push_back(j);
    scene.nodes.push_back(node);
    skin.joints.push_back(j);
    skin.inverse_bind.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(0, -0.01f * j, 0)));
  }
  scene.skins.push_back(skin);
  Mesh mesh;
  mesh.skin = 0;
  for (int j = 0; j < kJoints; ++j) {
    mesh.positions.emplace_back(0.1f, 0.01f * j, 0);
    mesh.normals.emplace_back(1, 0, 0);
    mesh.joints.push_back({static_cast<std::uint16_t>(j)});
    mesh.weights.push_back({1.0f});
  }
  for (int v = 0; v < 16; ++v) {
    mesh.positions.emplace_back(0.05f * v, 5.0f, 0.2f);
    mesh.normals.emplace_back(0, 0, 1);
    std::array<std::uint16_t, kMaxInfluences> joints{};
    std::array<float, kMaxInfluences> weights{};
    for (int i = 0; i < kMaxInfluences; ++i) {
      joints[i] = static_cast<std::uint16_t>((v * 61 + i * 127) % kJoints);
      weights[i] = 1.0f + i;  // unnormalized on purpose
    }
    mesh.joints.push_back(joints);
    mesh.weights.push_back(weights);
  }
  scene.meshes.push_back(mesh);
  Clip clip;
  for (int j = 0; j < kJoints; j += 7) {
    Channel c;
    c.node = j;
    c.path = ChannelPath::kRotation;
    c.times = {0.0f, 1.0f};
    const glm::quat q = glm::angleAxis(0.002f * (j % 13), glm::normalize(glm::vec3(1, 0.3f, 0.2f)));
    c.values = {glm::vec4(0, 0, 0, 1), glm::vec4(q.x, q.y, q.z, q.w)};
    clip.channels.push_back(c);
  }
  clip.duration = 1.0f;
  scene.clips.push_back(clip);
  validate_scene(scene);
  const Worst worst = compare(scene);
  EXPECT_LE(worst.position, 1e-5);
  EXPECT_LE(worst.normal, 1e-5);
}

TEST_P(GpuSkinnerTest, MorphTargetsMatchTheCpuReference) {
  // The hand-built morph files (their values are checked by hand in skin_morph_test.cpp), under
  // both skinning methods; the shared RobotExpressive is among assets() above.
  const auto context = create_gl_context(GlOptions{GetParam(), -1});
  test::TempDir dir;
  std::vector<std::filesystem::path> files;
  for (const char* interpolation : {"STEP", "LINEAR", "CUBICSPLINE"}) {
    files.push_back(dir / fmt::format("triangle_{}.gltf", interpolation));
    test::write_morph_triangle(files.back(), interpolation, {});
  }
  files.push_back(dir / "morph_skin.gltf");
  test::write_morph_skin(files.back());
  files.push_back(dir / "sparse.gltf");
  test::write_sparse_morph(files.back());
  files.push_back(dir / "many.gltf");
  test::write_many_targets(files.back(), 128);
  for (const auto& file : files)
    for (SkinningMethod method : {SkinningMethod::kLinear, SkinningMethod::kDualQuaternion}) {
      SCOPED_TRACE(file.string() + " " + skinning_method_name(method));
      Diagnostics diagnostics;
      const Scene scene = load_scene(file.string(), diagnostics);
      const Worst worst = compare(scene, method);
      EXPECT_LE(worst.position, 1e-5);
      EXPECT_LE(worst.normal, 1e-5);
    }
}

TEST_P(GpuSkinnerTest, DualQuaternionMatchesTheCpuReferenceOnEveryAssetAndFrame) {
  const auto context = create_gl_context(GlOptions{GetParam(), -1});
  for (const std::string& file : assets()) {
    SCOPED_TRACE(file);
    Diagnostics diagnostics;
    const Scene scene = load_scene(file, diagnostics);
    const Worst worst = compare(scene, SkinningMethod::kDualQuaternion);
    EXPECT_LE(worst.position, 1e-5);
    EXPECT_LE(worst.normal, 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, GpuSkinnerTest,
                         testing::Values(GlBackend::kEgl, GlBackend::kOsmesa),
                         [](const auto& info) {
                           return info.param == GlBackend::kEgl ? "Egl" : "Osmesa";
                         });

}  // namespace
}  // namespace skinbake
