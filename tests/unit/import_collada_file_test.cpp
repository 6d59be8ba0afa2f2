#include "import/collada_file.h"

#include <gtest/gtest.h>

#include "support/broken_assets.h"

namespace skinbake {
namespace {

TEST(ColladaFile, ReadsMatrixTracksRowMajorIntoColumnMajor) {
  const ColladaFile file = read_collada_file(test::collada_rig().string());
  ASSERT_EQ(file.matrix_tracks.size(), 2u);
  const MatrixTrack& root = file.matrix_tracks[0];
  EXPECT_EQ(root.node_name, "root");
  EXPECT_EQ(root.times, (std::vector<float>{0.0f, 1.0f}));
  EXPECT_FALSE(root.step);
  // Second key: rows "0 -1 0 100 / 1 0 0 0 / 0 0 1 50": x goes to +y, translation (100, 0, 50).
  const glm::mat4& m = root.matrices[1];
  EXPECT_EQ(m * glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0));
  EXPECT_EQ(m[3], glm::vec4(100, 0, 50, 1));
  EXPECT_EQ(file.matrix_tracks[1].node_name, "upper");
  EXPECT_EQ(file.matrix_tracks[1].matrices[1][0][0], 2.0f);
}

}  // namespace
}  // namespace skinbake
