#include "skin/skin_weights.h"

#include <gtest/gtest.h>

namespace skinbake {
namespace {

Mesh mesh_with_weights(std::vector<std::array<float, kMaxInfluences>> weights) {
  Mesh mesh;
  mesh.skin = 0;
  mesh.positions.resize(weights.size());
  mesh.joints.resize(weights.size());
  mesh.weights = std::move(weights);
  return mesh;
}

TEST(SkinWeights, RenormalizesAndCountsSumsAwayFromOne) {
  const Mesh mesh = mesh_with_weights({
      {0.5f, 0.5f},                                      // fine
      {0.1f, 0.3f},                                      // sum 0.4
      {0.0f},                                            // no weight at all
      {0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f, 0.2f},  // sum 1.6, all 8 slots
      {0.9995f, 0.0f},  // within tolerance: renormalized, not counted
  });
  const NormalizedWeights w = normalize_weights(mesh);
  EXPECT_EQ(w.not_normalized, 2);
  EXPECT_EQ(w.unweighted, 1);
  EXPECT_FLOAT_EQ(w.min_sum, 0.4f);
  EXPECT_FLOAT_EQ(w.weights[1][0], 0.25f);
  EXPECT_FLOAT_EQ(w.weights[1][1], 0.75f);
  for (float x : w.weights[2]) EXPECT_EQ(x, 0.0f);
  for (float x : w.weights[3]) EXPECT_FLOAT_EQ(x, 0.125f);
  EXPECT_FLOAT_EQ(w.weights[4][0], 1.0f);
}

}  // namespace
}  // namespace skinbake
