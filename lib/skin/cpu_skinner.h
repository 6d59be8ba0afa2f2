// The CPU reference implementation of linear blend skinning (SPEC.md): every GPU result is
// tested against it, so it favours obvious correctness (double precision, no shortcuts) over speed.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "anim/sampler.h"
#include "scene/scene.h"
#include "skin/skin_weights.h"

namespace skinbake {

// World-space vertices of one mesh at one pose.
struct SkinnedVertices {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3>
      normals;  // unit length (or zero where the input normal was); empty if the mesh has none
};

// p' = sum_i w_i * skin(j_i) * p; n' = normalize(sum_i w_i * inverseTranspose3x3(skin(j_i)) * n).
// `skin` holds one skin matrix per joint of the mesh's skin (pose.h skin_matrices); weights are
// normalize_weights(mesh). A vertex with zero total weight keeps its stored position and normal.
SkinnedVertices cpu_skin(const Mesh& mesh, const NormalizedWeights& weights,
                         const std::vector<glm::dmat4>& skin);

// Every mesh of the scene at `pose`, in scene mesh order: skinned meshes skinned as above, rigid
// meshes moved by their node's world matrix.
std::vector<SkinnedVertices> cpu_pose_meshes(const Scene& scene, const Pose& pose);

}  // namespace skinbake
