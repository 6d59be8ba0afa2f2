// Where each vertex and frame sits in a vertex animation texture (VAT), for the two layouts
// engines read (README "skinbake vat"):
//  - openvat: OpenVAT's (Blender) convention. Vertex v fills slot k = V - 1 - v (OpenVAT fills
//    the slots in reverse vertex order); slot k is column k mod W of wrap block k div W, and each
//    wrap block holds `frames` rows, frame f f rows below the block's first.
//  - rows: one row block per frame (Unity VFXToolbox, Unreal AnimToTexture): vertex v at column
//    v mod W, row v div W of its frame's block of `blocks` rows.
// Rows count from the top of the image, as files store them.
#pragma once

#include <string>

#include <glm/glm.hpp>

namespace skinbake {

enum class VatLayout { kOpenVat, kRows };

// "openvat" | "rows"; throws InputError.
VatLayout parse_vat_layout(const std::string& name);
const char* vat_layout_name(VatLayout layout);

// The largest texture side a VAT may have (what engines and GPUs take).
inline constexpr int kMaxVatSide = 8192;

struct VatTexture {
  VatLayout layout = VatLayout::kOpenVat;
  int vertices = 0, frames = 0;
  int columns = 0;  // texels used per row: min(vertices, max width)
  int blocks = 0;   // openvat: wrap blocks; rows: rows per frame. Both ceil(vertices / columns)
  int width = 0, height = 0;  // the image (powers of two with --pot; unused texels are zero)
  int used_height = 0;        // rows holding data: blocks * frames

  struct Texel {
    int x = 0, row = 0;  // column, and row from the top
  };
  // The texel of vertex `vertex` at frame `frame` (0-based within the bake).
  Texel texel(int vertex, int frame) const;
  // Its texture coordinate at frame 0, texel centre, in glTF's convention (origin top-left, v
  // down): what the mesh's TEXCOORD_1 holds.
  glm::vec2 uv(int vertex) const;
  // How far v moves per frame: 1/height (openvat) or blocks/height (rows).
  double frame_step_v() const;
};

// Plans a texture for `vertices` x `frames` with at most `max_width` columns (1 .. 8192), each
// side a power of two when `pot`, and `stacked` copies of the frames one below the other (2 for
// normals packed under the positions). Throws InputError when a side would pass kMaxVatSide,
// naming the limit.
VatTexture plan_vat_texture(VatLayout layout, int vertices, int frames, int max_width, bool pot,
                            int stacked = 1);

}  // namespace skinbake
