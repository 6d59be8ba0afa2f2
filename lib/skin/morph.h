// Morph targets on the CPU (SPEC.md "Morph targets"): v = v0 + sum_t w_t * dP_t and
// n = n0 + sum_t w_t * dN_t in the mesh's own space, before skinning or the rigid node transform.
// Weights are used as they are: never clamped or normalized, as glTF says.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "anim/sampler.h"
#include "scene/scene.h"

namespace skinbake {

// The morph weights that apply to `mesh` at `pose`: its node's weights, padded with zeros (or
// cut) to one per target; empty when the mesh has no targets.
std::vector<double> mesh_morph_weights(const Mesh& mesh, const Pose& pose);

// Morphed positions and (not renormalized) normals of `mesh`, in double; `weights` as
// mesh_morph_weights. Normals are empty when the mesh has none.
struct MorphedVertices {
  std::vector<glm::dvec3> positions;
  std::vector<glm::dvec3> normals;
};
MorphedVertices morph_vertices(const Mesh& mesh, const std::vector<double>& weights);

}  // namespace skinbake
