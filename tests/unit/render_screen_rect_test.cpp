// The rectangle a draw can touch (render/screen_rect.h), and the renderer's use of it: the colour
// is resolved (MSAA) and every target read back inside it only, and a frame must be the one
// drawn and read everywhere, bit for bit.
#include "render/screen_rect.h"

#include <memory>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "anim/sampler.h"
#include "core/error.h"
#include "gl/gl_context.h"
#include "import/load_scene.h"
#include "render/passes.h"
#include "render/renderer.h"
#include "skin/cpu_skinner.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

Camera front_camera() {
  Camera camera;
  camera.position = {0, 0, 5};
  camera.target = {0, 0, 0};
  camera.fov_y = 90;  // at z = 0 the image spans -5..5 in y: 20 pixels a unit at 200 pixels
  return camera;
}

TEST(ScreenRect, HoldsEveryProjectionWithItsMargin) {
  // (-1.03, -1.03) and (2.03, 0.53) land at pixels (79.4, 79.4) and (140.6, 110.6) of a
  // 200x200 image: rounded outwards to 79..141 and 79..111, then two pixels more each side.
  const PixelRect r =
      screen_rect({{-1.03f, -1.03f, 0}, {2.03f, 0.53f, 0}}, front_camera(), 200, 200, 2);
  EXPECT_EQ(r, (PixelRect{77, 77, 66, 36}));
}

TEST(ScreenRect, IsClippedToTheImageAndEmptyOutsideIt) {
  EXPECT_EQ(screen_rect({{-100, -1.03f, 0}, {0.03f, 1.03f, 0}}, front_camera(), 200, 200, 2),
            (PixelRect{0, 77, 103, 46}));
  EXPECT_TRUE(screen_rect({{100, 0, 0}, {101, 0, 0}}, front_camera(), 200, 200, 2).empty());
  EXPECT_TRUE(screen_rect({}, front_camera(), 200, 200).empty());
}

TEST(ScreenRect, IsTheWholeImageWhenAPointIsBehindTheEye) {
  // A triangle reaching behind the eye projects beyond any of its corners' projections.
  EXPECT_EQ(screen_rect({{0, 0, 0}, {0, 0, 6}}, front_camera(), 200, 100),
            (PixelRect{0, 0, 200, 100}));
  EXPECT_EQ(screen_rect({{0, 0, 5}}, front_camera(), 200, 100), (PixelRect{0, 0, 200, 100}));
}

std::vector<glm::vec3> posed_positions(const Scene& scene, const Pose& pose) {
  std::vector<glm::vec3> positions;
  for (const SkinnedVertices& mesh : cpu_pose_meshes(scene, pose))
    positions.insert(positions.end(), mesh.positions.begin(), mesh.positions.end());
  return positions;
}

// The tube with every pass and the eye distance, at MSAA 1 and 4: drawn, resolved and read back
// everywhere, and only inside its rectangle (the rest filled with the background): the same
// floats and ids. A rectangle that cuts the tube must change the image, or the test would not
// see a renderer that ignored it.
TEST(ScreenRect, AFrameReadInsideItsRectangleEqualsTheFullFrame) {
  std::unique_ptr<GlContext> context;
  try {
    context = create_gl_context({});
  } catch (const Error& e) {
    GTEST_SKIP() << "no GL context: " << e.what();
  }
  Diagnostics diagnostics;
  const Scene scene =
      load_scene((test::source_dir() / "examples/tube/tube.gltf").string(), diagnostics);
  const Pose pose = sample_clip(scene, scene.clips.at(0), 0.4);
  Bounds bounds;
  const std::vector<glm::vec3> positions = posed_positions(scene, pose);
  for (const glm::vec3& p : positions) bounds.add(glm::dvec3(p));
  // Framed from the front, with room around: the rectangle is a part of the image.
  const Camera camera = frame_bounds(bounds, "front", 60.0, 160.0 / 120.0);
  const PixelRect drawn = screen_rect(positions, camera, 160, 120);
  ASSERT_FALSE(drawn.empty());
  ASSERT_LT(drawn.width * drawn.height, 160 * 120 * 3 / 4);
  for (int msaa : {1, 4}) {
    SCOPED_TRACE(fmt::format("msaa {}", msaa));
    RenderSettings settings;
    settings.width = 160, settings.height = 120, settings.msaa = msaa;
    settings.background = {0.3f, 0.2f, 0.1f, 0.8f};
    settings.passes = parse_passes("depth,normal,joint,mesh,uv");
    Renderer renderer(scene, settings, diagnostics);
    PassPlanes full_planes, inside_planes;
    const Image full = renderer.render(pose, camera, &full_planes);
    renderer.submit(pose, {camera}, {drawn});
    const Image inside = renderer.retrieve(&inside_planes);
    ASSERT_EQ(inside.rgba.size(), full.rgba.size());
    EXPECT_TRUE(inside.rgba == full.rgba);
    EXPECT_TRUE(inside.depth == full.depth);
    EXPECT_FALSE(full.depth.empty());
    EXPECT_TRUE(inside_planes.depth == full_planes.depth);
    EXPECT_TRUE(inside_planes.normal == full_planes.normal);
    EXPECT_TRUE(inside_planes.joint == full_planes.joint);
    EXPECT_TRUE(inside_planes.mesh == full_planes.mesh);
    EXPECT_TRUE(inside_planes.uv == full_planes.uv);
    EXPECT_FALSE(full_planes.uv.empty());

    PixelRect half = drawn;
    half.width /= 2;
    renderer.submit(pose, {camera}, {half});
    PassPlanes half_planes;
    EXPECT_FALSE(renderer.retrieve(&half_planes).rgba == full.rgba);
    EXPECT_FALSE(half_planes.mesh == full_planes.mesh);
  }
}

}  // namespace
}  // namespace skinbake
