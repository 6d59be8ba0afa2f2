// Keyframe sampling against hand-computed values (glTF 2.0 spec, Appendix C; SPEC.md).
#include "anim/sampler.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace skinbake {
namespace {

Channel make_channel(ChannelPath path, Interpolation interpolation, std::vector<float> times,
                     std::vector<glm::vec4> values) {
  Channel c;
  c.node = 0;
  c.path = path;
  c.interpolation = interpolation;
  c.times = std::move(times);
  c.values = std::move(values);
  return c;
}

glm::vec4 quat_xyzw(float angle, glm::vec3 axis) {
  const glm::quat q = glm::angleAxis(angle, axis);
  return {q.x, q.y, q.z, q.w};
}

void expect_vec(const glm::dvec4& actual, const glm::dvec4& expected, double tol = 1e-12) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(actual[i], expected[i], tol) << "component " << i;
}

// Rotates v by the (x, y, z, w) quaternion q.
glm::dvec3 rotate(const glm::dvec4& q, const glm::dvec3& v) {
  return glm::dquat(q.w, q.x, q.y, q.z) * v;
}

TEST(AnimSampler, StepHoldsEachKeyUntilTheNext) {
  const Channel c = make_channel(ChannelPath::kTranslation, Interpolation::kStep,
                                 {0.0f, 1.0f, 2.0f}, {{0, 0, 0, 0}, {1, 2, 3, 0}, {4, 5, 6, 0}});
  expect_vec(sample_channel(c, 0.0), {0, 0, 0, 0});
  expect_vec(sample_channel(c, 0.5), {0, 0, 0, 0});
  expect_vec(sample_channel(c, 0.999), {0, 0, 0, 0});
  expect_vec(sample_channel(c, 1.0), {1, 2, 3, 0});
  expect_vec(sample_channel(c, 1.7), {1, 2, 3, 0});
  expect_vec(sample_channel(c, 2.0), {4, 5, 6, 0});
}

TEST(AnimSampler, TimesOutsideTheKeysClampAndNeverWrap) {
  const Channel c = make_channel(ChannelPath::kTranslation, Interpolation::kLinear, {0.5f, 1.5f},
                                 {{1, 1, 1, 0}, {3, 5, 7, 0}});
  expect_vec(sample_channel(c, -10.0), {1, 1, 1, 0});
  expect_vec(sample_channel(c, 0.0), {1, 1, 1, 0});  // before the first key: the first key
  expect_vec(sample_channel(c, 1.5), {3, 5, 7, 0});  // at t = duration: the last key, not the first
  expect_vec(sample_channel(c, 99.0), {3, 5, 7, 0});
}

TEST(AnimSampler, LinearTranslationInterpolates) {
  const Channel c = make_channel(ChannelPath::kTranslation, Interpolation::kLinear, {0.0f, 1.0f},
                                 {{0, 0, 0, 0}, {4, 8, -4, 0}});
  expect_vec(sample_channel(c, 0.25), {1, 2, -1, 0});
  expect_vec(sample_channel(c, 0.75), {3, 6, -3, 0});
}

TEST(AnimSampler, StepKeysOnFrameBoundariesAreNotOneFrameLate) {
  // Key times are float32 (k / fps rounded); frame times are k / fps in double. Some float keys
  // lie just above the double frame time, which a plain comparison would put one frame late.
  for (double fps : {24.0, 25.0, 30.0, 60.0}) {
    std::vector<float> times;
    std::vector<glm::vec4> values;
    for (int k = 0; k <= 240; ++k) {
      times.push_back(static_cast<float>(k / fps));
      values.push_back(glm::vec4(static_cast<float>(k), 0, 0, 0));
    }
    const Channel c = make_channel(ChannelPath::kTranslation, Interpolation::kStep, times, values);
    int late = 0;
    for (int k = 0; k <= 240; ++k)
      if (sample_channel(c, k / fps).x != k) ++late;
    EXPECT_EQ(late, 0) << "at " << fps << " fps";
  }
}

TEST(AnimSampler, LinearAtAKeyTimeGivesThatKeyExactlyAndIsNotSnappedNearIt) {
  const float key = static_cast<float>(7.0 / 30.0);
  const Channel c =
      make_channel(ChannelPath::kTranslation, Interpolation::kLinear, {0.0f, key, 1.0f},
                   {{0.1f, 0.2f, 0.3f, 0}, {1.1f, 1.2f, 1.3f, 0}, {9, 9, 9, 0}});
  glm::dvec4 v = sample_channel(c, key);
  EXPECT_EQ(v.x, 1.1f);
  EXPECT_EQ(v.y, 1.2f);
  EXPECT_EQ(v.z, 1.3f);
  // 1.5 microseconds after the key (a jitter real exporters leave, see BrainStem): interpolated
  // towards the next key, not snapped, because the motion is continuous there.
  const double t = double(key) + 1.5e-6;
  v = sample_channel(c, t);
  const double s = (t - key) / (1.0 - double(key));
  EXPECT_NEAR(v.x, 1.1f + s * (9.0 - 1.1f), 1e-12);
  EXPECT_GT(v.x, double(1.1f));
}

