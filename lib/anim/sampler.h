// Keyframe sampling as the glTF 2.0 spec defines it (STEP, LINEAR with shortest-path slerp,
// CUBICSPLINE Hermite), plus COLLADA matrix channels, in double precision, giving each node's
// local transform at a time t.
#pragma once

#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "scene/scene.h"

namespace skinbake {

// One node's local transform at some time. A node whose rest transform is a matrix keeps that
// exact matrix until a channel animates it; then its decomposed TRS is the base.
struct NodePose {
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 scale{1.0};
  bool use_matrix = false;
  glm::dmat4 matrix{1.0};
  std::vector<double> weights;  // morph target weights of its meshes; missing entries are 0
};

// Local transforms of every node, indexed like Scene::nodes.
using Pose = std::vector<NodePose>;

// Value of one channel at time t in seconds: xyz for translation/scale, a unit quaternion
// (x, y, z, w) for rotation. Times before the first key give the first key, after the last the
// last; for STEP keys a time within float32 rounding of a key time counts as that key.
glm::dvec4 sample_channel(const Channel& channel, double t);

// Value of a kMatrix channel at time t: element-wise linear interpolation between keys (COLLADA's
// LINEAR sampler), STEP holds; the same clamping and key snapping as sample_channel.
glm::dmat4 sample_matrix_channel(const Channel& channel, double t);

// Morph target weights of a kWeights channel at time t (channel.targets values), interpolated
// per target as glTF defines (STEP, LINEAR, CUBICSPLINE), never clamped; the same clamping and
// key snapping as sample_channel.
std::vector<double> sample_weights_channel(const Channel& channel, double t);

// Every node at its rest transform (and rest morph weights).
Pose rest_pose(const Scene& scene);

// The rest pose with every channel of `clip` applied at time t (seconds, the clip's time base).
Pose sample_clip(const Scene& scene, const Clip& clip, double t);

}  // namespace skinbake
