// Weight normalization shared by every skinner (CPU reference now, GPU later), so that all of
// them treat non-normalized and empty influence sets the same way.
#pragma once

#include <array>
#include <vector>

#include "scene/scene.h"

namespace skinbake {

// A vertex whose stored weights differ from a sum of 1 by more than this counts as
// "not normalized" (reported); every vertex is renormalized regardless.
inline constexpr float kWeightSumTolerance = 1e-3f;

struct NormalizedWeights {
  std::vector<std::array<float, kMaxInfluences>> weights;  // sum to 1, or all 0 (no influence)
  int not_normalized = 0;  // vertices whose stored sum was off by more than kWeightSumTolerance
  int unweighted = 0;      // vertices with zero total weight: skinners leave them at rest
  float min_sum = 1.0f;    // smallest stored sum among weighted vertices
};

// Divides each vertex's weights by their sum. `mesh` must be skinned.
NormalizedWeights normalize_weights(const Mesh& mesh);

}  // namespace skinbake
