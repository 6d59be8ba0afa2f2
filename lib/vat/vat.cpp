#include "vat/vat.h"

#include <fmt/format.h>

#include "anim/pose.h"
#include "cache/atomic_file.h"
#include "core/error.h"
#include "core/version.h"
#include "skin/cpu_skinner.h"
#include "vat/vat_mesh.h"

namespace skinbake {

VatNormals parse_vat_normals(const std::string& name) {
  if (name == "none") return VatNormals::kNone;
  if (name == "texture") return VatNormals::kTexture;
  if (name == "packed") return VatNormals::kPacked;
  throw InputError(fmt::format("--normals must be none, texture or packed, not '{}'", name));
}

DataTextureFormat parse_vat_format(const std::string& name) {
  if (name == "exr-half") return DataTextureFormat::kExrHalf;
  if (name == "exr-float") return DataTextureFormat::kExrFloat;
  if (name == "png16") return DataTextureFormat::kPng16;
  if (name == "png" || name == "png8" || name == "tga" || name == "jpg")
    throw InputError(fmt::format(
        "--format {}: 8 bits per channel are too coarse for positions (over +-1 m bounds a "
        "round trip loses about 4 mm); use png16, exr-half or exr-float",
        name));
  throw InputError(fmt::format("--format must be exr-half, exr-float or png16, not '{}'", name));
}

namespace {

const char* format_name(DataTextureFormat format) {
  switch (format) {
    case DataTextureFormat::kExrHalf:
      return "exr-half";
    case DataTextureFormat::kExrFloat:
      return "exr-float";
    case DataTextureFormat::kPng16:
      return "png16";
  }
  return "?";
}

nlohmann::json vec3_json(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

void write_json(const std::filesystem::path& path, const nlohmann::json& value) {
  AtomicFile file(path);
  file.write(value.dump(2) + "\n");
  file.commit();
}

}  // namespace

VatReport bake_vat(const Scene& scene, const VatOptions& options,
                   const std::function<void(int, int)>& progress) {
  BakeOptions bake_options = options.bake;
  bake_options.space = CacheSpace::kWorld;
  bake_options.normals = options.normals != VatNormals::kNone;
  bake_options.shard = Shard{};
  const std::string name =
      options.name.empty() ? std::filesystem::path(scene.source).stem().string() : options.name;
  const bool png = options.format == DataTextureFormat::kPng16;
  const std::string extension = png ? ".png" : ".exr";

  // Checked before any skinning: the frame count is known from the options alone.
  const FrameSelection selection =
      select_frames(scene, bake_options.clip, bake_options.fps, bake_options.frames);
  VatReport report;
  size_t vertices = 0;
  for (const Mesh& mesh : scene.meshes)
    if (mesh.skinned() || bake_options.include_rigid) vertices += mesh.positions.size();
  if (vertices == 0)
    throw InputError(fmt::format(
        "{}: has no {}meshes to bake{}", scene.source, bake_options.include_rigid ? "" : "skinned ",
        bake_options.include_rigid ? "" : " (--include-rigid adds rigid ones)"));
  const int stacked = options.normals == VatNormals::kPacked ? 2 : 1;
  report.texture =
      plan_vat_texture(options.layout, static_cast<int>(std::min<size_t>(vertices, 1 << 30)),
                       selection.range.count(), options.max_width, options.pot, stacked);
  const VatTexture& texture = report.texture;
  std::error_code ec;
  std::filesystem::create_directories(options.output_dir, ec);
  if (!std::filesystem::is_directory(options.output_dir))
    throw OutputError(
        fmt::format("{}: cannot be created as an output folder", options.output_dir.string()));
  remove_stale_temporaries(options.output_dir);

  // The values, unnormalised, straight into their texels; remapped once the bounds are known.
  const size_t texels = static_cast<size_t>(texture.width) * texture.height;
  std::vector<float> position_texels(texels * 3, 0.0f);
  std::vector<float> normal_texels(options.normals == VatNormals::kTexture ? texels * 3 : 0, 0.0f);
  std::vector<glm::vec3> rest;
  std::vector<VatMeshPart> parts;
  glm::dvec3 lo(0.0), hi(0.0);
  bool first = true;
  report.bake = skin_frames(
      scene, bake_options,
      [&](const CacheLayout& layout) {
        // The rest mesh: the rest pose skinned by the reference, in cache order.
        const std::vector<SkinnedVertices> posed = cpu_pose_meshes(scene, rest_pose(scene));
        for (const CacheLayout::MeshPart& part : layout.meshes) {
          const Mesh& mesh = scene.meshes[part.mesh];
          VatMeshPart out{
              part.name,   posed[part.mesh].positions, posed[part.mesh].normals, mesh.uv0, {},
              mesh.indices};
          for (size_t v = 0; v < part.vertices; ++v)
            out.uv1.push_back(texture.uv(static_cast<int>(part.first_vertex + v)));
          rest.insert(rest.end(), out.positions.begin(), out.positions.end());
          parts.push_back(std::move(out));
        }
      },
      [&](int frame, double, std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) {
        const int f = frame - selection.range.first;
        for (size_t v = 0; v < positions.size(); ++v) {
          const glm::vec3 value = options.offset ? positions[v] - rest[v] : positions[v];
          lo = first ? glm::dvec3(value) : glm::min(lo, glm::dvec3(value));
          hi = first ? glm::dvec3(value) : glm::max(hi, glm::dvec3(value));
          first = false;
          const VatTexture::Texel t = texture.texel(static_cast<int>(v), f);
          const size_t at = (static_cast<size_t>(t.row) * texture.width + t.x) * 3;
          for (int c = 0; c < 3; ++c) position_texels[at + c] = value[c];
          if (normals.empty()) continue;
          // Unit normals as (n + 1) / 2: below the positions (packed) or in their own texture.
          const size_t n_at =
              options.normals == VatNormals::kPacked
                  ? (static_cast<size_t>(t.row + texture.used_height) * texture.width + t.x) * 3
                  : at;
          std::vector<float>& target =
              options.normals == VatNormals::kPacked ? position_texels : normal_texels;
          for (int c = 0; c < 3; ++c) target[n_at + c] = normals[v][c] * 0.5f + 0.5f;
        }
      },
      progress);
  report.min = lo;
  report.max = hi;
  const glm::dvec3 extent = hi - lo;
  for (int f = 0; f < texture.frames; ++f)
    for (int v = 0; v < texture.vertices; ++v) {
      const VatTexture::Texel t = texture.texel(v, f);
      const size_t at = (static_cast<size_t>(t.row) * texture.width + t.x) * 3;
      for (int c = 0; c < 3; ++c)
        position_texels[at + c] =
            extent[c] > 0 ? static_cast<float>((position_texels[at + c] - lo[c]) / extent[c])
                          : 0.0f;
    }

  // Textures and mesh first, the metadata last: a folder with vat.json in it is complete.
  const std::string position_file = name + "_pos" + extension;
  const std::string normal_file = name + "_nrm" + extension;
  write_data_texture(options.output_dir / position_file, options.format, texture.width,
                     texture.height, 3, position_texels);
  if (options.normals == VatNormals::kTexture)
    write_data_texture(options.output_dir / normal_file, options.format, texture.width,
                       texture.height, 3, normal_texels);
  write_vat_mesh(options.output_dir / (name + ".glb"), parts);

  const CacheLayout& layout = report.bake.layout;
  nlohmann::json& meta = report.metadata;
  meta["schema"] = "skinbake-vat/1";
  meta["skinbake_version"] = kVersion;
  meta["name"] = name;
  meta["asset"] = scene.source;
  meta["clip"] =
      selection.clip ? nlohmann::json(scene.clips[*selection.clip].name) : nlohmann::json(nullptr);
  meta["fps"] = layout.fps;
  meta["frames"] = texture.frames;
  meta["first_frame"] = layout.first_frame;
  meta["vertices"] = texture.vertices;
  meta["layout"] = vat_layout_name(options.layout);
  meta["texture"] = {{"width", texture.width},
                     {"height", texture.height},
                     {"columns", texture.columns},
                     {"blocks", texture.blocks},
                     {"used_height", texture.used_height},
                     {"texel_size", {1.0 / texture.width, 1.0 / texture.height}},
                     {"format", format_name(options.format)},
                     {"channels", "RGB"}};
  meta["position"] = {{"file", position_file},
                      {"mode", options.offset ? "offset" : "absolute"},
                      {"min", vec3_json(lo)},
                      {"max", vec3_json(hi)}};
  meta["normals"] = {{"mode", options.normals == VatNormals::kNone      ? "none"
                              : options.normals == VatNormals::kTexture ? "texture"
                                                                        : "packed"}};
  if (options.normals == VatNormals::kTexture) meta["normals"]["file"] = normal_file;
  if (options.normals == VatNormals::kPacked)
    meta["normals"]["v_offset"] = static_cast<double>(texture.used_height) / texture.height;
  meta["mesh"] = {{"file", name + ".glb"},
                  {"uv", "TEXCOORD_1"},
                  {"uv_origin", "top-left (glTF)"},
                  {"frame_step_v", texture.frame_step_v()}};
  meta["space"] = "world: Y up, metres (the glb's space)";
  meta["skinner"] = skinner_name(report.bake.skinner);
  if (options.layout == VatLayout::kOpenVat)
    write_json(options.output_dir / (name + "-remap_info.json"),
               {{"os-remap",
                 {{"Min", vec3_json(lo)}, {"Max", vec3_json(hi)}, {"Frames", texture.frames}}}});
  write_json(options.output_dir / "vat.json", meta);
  return report;
}

}  // namespace skinbake