TEST(AnimSampler, LinearRotationIsSlerp) {
  const double pi = std::numbers::pi;
  const Channel c =
      make_channel(ChannelPath::kRotation, Interpolation::kLinear, {0.0f, 1.0f},
                   {quat_xyzw(0.0f, {0, 0, 1}), quat_xyzw(static_cast<float>(pi / 2), {0, 0, 1})});
  // Halfway: 45 degrees about Z. Slerp keeps constant angular speed: at 1/3, 30 degrees.
  expect_vec(sample_channel(c, 0.5), {0, 0, std::sin(pi / 8), std::cos(pi / 8)}, 1e-7);
  expect_vec(sample_channel(c, 1.0 / 3.0), {0, 0, std::sin(pi / 12), std::cos(pi / 12)}, 1e-7);
}

TEST(AnimSampler, SlerpTakesTheShortPathAcrossTheDoubleCover) {
  const double pi = std::numbers::pi;
  // The second key is -q for a +90 degree turn: the same rotation, on the other sheet.
  const glm::vec4 q90 = quat_xyzw(static_cast<float>(pi / 2), {0, 0, 1});
  const Channel c = make_channel(ChannelPath::kRotation, Interpolation::kLinear, {0.0f, 1.0f},
                                 {quat_xyzw(0.0f, {0, 0, 1}), -q90});
  const glm::dvec3 x = rotate(sample_channel(c, 0.5), {1, 0, 0});
  EXPECT_NEAR(x.x, std::cos(pi / 4), 1e-7);  // +45 degrees, not -135
  EXPECT_NEAR(x.y, std::sin(pi / 4), 1e-7);
  EXPECT_NEAR(x.z, 0.0, 1e-7);
}

