// The CPU reference implementation of skinning (SPEC.md): morph targets, then linear blend or
// dual-quaternion skinning. Every GPU result is tested against it, so it favours obvious
// correctness (double precision, no shortcuts) over speed.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "anim/sampler.h"
#include "scene/scene.h"
#include "skin/skin_weights.h"
#include "skin/skinning_method.h"

namespace skinbake {

// World-space vertices of one mesh at one pose.
struct SkinnedVertices {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3>
      normals;  // unit length (or zero where the input normal was); empty if the mesh has none
};

// Skins `mesh` after applying its morph targets at `morph_weights` (skin/morph.h; empty: none).
// Linear: p' = sum_i w_i * skin(j_i) * p; n' = normalize(sum_i w_i * inverseTranspose3x3(skin(j_i))
// * n). Dual quaternion: p' = R_b * (S_b * p) + t_b with (R_b, t_b) the normalized blend of the
// joints' rigid parts (signs aligned with the vertex's first influence) and S_b = sum_i w_i S_i;
// n' = normalize(R_b * S_b^-T * n). `skin` holds one skin matrix per joint of the mesh's skin
// (pose.h skin_matrices); weights are normalize_weights(mesh). A vertex with zero total weight
// keeps its (morphed) position and normal.
SkinnedVertices cpu_skin(const Mesh& mesh, const NormalizedWeights& weights,
                         const std::vector<glm::dmat4>& skin,
                         const std::vector<double>& morph_weights = {},
                         SkinningMethod method = SkinningMethod::kLinear);

// Every mesh of the scene at `pose`, in scene mesh order: morphed, then skinned meshes skinned as
// above and rigid meshes moved by their node's world matrix.
std::vector<SkinnedVertices> cpu_pose_meshes(const Scene& scene, const Pose& pose,
                                             SkinningMethod method = SkinningMethod::kLinear);

}  // namespace skinbake
