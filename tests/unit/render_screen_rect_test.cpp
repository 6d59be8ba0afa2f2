// The rectangle a draw can touch (render/screen_rect.h), and the renderer's use of it: the colour
// is resolved (MSAA) and every target read back inside it only, and a frame must be the one
// drawn and read everywhere, bit for bit.
#include "render/screen_rect.h"

#include <algorithm>
#include <cmath>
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

TEST(ScreenRect, RectanglesIntersectAndBound) {
  const PixelRect a{10, 20, 30, 40}, b{25, 5, 30, 20};
  EXPECT_EQ(intersection(a, b), (PixelRect{25, 20, 15, 5}));
  EXPECT_TRUE(intersection(a, PixelRect{40, 20, 5, 5}).empty());  // touching is not overlapping
  EXPECT_EQ(bounding(a, b), (PixelRect{10, 5, 45, 55}));
  EXPECT_EQ(bounding(PixelRect{}, b), b);
  EXPECT_EQ(bounding(a, PixelRect{}), a);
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
// The tube at 0.4 s, framed from the front in a 160x120 image with room around, so that its
// rectangle is a part of the image; skipped without a GL context.
class TubeFrame : public testing::Test {
 protected:
  void SetUp() override {
    try {
      context_ = create_gl_context({});
    } catch (const Error& e) {
      GTEST_SKIP() << "no GL context: " << e.what();
    }
    scene = load_scene((test::source_dir() / "examples/tube/tube.gltf").string(), diagnostics);
    pose = sample_clip(scene, scene.clips.at(0), 0.4);
    Bounds bounds;
    const std::vector<glm::vec3> positions = posed_positions(scene, pose);
    for (const glm::vec3& p : positions) bounds.add(glm::dvec3(p));
    camera = frame_bounds(bounds, "front", 60.0, 160.0 / 120.0);
    drawn = screen_rect(positions, camera, 160, 120);
    ASSERT_GT(drawn.x, 8);
    ASSERT_GT(drawn.y, 8);
    ASSERT_LT(drawn.width * drawn.height, 160 * 120 * 3 / 4);
  }
  Diagnostics diagnostics;
  Scene scene;
  Pose pose;
  Camera camera;
  PixelRect drawn;

 private:
  std::unique_ptr<GlContext> context_;
};

TEST_F(TubeFrame, AFrameReadInsideItsRectangleEqualsTheFullFrame) {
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

// Renderer::confine: multisampled targets the size of an area around the drawn rectangle, drawn
// at the area's place. At the image's corner the frame is bit for bit the unconfined one; moved
// by whole pixels it is the same picture to within the rounding of the shifted vertices (a wrong
// offset would move the tube); an area that cuts the tube leaves background there. The passes,
// drawn single-sampled at full size, do not change.
TEST_F(TubeFrame, AConfinedRendererDrawsTheSameFrame) {
  RenderSettings settings;
  settings.width = 160, settings.height = 120, settings.msaa = 4;
  settings.background = {0.3f, 0.2f, 0.1f, 0.8f};
  settings.passes = parse_passes("depth,normal,joint");
  auto render_in = [&](const std::vector<PixelRect>& areas, PassPlanes& planes) {
    Renderer renderer(scene, settings, diagnostics);
    if (!areas.empty()) renderer.confine(areas);
    renderer.submit(pose, {camera}, {drawn});
    return renderer.retrieve(&planes);
  };
  PassPlanes full_planes, corner_planes, moved_planes, cut_planes;
  const Image full = render_in({}, full_planes);
  const Image corner =
      render_in({{0, 0, drawn.x + drawn.width, drawn.y + drawn.height}}, corner_planes);
  EXPECT_TRUE(corner.rgba == full.rgba);
  const Image moved =
      render_in({{drawn.x - 7, drawn.y - 5, drawn.width + 9, drawn.height + 6}}, moved_planes);
  ASSERT_EQ(moved.rgba.size(), full.rgba.size());
  std::size_t differing = 0;
  float worst = 0;
  for (std::size_t i = 0; i < full.rgba.size(); ++i) {
    const float d = std::abs(moved.rgba[i] - full.rgba[i]);
    worst = std::max(worst, d);
    differing += d > 0;
  }
  EXPECT_LE(worst, 0.02f);
  EXPECT_LE(differing, full.rgba.size() / 100);
  EXPECT_TRUE(moved_planes.normal == full_planes.normal);
  EXPECT_TRUE(moved_planes.joint == full_planes.joint);
  EXPECT_TRUE(moved.depth == full.depth);
  PixelRect half = drawn;
  half.width /= 2;
  EXPECT_FALSE(render_in({half}, cut_planes).rgba == full.rgba);
}

}  // namespace
}  // namespace skinbake
