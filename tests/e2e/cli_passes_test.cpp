// render --passes through the real binary: depth, normal and uv on a tilted plane against the
// ray-plane intersection computed here; the joint pass on the four-triangle weights rig and on a
// quad whose weights cross over its middle; ids that MSAA never averages, and passes that do not
// depend on --msaa.
#include <cmath>
#include <iostream>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "gltf_builder.h"
#include "support/image_read.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"
#include "support/weights_rig.h"

namespace skinbake {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::run_skinbake;

json read_json(const fs::path& path) {
  return json::parse(test::read_file(path));
}

// The plane z = -0.5 x over x, y in [-1, 1], facing +Z (tilted towards +X), with u = (x + 1) / 2
// and v = (y + 1) / 2, skinned to one joint at rest.
std::string write_tilted_plane(const fs::path& path) {
  authoring::GltfBuilder b;
  const int root = b.add_node("root");
  tinygltf::Skin skin;
  skin.joints = {root};
  b.model.skins.push_back(skin);
  std::vector<glm::vec3> positions;
  std::vector<glm::vec2> uvs;
  for (const glm::vec2& c :
       {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
    positions.emplace_back(c.x, c.y, -0.5f * c.x);
    uvs.emplace_back((c.x + 1) / 2, (c.y + 1) / 2);
  }
  const glm::vec3 n = glm::normalize(glm::vec3(0.5f, 0.0f, 1.0f));
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = b.add_vec3(positions, true);
  prim.attributes["NORMAL"] = b.add_vec3({n, n, n, n});
  prim.attributes["TEXCOORD_0"] = b.add_vec2(uvs);
  prim.attributes["JOINTS_0"] =
      b.add_joints_u8({{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}});
  prim.attributes["WEIGHTS_0"] =
      b.add_vec4({{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}});
  prim.indices = b.add_indices({0, 1, 2, 0, 2, 3});
  tinygltf::Mesh mesh;
  mesh.name = "plane";
  mesh.primitives.push_back(prim);
  b.model.meshes.push_back(mesh);
  const int node = b.add_node("plane_node");
  b.model.nodes[node].mesh = 0;
  b.model.nodes[node].skin = 0;
  b.write(path.string());
  return path.string();
}

// A camera 4 m up +Z looking at the origin, 40 degrees vertical, as a --cameras file.
std::string write_front_camera(const fs::path& path) {
  test::write_file(path, R"({"cameras": [{"name": "cam", "position": [0, 0, 4],
                             "target": [0, 0, 0], "up": [0, 1, 0], "fov": 40}]})");
  return path.string();
}

