// `skinbake vat`: every texel is decoded back the way an engine shader does it, from vat.json
// and the glb's TEXCOORD_1 (and rest positions, for offsets), and compared with the PC2 bake of
// the same frames, within each format's quantization bound; wrapping and several rows per frame
// with thousands of vertices; a texture too large for 8192x8192 is exit 2 with the limit.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "cache/cache_reader.h"
#include "image/image_io.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

namespace fs = std::filesystem;
using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

// A glb attribute of our writer's (tightly packed floats), as `N`-vectors.
template <int N>
std::vector<glm::vec<N, float>> attribute(const tinygltf::Model& model,
                                          const tinygltf::Primitive& primitive,
                                          const std::string& name) {
  const tinygltf::Accessor& accessor = model.accessors[primitive.attributes.at(name)];
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
  std::vector<glm::vec<N, float>> values(accessor.count);
  std::memcpy(static_cast<void*>(values.data()),
              model.buffers[view.buffer].data.data() + view.byteOffset,
              accessor.count * sizeof(values[0]));
  return values;
}

struct Decoded {
  std::vector<std::vector<glm::vec3>> positions, normals;  // [frame][vertex], cache order
  glm::vec3 extent{0.0f};
};

// Decodes the VAT in `dir` as a shader would: texel = TEXCOORD_1 moved down by frame_step_v per
// frame; value = min + texel * (max - min); position = rest + value for offsets.
Decoded decode(const fs::path& dir) {
  std::ifstream in(dir / "vat.json");
  const nlohmann::json meta = nlohmann::json::parse(in);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning,
                                        (dir / meta["mesh"]["file"].get<std::string>()).string()))
      << error;
  std::vector<glm::vec3> rest;
  std::vector<glm::vec2> uv;
  for (const tinygltf::Mesh& mesh : model.meshes) {
    const auto p = attribute<3>(model, mesh.primitives[0], "POSITION");
    const auto t = attribute<2>(model, mesh.primitives[0], "TEXCOORD_1");
    rest.insert(rest.end(), p.begin(), p.end());
    uv.insert(uv.end(), t.begin(), t.end());
  }
  const FileImage image = read_image_file(dir / meta["position"]["file"].get<std::string>());
  const int width = meta["texture"]["width"], height = meta["texture"]["height"];
  EXPECT_EQ(image.width, width);
  EXPECT_EQ(image.height, height);
  const glm::vec3 lo(meta["position"]["min"][0], meta["position"]["min"][1],
                     meta["position"]["min"][2]);
  const glm::vec3 hi(meta["position"]["max"][0], meta["position"]["max"][1],
                     meta["position"]["max"][2]);
  const bool offset = meta["position"]["mode"] == "offset";
  const double step = meta["mesh"]["frame_step_v"];
  const std::string normals = meta["normals"]["mode"];
  FileImage normal_image;
  if (normals == "texture")
    normal_image = read_image_file(dir / meta["normals"]["file"].get<std::string>());
  const double normal_v = normals == "packed" ? meta["normals"]["v_offset"].get<double>() : 0.0;
  const FileImage& nimg = normals == "texture" ? normal_image : image;
  auto sample = [](const FileImage& img, double u, double v) {
    const int x = static_cast<int>(std::floor(u * img.width));
    const int y = static_cast<int>(std::floor(v * img.height));
    EXPECT_TRUE(x >= 0 && x < img.width && y >= 0 && y < img.height) << u << " " << v;
    const float* t = &img.data[(static_cast<size_t>(y) * img.width + x) * img.channels];
    return glm::vec3(t[0], t[1], t[2]);
  };
  Decoded out;
  out.extent = hi - lo;
  for (int f = 0; f < meta["frames"].get<int>(); ++f) {
    out.positions.emplace_back();
    if (normals != "none") out.normals.emplace_back();
    for (size_t v = 0; v < uv.size(); ++v) {
      const double u = uv[v].x, row_v = uv[v].y + f * step;
      const glm::vec3 value = lo + sample(image, u, row_v) * (hi - lo);
      out.positions.back().push_back(offset ? rest[v] + value : value);
      if (normals != "none")
        out.normals.back().push_back(sample(nimg, u, row_v + normal_v) * 2.0f - 1.0f);
    }
  }
  return out;
}

