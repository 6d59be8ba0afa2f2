#include "scene/scene.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace skinbake {
namespace {

TEST(Scene, RestMatrixIsTrsOrTheMatrix) {
  LocalTransform t;
  t.translation = {1, 2, 3};
  t.scale = {2, 2, 2};
  const glm::dvec4 p = rest_matrix(t) * glm::dvec4(1, 1, 1, 1);
  EXPECT_EQ(p, glm::dvec4(3, 4, 5, 1));
  glm::dmat4 m(0.0);
  m[3][3] = 1.0;
  t.matrix = m;
  EXPECT_EQ(rest_matrix(t), m);
}

TEST(Scene, ValidateRejectsBrokenInvariants) {
  Scene scene;
  scene.source = "x.gltf";
  scene.nodes.resize(2);
  scene.nodes[0].parent = 1;  // parent stored after the child
  EXPECT_THROW(validate_scene(scene), InputError);
  scene.nodes[0].parent = -1;
  scene.nodes[1].parent = 0;
  scene.nodes[0].children = {1};
  EXPECT_NO_THROW(validate_scene(scene));

  Mesh mesh;
  mesh.positions.resize(3);
  mesh.indices = {0, 1, 3};
  scene.meshes.push_back(mesh);
  EXPECT_THROW(validate_scene(scene), InputError);
  scene.meshes[0].indices = {0, 1, 2};
  EXPECT_NO_THROW(validate_scene(scene));

  Clip clip;
  Channel channel;
  channel.node = 0;
  channel.times = {0.0f, 1.0f};
  channel.values = {glm::vec4(0.0f)};  // one value for two keys
  clip.channels.push_back(channel);
  scene.clips.push_back(clip);
  EXPECT_THROW(validate_scene(scene), InputError);
}

}  // namespace
}  // namespace skinbake
