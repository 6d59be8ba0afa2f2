#include "skin/skin_weights.h"

#include <algorithm>
#include <cmath>

namespace skinbake {

NormalizedWeights normalize_weights(const Mesh& mesh) {
  NormalizedWeights out;
  out.weights.resize(mesh.weights.size());
  for (size_t v = 0; v < mesh.weights.size(); ++v) {
    double sum = 0.0;
    for (float w : mesh.weights[v]) sum += w;
    if (sum <= 0.0) {
      ++out.unweighted;
      out.weights[v].fill(0.0f);
      continue;
    }
    if (std::abs(sum - 1.0) > kWeightSumTolerance) ++out.not_normalized;
    out.min_sum = std::min(out.min_sum, static_cast<float>(sum));
    for (int i = 0; i < kMaxInfluences; ++i)
      out.weights[v][i] = static_cast<float>(mesh.weights[v][i] / sum);
  }
  return out;
}

}  // namespace skinbake
