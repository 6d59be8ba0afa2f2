#include "import/influence_packing.h"

#include <gtest/gtest.h>

namespace skinbake {
namespace {

TEST(InfluencePacking, KeepsTheEightLargestAndCountsTheRest) {
  // 12 influences (as quad_skin.glb has): joints 0..11 with weights 1..12 / 78.
  std::vector<std::uint32_t> joints;
  std::vector<float> weights;
  for (int i = 0; i < 12; ++i) {
    joints.push_back(i);
    weights.push_back((i + 1) / 78.0f);
  }
  std::array<std::uint16_t, kMaxInfluences> pj;
  std::array<float, kMaxInfluences> pw;
  ImportReport report;
  pack_influences(joints, weights, pj, pw, report);
  for (int slot = 0; slot < kMaxInfluences; ++slot) {
    EXPECT_EQ(pj[slot], 11 - slot);
    EXPECT_FLOAT_EQ(pw[slot], (12 - slot) / 78.0f);
  }
  EXPECT_EQ(report.dropped_influences, 4);
  EXPECT_EQ(report.vertices_over_limit, 1);
  EXPECT_EQ(report.max_influences_in_file, 12);
}

TEST(InfluencePacking, ZeroWeightsAreDroppedAndTiesKeepSlotOrder) {
  const std::vector<std::uint32_t> joints = {5, 6, 7, 8};
  const std::vector<float> weights = {0.5f, 0.0f, 0.5f, 0.0f};
  std::array<std::uint16_t, kMaxInfluences> pj;
  std::array<float, kMaxInfluences> pw;
  ImportReport report;
  pack_influences(joints, weights, pj, pw, report);
  EXPECT_EQ(pj[0], 5);
  EXPECT_EQ(pj[1], 7);
  EXPECT_EQ(pw[2], 0.0f);
  EXPECT_EQ(report.dropped_influences, 0);
  EXPECT_EQ(report.max_influences_in_file, 2);
}

}  // namespace
}  // namespace skinbake
