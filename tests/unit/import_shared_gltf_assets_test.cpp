// Every third-party glTF in ../shared/assets/gltf loads, matches counts read independently from
// its JSON, and CPU-skins every frame of every clip to finite vertices within a sane bound.
#include <cmath>

#include <gtest/gtest.h>

#include "anim/frame_range.h"
#include "anim/sampler.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/checked_frames.h"
#include "support/gltf_json.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

struct Bounds {
  glm::dvec3 lo{1e300}, hi{-1e300};
  void add(const glm::vec3& p) {
    lo = glm::min(lo, glm::dvec3(p)), hi = glm::max(hi, glm::dvec3(p));
  }
  double diagonal() const { return glm::length(hi - lo); }
};

TEST(SharedGltfAssets, LoadMatchCountsAndSkinEveryFrame) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const auto files = test::gltf_files_under(test::shared_assets() / "gltf");
  ASSERT_GE(files.size(), 12u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    Diagnostics diagnostics;
    const Scene scene = load_scene(file.string(), diagnostics);
    const test::GltfCounts counts = test::count_gltf(test::read_gltf_json(file));

    size_t vertices = 0;
    for (const Mesh& mesh : scene.meshes) vertices += mesh.positions.size();
    EXPECT_EQ(scene.meshes.size(), counts.primitives);
    EXPECT_EQ(vertices, counts.vertices);
    ASSERT_EQ(scene.skins.size(), counts.skin_joints.size());
    for (size_t s = 0; s < scene.skins.size(); ++s)
      EXPECT_EQ(scene.skins[s].joints.size(), counts.skin_joints[s]);
    EXPECT_EQ(scene.clips.size(), counts.animations);

    // Sane bound: within 10 rest-pose diagonals of the rest-pose box (animations move things,
    // but not to infinity).
    Bounds rest;
    for (const SkinnedVertices& mesh : cpu_pose_meshes(scene, rest_pose(scene)))
      for (const glm::vec3& p : mesh.positions) rest.add(p);
    const double limit = 10.0 * std::max(rest.diagonal(), 1e-3);
    const glm::dvec3 center = (rest.lo + rest.hi) * 0.5;

    for (const Clip& clip : scene.clips) {
      const FrameRange range = frame_range(clip.duration, 30.0, "");
      size_t bad = 0, far = 0;
      for (int frame : test::checked_frames(range)) {
        for (const SkinnedVertices& mesh :
             cpu_pose_meshes(scene, sample_clip(scene, clip, range.time(frame)))) {
          for (const glm::vec3& p : mesh.positions) {
            if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
              ++bad;
            else if (glm::length(glm::dvec3(p) - center) > limit)
              ++far;
          }
          for (const glm::vec3& n : mesh.normals)
            if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) ++bad;
        }
      }
      EXPECT_EQ(bad, 0u) << "clip '" << clip.name << "': non-finite values";
      EXPECT_EQ(far, 0u) << "clip '" << clip.name << "': vertices beyond " << limit << " m";
    }
  }
}

TEST(SharedGltfAssets, KnownTraitsAreSeen) {
  SKIP_WITHOUT_SHARED_ASSETS();
  Diagnostics d;
  const Scene cesium =
      load_scene((test::shared_assets() / "gltf/CesiumMan/CesiumMan.gltf").string(), d);
  EXPECT_EQ(normalize_weights(cesium.meshes[0]).not_normalized, 210);  // SOURCES.md: 210 vertices
  // Its texture is a JPEG in a data URI: kept encoded, with its JPEG magic.
  const int texture = cesium.meshes[0].material.base_color_texture;
  ASSERT_GE(texture, 0);
  ASSERT_GT(cesium.images.at(texture).encoded.size(), 1000u);
  EXPECT_EQ(cesium.images[texture].encoded[0], 0xFF);
  EXPECT_EQ(cesium.images[texture].encoded[1], 0xD8);
  const Scene figure =
      load_scene((test::shared_assets() / "gltf/RiggedFigure/RiggedFigure.gltf").string(), d);
  EXPECT_EQ(normalize_weights(figure.meshes[0]).not_normalized, 31);  // SOURCES.md: 31 vertices
  const Scene fox = load_scene((test::shared_assets() / "gltf/Fox/Fox.glb").string(), d);
  ASSERT_EQ(fox.clips.size(), 3u);
  EXPECT_EQ(fox.clips[1].name, "Walk");
  EXPECT_NEAR(fox.clips[0].duration, 3.417, 1e-3);
  // Fox's texture is a PNG in a bufferView.
  ASSERT_GE(fox.meshes[0].material.base_color_texture, 0);
  EXPECT_EQ(fox.images.at(fox.meshes[0].material.base_color_texture).encoded.at(1), 'P');
  const Scene quad =
      load_scene((test::shared_assets() / "gltf/simple_skin/quad_skin.glb").string(), d);
  EXPECT_GT(quad.report.max_influences_in_file, 8);
  EXPECT_GT(quad.report.dropped_influences, 0);
  const Scene interp = load_scene(
      (test::shared_assets() / "gltf/InterpolationTest/InterpolationTest.glb").string(), d);
  int step = 0, cubic = 0;
  for (const Clip& clip : interp.clips)
    for (const Channel& c : clip.channels)
      step += c.interpolation == Interpolation::kStep,
          cubic += c.interpolation == Interpolation::kCubicSpline;
  EXPECT_EQ(step, 3);
  EXPECT_EQ(cubic, 3);
}

}  // namespace
}  // namespace skinbake
