#include "anim/sampler.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace skinbake {
namespace {

// Key times are float32 while frame times k / fps are computed in double. For STEP keys a frame
// time within a few float ulps of a key is that key (otherwise STEP keys on frame boundaries land
// one frame late). Continuous interpolation needs no snapping and must not get it: real assets
// (BrainStem) jitter their keys by a microsecond or two around the frame times, and taking the
// key's value there skips part of fast motion (5e-6 of the diagonal on BrainStem).
bool same_time(double t, double key) {
  return std::abs(t - key) <= 4.0 * FLT_EPSILON * std::max(1.0, std::abs(key));
}

// Where a time falls among a channel's keys: exactly on key k (k1 == k), or between keys k and
// k1 = k + 1 at fraction s. Times past the ends are held or wrapped here; linear extrapolation
// is left to the caller (outside = true).
struct KeySpan {
  size_t k = 0, k1 = 0;
  double s = 0.0;
  bool outside = false;  // before the first or after the last key, with kLinear extrapolation
};

KeySpan locate(const Channel& channel, double t) {
  const std::vector<float>& times = channel.times;
  const size_t n = times.size();
  const double first = times.front(), last = times.back();
  const bool snap = channel.interpolation == Interpolation::kStep;
  auto at_key = [&](double key) { return snap ? same_time(t, key) : t == key; };
  const bool before = t < first && !at_key(first), after = t > last && !at_key(last);
  if ((before || after) && n > 1) {
    const Extrapolation mode = before ? channel.before : channel.after;
    if (mode == Extrapolation::kLinear)
      return KeySpan{before ? 0 : n - 2, before ? 1 : n - 1, 0.0, true};
    if (mode == Extrapolation::kRepeat) {
      const double period = last - first;
      t = first + (t - first) - period * std::floor((t - first) / period);
    }
  }
  if (t <= first || at_key(first)) return KeySpan{0, 0};
  if (t >= last || at_key(last)) return KeySpan{n - 1, n - 1};
  // times[k] <= t < times[k + 1]
  const size_t k = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t,
                                                        [](double a, float b) { return a < b; }) -
                                       times.begin()) -
                   1;
  if (at_key(times[k])) return KeySpan{k, k};
  if (at_key(times[k + 1])) return KeySpan{k + 1, k + 1};
  return KeySpan{k, k + 1, (t - times[k]) / (double(times[k + 1]) - times[k])};
}

glm::dvec4 key_value(const Channel& channel, size_t k) {
  if (channel.interpolation == Interpolation::kCubicSpline)
    return glm::dvec4(channel.values[3 * k + 1]);
  return glm::dvec4(channel.values[k]);
}

glm::dvec4 normalized_quat(const glm::dvec4& q) {
  const double length = glm::length(q);
  return length > 0.0 ? q / length : glm::dvec4(0.0, 0.0, 0.0, 1.0);
}

// Spherical interpolation of unit quaternions stored as (x, y, z, w), along the shorter arc;
// s outside [0, 1] extrapolates along the same great circle.
glm::dvec4 slerp(glm::dvec4 a, glm::dvec4 b, double s) {
  double cos_theta = glm::dot(a, b);
  if (cos_theta < 0.0) {  // q and -q are the same rotation: take the short way round
    b = -b;
    cos_theta = -cos_theta;
  }
  if (cos_theta > 1.0 - 1e-9)
    return normalized_quat(a + s * (b - a));  // nearly equal: lerp is exact enough
  const double theta = std::acos(std::min(cos_theta, 1.0));
  return normalized_quat((std::sin((1.0 - s) * theta) * a + std::sin(s * theta) * b) /
                         std::sin(theta));
}

// glTF's cubic Hermite spline between keys k and k1 (SPEC.md): v0, v1 their values, b0 the
// out-tangent of k, a1 the in-tangent of k1, dt the key interval, s in [0, 1].
template <typename T>
T hermite(const T& v0, const T& b0, const T& v1, const T& a1, double dt, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * v0 + dt * (s3 - 2 * s2 + s) * b0 + (-2 * s3 + 3 * s2) * v1 +
         dt * (s3 - s2) * a1;
}

double key_interval(const Channel& channel, const KeySpan& span) {
  return double(channel.times[span.k1]) - channel.times[span.k];
}

glm::dvec4 cubic(const Channel& channel, const KeySpan& span) {
  return hermite(glm::dvec4(channel.values[3 * span.k + 1]),
                 glm::dvec4(channel.values[3 * span.k + 2]),
                 glm::dvec4(channel.values[3 * span.k1 + 1]),
                 glm::dvec4(channel.values[3 * span.k1]), key_interval(channel, span), span.s);
}

glm::dmat4 matrix_key(const Channel& channel, size_t k) {
  return glm::dmat4(glm::dvec4(channel.values[4 * k]), glm::dvec4(channel.values[4 * k + 1]),
                    glm::dvec4(channel.values[4 * k + 2]), glm::dvec4(channel.values[4 * k + 3]));
}

}  // namespace

