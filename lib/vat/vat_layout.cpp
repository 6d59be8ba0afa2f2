#include "vat/vat_layout.h"

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

VatLayout parse_vat_layout(const std::string& name) {
  if (name == "openvat") return VatLayout::kOpenVat;
  if (name == "rows") return VatLayout::kRows;
  throw InputError(fmt::format("--layout must be openvat or rows, not '{}'", name));
}

const char* vat_layout_name(VatLayout layout) {
  return layout == VatLayout::kOpenVat ? "openvat" : "rows";
}

namespace {

long next_power_of_two(long n) {
  long p = 1;
  while (p < n) p *= 2;
  return p;
}

}  // namespace

VatTexture plan_vat_texture(VatLayout layout, int vertices, int frames, int max_width, bool pot,
                            int stacked) {
  if (max_width < 1 || max_width > kMaxVatSide)
    throw InputError(fmt::format("--max-width {} is outside 1 .. {}", max_width, kMaxVatSide));
  if (vertices < 1 || frames < 1) throw InputError("a VAT needs at least one vertex and one frame");
  VatTexture t;
  t.layout = layout;
  t.vertices = vertices;
  t.frames = frames;
  t.columns = std::min(vertices, max_width);
  t.blocks = (vertices + t.columns - 1) / t.columns;
  const long used = static_cast<long>(t.blocks) * frames;
  const long height = used * stacked;
  const long width = pot ? next_power_of_two(t.columns) : t.columns;
  const long padded = pot ? next_power_of_two(height) : height;
  if (width > kMaxVatSide || padded > kMaxVatSide)
    throw InputError(fmt::format(
        "{} vertices x {} frames{} need a {}x{} texture (at most {} columns), beyond the "
        "{}x{} limit of a VAT: bake fewer frames (--frames) or a lower --fps",
        vertices, frames, stacked > 1 ? " with packed normals" : "", width, padded, max_width,
        kMaxVatSide, kMaxVatSide));
  t.width = static_cast<int>(width);
  t.height = static_cast<int>(padded);
  t.used_height = static_cast<int>(used);
  return t;
}

VatTexture::Texel VatTexture::texel(int vertex, int frame) const {
  if (layout == VatLayout::kOpenVat) {
    const int slot = vertices - 1 - vertex;
    return Texel{slot % columns, (slot / columns) * frames + frame};
  }
  return Texel{vertex % columns, frame * blocks + vertex / columns};
}

glm::vec2 VatTexture::uv(int vertex) const {
  const Texel t = texel(vertex, 0);
  return glm::vec2((t.x + 0.5) / width, (t.row + 0.5) / height);
}

double VatTexture::frame_step_v() const {
  return (layout == VatLayout::kOpenVat ? 1.0 : static_cast<double>(blocks)) / height;
}

}  // namespace skinbake