// Runs vat with `options` and the PC2 (and with normals, NPY) bake of the same frames, and
// compares every decoded vertex within `bound(extent)` per axis.
void expect_vat_matches_bake(const std::string& asset, const std::vector<std::string>& options,
                             const std::string& frames, double relative_bound,
                             double normal_bound = 0) {
  SCOPED_TRACE(asset + " " + ::testing::PrintToString(options));
  test::TempDir dir;
  std::vector<std::string> args = {"vat",      asset,  (dir / "vat").string(),
                                   "--frames", frames, "--quiet"};
  args.insert(args.end(), options.begin(), options.end());
  auto r = run_skinbake(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_skinbake(
      {"bake", asset, (dir / "b.npy").string(), "--frames", frames, "--normals", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CacheData baked = read_cache(dir / "b.npy");
  const CacheData baked_normals = read_cache(dir / "b_normals.npy");
  const Decoded decoded = decode(dir / "vat");
  ASSERT_EQ(decoded.positions.size(), baked.frames.size());
  double worst = 0, worst_normal = 0;
  for (size_t f = 0; f < baked.frames.size(); ++f) {
    ASSERT_EQ(decoded.positions[f].size(), baked.frames[f].size());
    for (size_t v = 0; v < baked.frames[f].size(); ++v)
      for (int c = 0; c < 3; ++c) {
        const double bound = relative_bound * std::max(decoded.extent[c], 1e-6f) + 1e-6;
        const double error = std::abs(decoded.positions[f][v][c] - baked.frames[f][v][c]);
        worst = std::max(worst, error / bound);
        ASSERT_LE(error, bound) << "frame " << f << " vertex " << v << " axis " << c;
        if (!decoded.normals.empty()) {
          const double n = std::abs(decoded.normals[f][v][c] - baked_normals.frames[f][v][c]);
          worst_normal = std::max(worst_normal, n);
          ASSERT_LE(n, normal_bound) << "normal: frame " << f << " vertex " << v;
        }
      }
  }
  std::cout << "  worst error / bound: " << worst
            << (decoded.normals.empty() ? "" : ", worst normal error: ")
            << (decoded.normals.empty() ? "" : std::to_string(worst_normal)) << "\n";
}

TEST(CliVat, EveryFormatDecodesToThePc2WithinItsQuantization) {
  // png16: one step of 65535 per axis; half: 2^-11 of the bounds; float: 1e-6 of the diagonal.
  expect_vat_matches_bake(kTube, {"--format", "png16"}, "0-30", 1.0 / 65535);
  expect_vat_matches_bake(kTube, {"--format", "exr-half", "--normals", "texture"}, "0-30",
                          1.0 / 2048, 1.0 / 1024);
  expect_vat_matches_bake(kTube, {"--format", "exr-float", "--position", "absolute"}, "0-30", 1e-6);
}

TEST(CliVat, WrapsRowsPerFramePaddingAndPackedNormalsDecode) {
  // 2112 vertices in rows of 500: 5 wrap blocks (openvat) or 5 rows a frame (rows).
  expect_vat_matches_bake(kTube, {"--max-width", "500", "--format", "exr-float"}, "3-20", 1e-6);
  expect_vat_matches_bake(kTube,
                          {"--layout", "rows", "--max-width", "500", "--format", "png16",
                           "--normals", "packed", "--pot"},
                          "3-20", 1.0 / 65535, 1.0 / 65535 * 2 + 1e-6);
}

TEST(CliVat, ThousandsOfVerticesWrapInBothLayouts) {
  SKIP_WITHOUT_SHARED_ASSETS();
  // BrainStem: 34,159 vertices on 59 meshes; 4096 columns, 9 blocks.
  const std::string brainstem = (test::shared_assets() / "gltf/BrainStem/BrainStem.glb").string();
  expect_vat_matches_bake(brainstem, {"--format", "exr-float"}, "0-7", 1e-6);
  expect_vat_matches_bake(brainstem, {"--layout", "rows", "--format", "png16"}, "0-7", 1.0 / 65535);
}

TEST(CliVat, TheTextureLimitAndEightBitFormatsAreRefused) {
  test::TempDir dir;
  // One column: 2112 blocks x 61 frames rows.
  auto r = run_skinbake({"vat", kTube, (dir / "v").string(), "--max-width", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("beyond the 8192x8192 limit"), std::string::npos) << r.err;
  r = run_skinbake({"vat", kTube, (dir / "v").string(), "--max-width", "9000"});
  EXPECT_EQ(r.exit_code, 2);
  r = run_skinbake({"vat", kTube, (dir / "v").string(), "--format", "png"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("8 bits per channel are too coarse"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "v"));  // refused before anything was made
}

TEST(CliVat, OpenVatRemapInfoAndTexelPlacementFollowOpenVat) {
  test::TempDir dir;
  auto r = run_skinbake(
      {"vat", kTube, (dir / "v").string(), "--frames", "0-9", "--max-width", "1000", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "v/tube-remap_info.json");
  const nlohmann::json remap = nlohmann::json::parse(in);
  EXPECT_EQ(remap["os-remap"]["Frames"], 10);
  ASSERT_EQ(remap["os-remap"]["Min"].size(), 3u);
  ASSERT_EQ(remap["os-remap"]["Max"].size(), 3u);
  // Slot k = V - 1 - v: the last vertex is the first texel; 2112 = 2 x 1000 + 112.
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, (dir / "v/tube.glb").string()));
  const auto uv = attribute<2>(model, model.meshes[0].primitives[0], "TEXCOORD_1");
  ASSERT_EQ(uv.size(), 2112u);
  const float w = 1000, h = 30;  // 3 blocks x 10 frames
  EXPECT_FLOAT_EQ(uv[2111].x, 0.5f / w);
  EXPECT_FLOAT_EQ(uv[2111].y, 0.5f / h);
  EXPECT_FLOAT_EQ(uv[0].x, (2111 % 1000 + 0.5f) / w);  // slot 2111: block 2, column 111
  EXPECT_FLOAT_EQ(uv[0].y, (2 * 10 + 0.5f) / h);
}

}  // namespace
}  // namespace skinbake