TEST(AnimSampler, NonUnitRotationKeysAreNormalized) {
  const glm::vec4 q = quat_xyzw(0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  const Channel c = make_channel(ChannelPath::kRotation, Interpolation::kLinear, {0.0f, 1.0f},
                                 {q * 0.9998f, q * 1.0003f});
  for (double t : {0.0, 0.4, 1.0}) {
    const glm::dvec4 v = sample_channel(c, t);
    EXPECT_NEAR(glm::length(v), 1.0, 1e-12) << "t=" << t;
    expect_vec(v, glm::dvec4(q) / glm::length(glm::dvec4(q)), 1e-7);
  }
}

TEST(AnimSampler, CubicSplineUsesTangentsScaledByTheKeyInterval) {
  // Keys at t = 0 and 2 (interval 2). Per component: value v0, out-tangent b0, in-tangent a1, v1.
  // At s = 0.5 the Hermite basis is h00 = 0.5, h10 = 0.125, h01 = 0.5, h11 = -0.125, so
  // v = 0.5 v0 + 2 * 0.125 b0 + 0.5 v1 - 2 * 0.125 a1.
  const Channel c =
      make_channel(ChannelPath::kTranslation, Interpolation::kCubicSpline, {0.0f, 2.0f},
                   {
                       {9, 9, 9, 0},  // in-tangent of key 0 (unused)
                       {0, 1, 0, 0},  // value 0
                       {1, 0, 0, 0},  // out-tangent 0
                       {3, 0, 0, 0},  // in-tangent of key 1
                       {1, 1, 4, 0},  // value 1
                       {9, 9, 9, 0},  // out-tangent of key 1 (unused)
                   });
  expect_vec(sample_channel(c, 1.0), {0.5 * 0 + 0.25 * 1 + 0.5 * 1 - 0.25 * 3, 1.0, 2.0, 0});
  // s = 0.25: h00 = 0.84375, h10 = 0.140625, h01 = 0.15625, h11 = -0.046875.
  expect_vec(sample_channel(c, 0.5),
             {2 * 0.140625 * 1 + 0.15625 * 1 - 2 * 0.046875 * 3, 1.0, 0.15625 * 4, 0});
  // Keys and beyond: the values, never a tangent.
  expect_vec(sample_channel(c, 0.0), {0, 1, 0, 0});
  expect_vec(sample_channel(c, 2.0), {1, 1, 4, 0});
  expect_vec(sample_channel(c, 5.0), {1, 1, 4, 0});
}

TEST(AnimSampler, CubicSplineRotationIsNormalized) {
  const glm::vec4 a = quat_xyzw(0.0f, {0, 1, 0}), b = quat_xyzw(1.5f, {0, 1, 0});
  const glm::vec4 zero(0.0f);
  const Channel c = make_channel(ChannelPath::kRotation, Interpolation::kCubicSpline, {0.0f, 1.0f},
                                 {zero, a, zero, zero, b, zero});
  const glm::dvec4 v = sample_channel(c, 0.5);
  EXPECT_NEAR(glm::length(v), 1.0, 1e-12);
  // With zero tangents the curve is a smoothstep between the keys: symmetric, so 0.75 rad about Y.
  expect_vec(v, {0, std::sin(0.375), 0, std::cos(0.375)}, 1e-6);
}

TEST(AnimSampler, AssimpExtrapolationModes) {
  Channel c = make_channel(ChannelPath::kTranslation, Interpolation::kLinear, {1.0f, 2.0f},
                           {{0, 0, 0, 0}, {10, 0, 0, 0}});
  c.before = Extrapolation::kLinear;
  c.after = Extrapolation::kRepeat;
  expect_vec(sample_channel(c, 0.5), {-5, 0, 0, 0});    // extrapolated back along the first segment
  expect_vec(sample_channel(c, 2.25), {2.5, 0, 0, 0});  // wraps: 2.25 -> 1.25
  expect_vec(sample_channel(c, 3.5), {5, 0, 0, 0});
  c.after = Extrapolation::kLinear;
  expect_vec(sample_channel(c, 3.0), {20, 0, 0, 0});
}

TEST(AnimSampler, MatrixChannelsInterpolateElementWise) {
  Channel c;
  c.node = 0;
  c.path = ChannelPath::kMatrix;
  c.interpolation = Interpolation::kLinear;
  c.times = {0.0f, 2.0f};
  const glm::mat4 a(1.0f);
  glm::mat4 b(0.0f);
  b[0] = {0, 1, 0, 0};  // x -> y
  b[1] = {-1, 0, 0, 0};
  b[2] = {0, 0, 3, 0};
  b[3] = {4, 0, 0, 1};
  for (int k = 0; k < 4; ++k) c.values.push_back(a[k]);
  for (int k = 0; k < 4; ++k) c.values.push_back(b[k]);
  const glm::dmat4 mid = sample_matrix_channel(c, 1.0);
  EXPECT_DOUBLE_EQ(mid[0][0], 0.5);
  EXPECT_DOUBLE_EQ(mid[0][1], 0.5);
  EXPECT_DOUBLE_EQ(mid[2][2], 2.0);
  EXPECT_DOUBLE_EQ(mid[3][0], 2.0);
  EXPECT_EQ(sample_matrix_channel(c, 5.0), glm::dmat4(b));  // held after the last key
  c.interpolation = Interpolation::kStep;
  EXPECT_EQ(sample_matrix_channel(c, 1.9), glm::dmat4(a));
  // In a clip, a matrix channel replaces the node's whole transform.
  Scene scene;
  scene.nodes.resize(1);
  Clip clip;
  clip.channels.push_back(c);
  const Pose pose = sample_clip(scene, clip, 2.0);
  EXPECT_TRUE(pose[0].use_matrix);
  EXPECT_EQ(pose[0].matrix, glm::dmat4(b));
}

Scene two_node_scene() {
  Scene scene;
  scene.source = "test";
  Node a;
  a.name = "a";
  a.rest.translation = {1, 2, 3};
  a.children = {1};
  Node b;
  b.name = "b";
  b.parent = 0;
  glm::mat4 m(1.0f);
  m[3] = glm::vec4(0, 5, 0, 1);
  m[0][0] = 2.0f;
  b.rest.matrix = m;
  b.rest.translation = {0, 5, 0};
  b.rest.scale = {2, 1, 1};
  scene.nodes = {a, b};
  return scene;
}

TEST(AnimSampler, NodesWithoutChannelsKeepTheirRestTransform) {
  Scene scene = two_node_scene();
  Clip clip;
  clip.channels.push_back(make_channel(ChannelPath::kRotation, Interpolation::kLinear, {0.0f, 1.0f},
                                       {quat_xyzw(0.0f, {0, 1, 0}), quat_xyzw(1.0f, {0, 1, 0})}));
  clip.channels.back().node = 0;
  const Pose pose = sample_clip(scene, clip, 1.0);
  EXPECT_EQ(pose[0].translation, glm::dvec3(1, 2, 3));  // rest translation kept, rotation animated
  EXPECT_NEAR(glm::angle(pose[0].rotation), 1.0, 1e-6);
  ASSERT_TRUE(pose[1].use_matrix);  // untouched matrix node keeps its exact matrix
  EXPECT_EQ(pose[1].matrix[0][0], 2.0);
}

TEST(AnimSampler, AnimatedMatrixNodeUsesItsDecomposedTrs) {
  Scene scene = two_node_scene();
  Clip clip;
  clip.channels.push_back(
      make_channel(ChannelPath::kTranslation, Interpolation::kLinear, {0.0f}, {{7, 7, 7, 0}}));
  clip.channels.back().node = 1;
  const Pose pose = sample_clip(scene, clip, 0.0);
  EXPECT_FALSE(pose[1].use_matrix);
  EXPECT_EQ(pose[1].translation, glm::dvec3(7, 7, 7));
  EXPECT_EQ(pose[1].scale, glm::dvec3(2, 1, 1));
}

}  // namespace
}  // namespace skinbake