TEST(CliPasses, DepthNormalAndUvOnAKnownPlaneMatchTheRayIntersection) {
  test::TempDir dir;
  const std::string plane = write_tilted_plane(dir / "plane.gltf");
  const auto r = run_skinbake({"render", plane, (dir / "out").string(), "--cameras",
                               write_front_camera(dir / "cam.json"), "--size", "200x150", "--msaa",
                               "1", "--passes", "depth,normal,joint,mesh,uv", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = dir / "out/cam";
  const test::ReadImage depth = test::read_image(out / "frame_0000.depth.exr");
  const test::ReadImage normal = test::read_image(out / "frame_0000.normal.exr");
  const test::ReadImage uv = test::read_image(out / "frame_0000.uv.exr");
  const test::ReadImage mesh = test::read_image(out / "frame_0000.mesh.png", true);
  ASSERT_EQ(depth.channels, 1);
  ASSERT_EQ(normal.channels, 3);
  ASSERT_EQ(uv.channels, 2);
  const double fy = 150 * 0.5 / std::tan(glm::radians(20.0)), fx = fy, cx = 100, cy = 75;
  const glm::dvec3 expected_normal = glm::normalize(glm::dvec3(0.5, 0, 1));
  int on_plane = 0, background = 0;
  double worst_depth = 0, worst_normal = 0, worst_uv = 0;
  for (int y = 0; y < 150; ++y) {
    for (int x = 0; x < 200; ++x) {
      // The ray through the pixel centre, in world space: from (0, 0, 4) along (dx, dy, -1).
      const double dx = (x + 0.5 - cx) / fx, dy = -(y + 0.5 - cy) / fy;
      const double t = 4.0 / (1.0 - 0.5 * dx);  // 4 - t = -0.5 t dx: where it meets the plane
      const glm::dvec3 hit(t * dx, t * dy, 4.0 - t);
      const bool inside = std::abs(hit.x) < 0.97 && std::abs(hit.y) < 0.97;
      const bool outside = std::abs(hit.x) > 1.03 || std::abs(hit.y) > 1.03;
      if (inside) {
        ++on_plane;
        EXPECT_EQ(std::lround(mesh.at(x, y, 0) * 65535), 1) << x << "," << y;
        worst_depth = std::max(worst_depth, std::abs(depth.at(x, y, 0) - t));  // camera z = t
        for (int c = 0; c < 3; ++c)
          worst_normal = std::max(worst_normal, std::abs(normal.at(x, y, c) - expected_normal[c]));
        worst_uv = std::max({worst_uv, std::abs(uv.at(x, y, 0) - (hit.x + 1) / 2),
                             std::abs(uv.at(x, y, 1) - (hit.y + 1) / 2)});
      } else if (outside) {
        ++background;
        EXPECT_EQ(depth.at(x, y, 0), 0.0f);
        EXPECT_EQ(mesh.at(x, y, 0), 0.0f);
        EXPECT_EQ(normal.at(x, y, 2), 0.0f);
      }
    }
  }
  EXPECT_GT(on_plane, 5000);
  EXPECT_GT(background, 5000);
  EXPECT_LE(worst_depth, 1e-4) << "metres";
  EXPECT_LE(worst_normal, 1e-5);
  EXPECT_LE(worst_uv, 1e-5);
  const json manifest = read_json(out / "manifest.json");
  EXPECT_EQ(manifest["passes"]["names"], json({"depth", "normal", "joint", "mesh", "uv"}));
  EXPECT_EQ(manifest["frames"][0]["passes"]["depth"]["file"], "frame_0000.depth.exr");
  const json palette = read_json(out / "mesh_palette.json");
  EXPECT_EQ(palette["ids"][1]["name"], "plane");
  EXPECT_EQ(palette["ids"][1]["node"], "plane_node");
  std::cout << fmt::format("worst: depth {:.2e} m, normal {:.2e}, uv {:.2e} over {} pixels\n",
                           worst_depth, worst_normal, worst_uv, on_plane);
}

int id_at(const fs::path& dir, const std::string& file, glm::dvec3 p) {
  const test::ReadImage image = test::read_image(dir / file, true);
  const glm::ivec2 at = test::manifest_pixel(dir, image.width, image.height, p);
  return static_cast<int>(std::lround(image.at(at.x, at.y, 0) * 65535));
}

std::set<int> ids_in(const fs::path& file) {
  const test::ReadImage image = test::read_image(file, true);
  std::set<int> ids;
  for (float v : image.pixels) ids.insert(static_cast<int>(std::lround(v * 65535)));
  return ids;
}

TEST(CliPasses, JointPassCarriesEachTrianglesDominantJointAndMsaaNeverAveragesIds) {
  test::TempDir dir;
  const std::string rig = test::write_rig(dir / "rig.gltf");
  for (const char* msaa : {"1", "4"}) {
    const fs::path out = dir / fmt::format("msaa{}", msaa);
    const auto r = run_skinbake({"render", rig, out.string(), "--camera", "front", "--size",
                                 "320x96", "--msaa", msaa, "--passes", "joint,mesh", "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // A: joint 0; B: joints 0 and 1 at 0.5 each (a tie: the lower id); C: joint 1; D: joint 0
    // (its 0.3 normalized). Ids are joint index + 1: root 1, child 2.
    const int expected[4] = {1, 1, 2, 1};
    for (int t = 0; t < 4; ++t) {
      const glm::dvec3 centroid(test::kCentres[t], -0.8 / 3, 0.0);
      EXPECT_EQ(id_at(out, "frame_0000.joint.png", centroid), expected[t]) << "triangle " << t;
      EXPECT_EQ(id_at(out, "frame_0000.mesh.png", centroid), 1) << "triangle " << t;
    }
    EXPECT_EQ(id_at(out, "frame_0000.joint.png", glm::dvec3(0, 0, 0)), 0);  // between triangles
    // Every pixel holds an id that exists: edge pixels are one sample's id, never a mean.
    EXPECT_EQ(ids_in(out / "frame_0000.joint.png"), std::set<int>({0, 1, 2})) << msaa;
    EXPECT_EQ(ids_in(out / "frame_0000.mesh.png"), std::set<int>({0, 1})) << msaa;
    const json palette = read_json(out / "joint_palette.json");
    EXPECT_EQ(palette["ids"][1]["name"], "root");
    EXPECT_EQ(palette["ids"][2]["name"], "child");
  }
}

TEST(CliPasses, TheDominantJointChangesWhereTheInterpolatedWeightsCross) {
  // Left corners all on root, right corners all on child: root wins left of x = 0. A per-corner
  // id (the nearest corner's) would put the boundary elsewhere in each triangle.
  test::TempDir dir;
  const std::string quad = test::write_two_joint_mesh(
      dir / "quad.gltf", "quad", {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}},
      {{0, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {0, 0, 0, 0}},
      {{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}}, {0, 1, 2, 0, 2, 3});
  const fs::path out = dir / "out";
  const auto r = run_skinbake({"render", quad, out.string(), "--camera", "front", "--size",
                               "256x256", "--msaa", "1", "--passes", "joint", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (double y : {-0.9, -0.5, 0.0, 0.5, 0.9}) {
    for (double x : {-0.9, -0.5, -0.05}) {
      EXPECT_EQ(id_at(out, "frame_0000.joint.png", {x, y, 0}), 1) << x << "," << y;
      EXPECT_EQ(id_at(out, "frame_0000.joint.png", {-x, y, 0}), 2) << -x << "," << y;
    }
  }
}

TEST(CliPasses, EachPassAloneEqualsItsFileFromTheFullSet) {
  // The draw makes only the targets its passes need (renderer.cpp pass_targets): a pass asked
  // alone, or beside one sharing its target, must give the same bytes as in the full set. The
  // joint pass adds a geometry stage, after which llvmpipe interpolates a few pixels' depth a
  // couple of float steps apart (2.9e-6 m at 3 m on the tube), so each list is compared with the
  // full set of the same stages: with the joint pass, or with every other.
  test::TempDir dir;
  const std::string tube = (test::source_dir() / "examples/tube/tube.gltf").string();
  for (const char* msaa : {"1", "4"}) {
    auto render = [&](const std::string& passes) {
      const fs::path out = dir / fmt::format("{}-{}", passes, msaa);
      const auto r = run_skinbake({"render", tube, out.string(), "--size", "64x48", "--frames",
                                   "0-2", "--msaa", msaa, "--passes", passes, "--quiet"});
      EXPECT_EQ(r.exit_code, 0) << r.err;
      return out;
    };
    const fs::path all = render("depth,normal,joint,mesh,uv");
    const fs::path all_but_joint = render("depth,normal,mesh,uv");
    for (const char* passes : {"depth", "normal", "mesh", "uv", "joint", "joint,uv"}) {
      const fs::path some = render(passes);
      const fs::path full = std::string(passes).find("joint") == 0 ? all : all_but_joint;
      int compared = 0;
      for (const auto& entry : fs::directory_iterator(some)) {
        const std::string name = entry.path().filename().string();
        if (name == "manifest.json") continue;  // it lists the passes asked for
        EXPECT_EQ(test::read_file(entry.path()), test::read_file(full / name))
            << name << " of --passes " << passes << " --msaa " << msaa;
        ++compared;
      }
      EXPECT_GE(compared, 6) << passes;  // 3 frames, each with at least one pass file
    }
  }
}

TEST(CliPasses, PassesAreTheSameAtEveryMsaaSetting) {
  // With MSAA the passes are a single-sampled draw of their own (renderer.cpp), whose program
  // computes them with the code a render without MSAA runs and stops there (no colour): every
  // pass file equals the --msaa 1 one byte for byte, while the
  // colour frames differ (MSAA did apply). Passes taken from one of several samples, as before,
  // differed in every file of this render.
  test::TempDir dir;
  const std::string tube = (test::source_dir() / "examples/tube/tube.gltf").string();
  auto render = [&](const char* msaa) {
    const fs::path out = dir / fmt::format("msaa{}", msaa);
    const auto r =
        run_skinbake({"render", tube, out.string(), "--size", "64x48", "--frames", "0-2", "--msaa",
                      msaa, "--passes", "depth,normal,joint,mesh,uv", "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  };
  const fs::path single = render("1"), multi = render("4");
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(single)) {
    const std::string name = entry.path().filename().string();
    if (name == "manifest.json") continue;
    const bool colour = name.find('.') == name.rfind('.') && name.rfind("frame_", 0) == 0;
    if (colour) {
      EXPECT_NE(test::read_file(entry.path()), test::read_file(multi / name)) << name;
    } else {
      EXPECT_EQ(test::read_file(entry.path()), test::read_file(multi / name)) << name;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 3 * 5 + 2);  // five passes a frame, and the two palettes
  for (const fs::path& out : {single, multi})
    EXPECT_EQ(read_json(out / "manifest.json")["passes"]["sampling"], "pixel centre") << out;
}

TEST(CliPasses, BadPassListsAreRefusedAndShardsMergeWithTheirPasses) {
  test::TempDir dir;
  const std::string tube = (test::source_dir() / "examples/tube/tube.gltf").string();
  auto bad = run_skinbake({"render", tube, (dir / "x").string(), "--passes", "depth,albedo"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("'albedo' is not a pass"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "x"));
  // Two shards and a merge are the single run, passes included, byte for byte.
  std::vector<std::string> common = {
      "--size", "64x48", "--frames", "0-5", "--passes", "depth,normal,joint,mesh,uv", "--quiet"};
  auto render = [&](const fs::path& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"render", tube, out.string()};
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_skinbake(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  render(dir / "one", {});
  render(dir / "parts", {"--shard", "0/2"});
  render(dir / "parts", {"--shard", "1/2"});
  const auto merged =
      run_skinbake({"merge", (dir / "parts/manifest.json").string(), (dir / "parts").string()});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  for (const auto& entry : fs::directory_iterator(dir / "one")) {
    const fs::path name = entry.path().filename();
    EXPECT_EQ(test::read_file(entry.path()), test::read_file(dir / "parts" / name)) << name;
  }
  // A pass file gone: the merge refuses (exit 2), and --resume draws that frame again.
  fs::remove(dir / "one/frame_0003.uv.exr");
  fs::remove(dir / "parts/frame_0003.uv.exr");
  fs::remove(dir / "parts/manifest.json");
  const auto missing =
      run_skinbake({"merge", (dir / "parts/manifest.json").string(), (dir / "parts").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("frame_0003.uv.exr"), std::string::npos) << missing.err;
  const auto resumed =
      run_skinbake({"render", tube, (dir / "one").string(), "--size", "64x48", "--frames", "0-5",
                    "--passes", "depth,normal,joint,mesh,uv", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("1 frames rendered, 5 skipped"), std::string::npos) << resumed.out;
  EXPECT_TRUE(fs::exists(dir / "one/frame_0003.uv.exr"));
}

}  // namespace
}  // namespace skinbake
