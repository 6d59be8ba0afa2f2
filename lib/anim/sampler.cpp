#include "anim/sampler.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace skinbake {
namespace {

// Key times are float32 while frame times k / fps are computed in double: a frame time within
// a few float ulps of a key is that key (otherwise STEP keys on frame boundaries land one
// frame late).
bool same_time(double t, double key) {
  return std::abs(t - key) <= 4.0 * FLT_EPSILON * std::max(1.0, std::abs(key));
}

glm::dvec4 key_value(const Channel& channel, size_t k) {
  const size_t stride = channel.interpolation == Interpolation::kCubicSpline ? 3 : 1;
  const size_t offset = channel.interpolation == Interpolation::kCubicSpline ? 1 : 0;
  return glm::dvec4(channel.values[k * stride + offset]);
}

glm::dvec4 normalized_quat(const glm::dvec4& q) {
  const double length = glm::length(q);
  return length > 0.0 ? q / length : glm::dvec4(0.0, 0.0, 0.0, 1.0);
}

glm::dvec4 finish(const Channel& channel, const glm::dvec4& v) {
  return channel.path == ChannelPath::kRotation ? normalized_quat(v) : v;
}

// Shortest-path spherical interpolation of unit quaternions stored as (x, y, z, w).
glm::dvec4 slerp(glm::dvec4 a, glm::dvec4 b, double s) {
  double cos_theta = glm::dot(a, b);
  if (cos_theta < 0.0) {  // q and -q are the same rotation: take the short way round
    b = -b;
    cos_theta = -cos_theta;
  }
  if (cos_theta > 1.0 - 1e-9)
    return normalized_quat(a + s * (b - a));  // nearly equal: lerp is exact enough
  const double theta = std::acos(std::min(cos_theta, 1.0));
  const double sin_theta = std::sin(theta);
  return normalized_quat((std::sin((1.0 - s) * theta) * a + std::sin(s * theta) * b) / sin_theta);
}

}  // namespace

glm::dvec4 sample_channel(const Channel& channel, double t) {
  const std::vector<float>& times = channel.times;
  const size_t n = times.size();
  if (t <= times.front() || same_time(t, times.front()))
    return finish(channel, key_value(channel, 0));
  if (t >= times.back() || same_time(t, times.back()))
    return finish(channel, key_value(channel, n - 1));

  // times[k] <= t < times[k + 1]
  const size_t k = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t,
                                                        [](double a, float b) { return a < b; }) -
                                       times.begin()) -
                   1;
  if (same_time(t, times[k])) return finish(channel, key_value(channel, k));
  if (same_time(t, times[k + 1])) return finish(channel, key_value(channel, k + 1));

  const double t0 = times[k], t1 = times[k + 1];
  const double dt = t1 - t0;
  const double s = (t - t0) / dt;
  const bool rotation = channel.path == ChannelPath::kRotation;
  switch (channel.interpolation) {
    case Interpolation::kStep:
      return finish(channel, key_value(channel, k));
    case Interpolation::kLinear: {
      const glm::dvec4 a = key_value(channel, k), b = key_value(channel, k + 1);
      return rotation ? slerp(normalized_quat(a), normalized_quat(b), s) : a + s * (b - a);
    }
    case Interpolation::kCubicSpline: {
      const glm::dvec4 v0 = glm::dvec4(channel.values[3 * k + 1]);
      const glm::dvec4 b0 = glm::dvec4(channel.values[3 * k + 2]);    // out-tangent of k
      const glm::dvec4 a1 = glm::dvec4(channel.values[3 * (k + 1)]);  // in-tangent of k + 1
      const glm::dvec4 v1 = glm::dvec4(channel.values[3 * (k + 1) + 1]);
      const double s2 = s * s, s3 = s2 * s;
      const glm::dvec4 v = (2 * s3 - 3 * s2 + 1) * v0 + dt * (s3 - 2 * s2 + s) * b0 +
                           (-2 * s3 + 3 * s2) * v1 + dt * (s3 - s2) * a1;
      return finish(channel, v);
    }
  }
  return key_value(channel, k);
}

Pose rest_pose(const Scene& scene) {
  Pose pose(scene.nodes.size());
  for (size_t i = 0; i < scene.nodes.size(); ++i) {
    const LocalTransform& rest = scene.nodes[i].rest;
    NodePose& p = pose[i];
    p.translation = glm::dvec3(rest.translation);
    p.rotation = glm::normalize(glm::dquat(rest.rotation));
    p.scale = glm::dvec3(rest.scale);
    if (rest.matrix) {
      p.use_matrix = true;
      p.matrix = glm::dmat4(*rest.matrix);
    }
  }
  return pose;
}

Pose sample_clip(const Scene& scene, const Clip& clip, double t) {
  Pose pose = rest_pose(scene);
  for (const Channel& channel : clip.channels) {
    NodePose& p = pose[channel.node];
    p.use_matrix = false;  // an animated node is driven by its (decomposed) TRS
    const glm::dvec4 v = sample_channel(channel, t);
    switch (channel.path) {
      case ChannelPath::kTranslation:
        p.translation = glm::dvec3(v);
        break;
      case ChannelPath::kRotation:
        p.rotation = glm::dquat(v.w, v.x, v.y, v.z);
        break;
      case ChannelPath::kScale:
        p.scale = glm::dvec3(v);
        break;
    }
  }
  return pose;
}

}  // namespace skinbake
