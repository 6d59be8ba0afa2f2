// Turning a pose (local node transforms) into global node matrices and skin matrices.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "anim/sampler.h"
#include "scene/scene.h"

namespace skinbake {

// Local matrix T * R * S of a node pose (or its rest matrix when it has one and is not animated).
glm::dmat4 local_matrix(const NodePose& pose);

// World matrix of every node (parent world * local), indexed like Scene::nodes.
std::vector<glm::dmat4> global_matrices(const Scene& scene, const Pose& pose);

// Per joint of `skin`: global(joint) * inverseBind(joint) * bindShape (SPEC.md, skinning).
std::vector<glm::dmat4> skin_matrices(const Skin& skin, const std::vector<glm::dmat4>& globals);

}  // namespace skinbake
