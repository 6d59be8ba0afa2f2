#include "vat/vat_layout.h"

#include <gtest/gtest.h>

#include <set>

#include "core/error.h"

namespace skinbake {
namespace {

TEST(VatLayout, EveryVertexAndFrameHasItsOwnTexelInsideTheTexture) {
  for (VatLayout layout : {VatLayout::kOpenVat, VatLayout::kRows})
    for (int vertices : {1, 7, 64, 65, 1000})
      for (int max_width : {1, 8, 64, 4096})
        for (bool pot : {false, true}) {
          const int frames = 5;
          const VatTexture t = plan_vat_texture(layout, vertices, frames, max_width, pot);
          std::set<std::pair<int, int>> used;
          for (int f = 0; f < frames; ++f)
            for (int v = 0; v < vertices; ++v) {
              const VatTexture::Texel texel = t.texel(v, f);
              ASSERT_TRUE(texel.x >= 0 && texel.x < t.columns && texel.row >= 0 &&
                          texel.row < t.used_height);
              ASSERT_TRUE(used.insert({texel.x, texel.row}).second) << v << " " << f;
              // The UV, moved by frame_step_v per frame, lands in that texel's centre.
              const glm::vec2 uv = t.uv(v);
              EXPECT_NEAR(uv.x * t.width, texel.x + 0.5, 1e-3);
              EXPECT_NEAR((uv.y + f * t.frame_step_v()) * t.height, texel.row + 0.5, 1e-3);
            }
          if (pot) {
            EXPECT_EQ(t.width & (t.width - 1), 0);
            EXPECT_EQ(t.height & (t.height - 1), 0);
          }
        }
}

TEST(VatLayout, OpenVatFillsSlotsInReverseVertexOrderAndRowsByFrame) {
  const VatTexture open = plan_vat_texture(VatLayout::kOpenVat, 10, 3, 4, false);
  EXPECT_EQ(open.blocks, 3);
  EXPECT_EQ(open.height, 9);
  EXPECT_EQ(open.texel(9, 0).x, 0);    // slot 0
  EXPECT_EQ(open.texel(0, 0).x, 1);    // slot 9: block 2, column 1
  EXPECT_EQ(open.texel(0, 0).row, 6);  // block 2 starts at row 2 * 3
  EXPECT_EQ(open.texel(0, 2).row, 8);
  const VatTexture rows = plan_vat_texture(VatLayout::kRows, 10, 3, 4, false);
  EXPECT_EQ(rows.texel(9, 2).x, 1);
  EXPECT_EQ(rows.texel(9, 2).row, 2 * 3 + 2);
}

TEST(VatLayout, TexturesBeyondTheLimitAreRefused) {
  EXPECT_NO_THROW(plan_vat_texture(VatLayout::kOpenVat, 8192, 8192, 8192, false));
  EXPECT_THROW(plan_vat_texture(VatLayout::kOpenVat, 8193, 8192, 8192, false), InputError);
  EXPECT_THROW(plan_vat_texture(VatLayout::kOpenVat, 100, 4097, 8192, false, 2), InputError);
  EXPECT_THROW(plan_vat_texture(VatLayout::kRows, 5000, 5000, 4096, true), InputError);
  EXPECT_THROW(plan_vat_texture(VatLayout::kRows, 10, 10, 0, false), InputError);
  EXPECT_THROW(plan_vat_texture(VatLayout::kRows, 10, 10, 8193, false), InputError);
}

}  // namespace
}  // namespace skinbake