glm::dvec4 sample_channel(const Channel& channel, double t) {
  KeySpan span = locate(channel, t);
  const bool rotation = channel.path == ChannelPath::kRotation;
  if (span.outside) {  // linear extrapolation through the two end keys
    const double t0 = channel.times[span.k], t1 = channel.times[span.k1];
    const double s = (t - t0) / (t1 - t0);
    const glm::dvec4 a = key_value(channel, span.k), b = key_value(channel, span.k1);
    return rotation ? slerp(normalized_quat(a), normalized_quat(b), s) : a + s * (b - a);
  }
  glm::dvec4 v;
  if (span.k == span.k1 || channel.interpolation == Interpolation::kStep) {
    v = key_value(channel, span.k);
  } else if (channel.interpolation == Interpolation::kLinear) {
    const glm::dvec4 a = key_value(channel, span.k), b = key_value(channel, span.k1);
    v = rotation ? slerp(normalized_quat(a), normalized_quat(b), span.s) : a + span.s * (b - a);
  } else {
    v = cubic(channel, span);
  }
  return rotation ? normalized_quat(v) : v;
}

glm::dmat4 sample_matrix_channel(const Channel& channel, double t) {
  const KeySpan span = locate(channel, t);
  if (span.outside)
    return matrix_key(channel, t < channel.times.front() ? 0 : channel.times.size() - 1);
  if (span.k == span.k1 || channel.interpolation == Interpolation::kStep)
    return matrix_key(channel, span.k);
  const glm::dmat4 a = matrix_key(channel, span.k), b = matrix_key(channel, span.k1);
  return a + (b - a) * span.s;
}

std::vector<double> sample_weights_channel(const Channel& channel, double t) {
  const size_t n = static_cast<size_t>(channel.targets);
  const bool cubic_keys = channel.interpolation == Interpolation::kCubicSpline;
  const size_t per_key = cubic_keys ? 3 * n : n;
  const size_t value_offset = cubic_keys ? n : 0;  // in-tangents come first in a cubic key
  auto value = [&](size_t k, size_t i) {
    return double(channel.weights[k * per_key + value_offset + i]);
  };
  std::vector<double> out(n);
  KeySpan span = locate(channel, t);
  if (span.outside) {  // linear extrapolation through the two end keys
    const double t0 = channel.times[span.k], t1 = channel.times[span.k1];
    const double s = (t - t0) / (t1 - t0);
    for (size_t i = 0; i < n; ++i)
      out[i] = value(span.k, i) + s * (value(span.k1, i) - value(span.k, i));
    return out;
  }
  if (span.k == span.k1 || channel.interpolation == Interpolation::kStep) {
    for (size_t i = 0; i < n; ++i) out[i] = value(span.k, i);
  } else if (channel.interpolation == Interpolation::kLinear) {
    for (size_t i = 0; i < n; ++i)
      out[i] = value(span.k, i) + span.s * (value(span.k1, i) - value(span.k, i));
  } else {
    const double dt = key_interval(channel, span);
    for (size_t i = 0; i < n; ++i) {
      const double b0 = channel.weights[span.k * per_key + 2 * n + i];  // out-tangent of k
      const double a1 = channel.weights[span.k1 * per_key + i];         // in-tangent of k + 1
      out[i] = hermite(value(span.k, i), b0, value(span.k1, i), a1, dt, span.s);
    }
  }
  return out;
}

Pose rest_pose(const Scene& scene) {
  Pose pose(scene.nodes.size());
  for (size_t i = 0; i < scene.nodes.size(); ++i) {
    const LocalTransform& rest = scene.nodes[i].rest;
    NodePose& p = pose[i];
    p.translation = glm::dvec3(rest.translation);
    p.rotation = glm::normalize(glm::dquat(rest.rotation));
    p.scale = glm::dvec3(rest.scale);
    p.weights.assign(scene.nodes[i].weights.begin(), scene.nodes[i].weights.end());
    if (rest.matrix) {
      p.use_matrix = true;
      p.matrix = glm::dmat4(*rest.matrix);
    }
  }
  return pose;
}

Pose sample_clip(const Scene& scene, const Clip& clip, double t) {
  Pose pose = rest_pose(scene);
  // Matrix channels replace the whole transform; apply them after TRS channels so they win.
  for (const Channel& channel : clip.channels) {
    if (channel.path == ChannelPath::kMatrix) continue;
    NodePose& p = pose[channel.node];
    if (channel.path == ChannelPath::kWeights) {
      p.weights = sample_weights_channel(channel, t);
      continue;
    }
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
      case ChannelPath::kMatrix:
      case ChannelPath::kWeights:
        break;
    }
  }
  for (const Channel& channel : clip.channels) {
    if (channel.path != ChannelPath::kMatrix) continue;
    pose[channel.node].use_matrix = true;
    pose[channel.node].matrix = sample_matrix_channel(channel, t);
  }
  return pose;
}

}  // namespace skinbake
