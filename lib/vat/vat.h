// `skinbake vat`: bakes the animation into vertex animation textures (VAT) that engines play on
// the GPU, with the rest mesh (.glb, TEXCOORD_1 = each vertex's texel) and the metadata a shader
// needs (vat.json, and OpenVAT's <name>-remap_info.json). Texel placement: vat/vat_layout.h;
// file contents: README "skinbake vat".
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bake/bake.h"
#include "image/image_io.h"
#include "vat/vat_layout.h"

namespace skinbake {

enum class VatNormals { kNone, kTexture, kPacked };  // packed: below the positions, one texture

VatNormals parse_vat_normals(const std::string& name);  // none | texture | packed
// exr-half | exr-float | png16; 8-bit formats are refused with the reason. Throws InputError.
DataTextureFormat parse_vat_format(const std::string& name);

struct VatOptions {
  std::filesystem::path output_dir;
  std::string name;  // file stem; empty: the asset's stem
  BakeOptions bake;  // clip, frames, fps, skinner, skinning, include_rigid, gl (world space)
  VatLayout layout = VatLayout::kOpenVat;
  int max_width = 4096;
  bool pot = false;
  bool offset = true;  // offset from the rest position (what VAT shaders add), else absolute
  VatNormals normals = VatNormals::kNone;
  DataTextureFormat format = DataTextureFormat::kExrHalf;
};

struct VatReport {
  VatTexture texture;
  glm::dvec3 min{0.0}, max{0.0};  // the remap bounds over every frame
  BakeReport bake;
  nlohmann::json metadata;  // vat.json
};

// Bakes the VAT into options.output_dir. Throws InputError (bad options, a texture beyond
// 8192x8192), GlContextError or OutputError.
VatReport bake_vat(const Scene& scene, const VatOptions& options,
                   const std::function<void(int, int)>& progress = {});

}  // namespace skinbake
