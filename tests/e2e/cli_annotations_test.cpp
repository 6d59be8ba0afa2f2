// render --annotations / --coco: keypoints where the camera puts the joints (computed here from
// the asset, the manifest's camera and the file's own K and R|t), visibility against the depth
// of what was drawn (a joint behind a quad, one off screen), and the COCO file's structure.
#include <filesystem>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "anim/frame_range.h"
#include "anim/pose.h"
#include "anim/sampler.h"
#include "gltf_builder.h"
#include "import/load_scene.h"
#include "support/image_read.h"
#include "support/run_command.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::run_skinbake;

const std::string kTube = (test::source_dir() / "examples/tube/tube.gltf").string();

json read_json(const fs::path& path) {
  return json::parse(test::read_file(path));
}

TEST(CliAnnotations, KeypointsAreTheProjectedJointsInBothCameraConventions) {
  test::TempDir dir;
  const auto ok =
      run_skinbake({"render", kTube, (dir / "f").string(), "--size", "160x120", "--frames", "0-20",
                    "--annotations", "--coco", (dir / "coco.json").string(), "--quiet"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  Diagnostics diagnostics;
  const Scene scene = load_scene(kTube, diagnostics);
  const json manifest = read_json(dir / "f/manifest.json");
  // The renderer's camera, rebuilt from the manifest: an independent projection.
  const json& cam = manifest["camera"];
  auto v3 = [](const json& a) { return glm::dvec3(a[0], a[1], a[2]); };
  const glm::dmat4 view = glm::lookAt(v3(cam["position"]), v3(cam["target"]), v3(cam["up"]));
  const glm::dmat4 projection =
      glm::perspective(glm::radians(cam["fov_y"].get<double>()), 160.0 / 120.0, 0.01, 100.0);
  double worst = 0;
  for (int frame = 0; frame <= 20; ++frame) {
    const json labels = read_json(dir / fmt::format("f/annotations/frame_{:04d}.json", frame));
    const json& c = labels["camera"];
    const std::vector<glm::dmat4> globals =
        global_matrices(scene, sample_clip(scene, scene.clips[0], frame / 30.0));
    ASSERT_EQ(labels["keypoints"].size(), scene.skins[0].joints.size());
    for (size_t k = 0; k < scene.skins[0].joints.size(); ++k) {
      const json& point = labels["keypoints"][k];
      const glm::dvec3 world = glm::dvec3(globals[scene.skins[0].joints[k]][3]);
      EXPECT_NEAR(glm::length(v3(point["world"]) - world), 0.0, 1e-9);
      // OpenCV: x_cam = R x + t; u = fx x/z + cx.
      const json& cv = c["world_to_camera_opencv"];
      glm::dvec3 xc = v3(cv["t"]);
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) xc[row] += cv["R"][row][col].get<double>() * world[col];
      const double u = c["fx"].get<double>() * xc.x / xc.z + c["cx"].get<double>();
      const double v = c["fy"].get<double>() * xc.y / xc.z + c["cy"].get<double>();
      worst = std::max({worst, std::abs(u - point["pixel"][0].get<double>()),
                        std::abs(v - point["pixel"][1].get<double>())});
      // OpenGL: the same point through the renderer's own view and projection.
      const glm::dvec4 clip = projection * view * glm::dvec4(world, 1.0);
      const double gl_u = (clip.x / clip.w * 0.5 + 0.5) * 160;
      const double gl_v = (0.5 - clip.y / clip.w * 0.5) * 120;
      EXPECT_NEAR(gl_u, point["pixel"][0].get<double>(), 0.01);
      EXPECT_NEAR(gl_v, point["pixel"][1].get<double>(), 0.01);
      const json& gl = c["world_to_camera_opengl"];
      EXPECT_NEAR(gl["t"][1].get<double>(), -cv["t"][1].get<double>(), 1e-12);
      EXPECT_NEAR(gl["t"][2].get<double>(), -cv["t"][2].get<double>(), 1e-12);
    }
  }
  EXPECT_LE(worst, 0.01);
  const json coco = read_json(dir / "coco.json");
  EXPECT_EQ(coco["images"].size(), 21u);
  EXPECT_EQ(coco["annotations"].size(), 21u);
  const json& category = coco["categories"][0];
  EXPECT_EQ(category["keypoints"].size(), 5u);
  EXPECT_EQ(category["skeleton"], json({{1, 2}, {2, 3}, {3, 4}, {4, 5}}));  // a chain, 1-based
  const json& first = coco["annotations"][0];
  EXPECT_EQ(first["keypoints"].size(), 15u);
  EXPECT_EQ(first["bbox"].size(), 4u);
  EXPECT_GT(first["area"].get<int>(), 0);
  // And read back by the reference COCO API.
  const fs::path python = fs::path(SKINBAKE_TEST_VENV) / "bin/python";
  if (!fs::exists(python)) {
    GTEST_SKIP() << "pycocotools: no test venv at " << SKINBAKE_TEST_VENV
                 << " (scripts/setup.sh --test makes it)";
  }
  const auto check = test::run_command(
      {python.string(), (test::source_dir() / "tests/e2e/coco_read_back.py").string(),
       (dir / "coco.json").string(), "21", "5"});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("ok"), std::string::npos) << check.out << check.err;
}

// A quad facing +Z skinned to "root"; "behind" 1 m behind its centre, "front" 0.5 m before it,
// "outside" 30 m to the side.
std::string write_quad_with_joints(const fs::path& path) {
  authoring::GltfBuilder b;
  const int root = b.add_node("root");
  for (const auto& [name, t] :
       {std::pair{"behind", glm::dvec3(0, 0, -1)}, std::pair{"front", glm::dvec3(0.2, 0.1, 0.5)},
        std::pair{"outside", glm::dvec3(30, 0, 0)}}) {
    const int node = b.add_node(name, root);
    b.model.nodes[node].translation = {t.x, t.y, t.z};
  }
  tinygltf::Skin skin;
  skin.joints = {0, 1, 2, 3};
  b.model.skins.push_back(skin);
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = b.add_vec3({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, true);
  prim.attributes["NORMAL"] = b.add_vec3({{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}});
  prim.attributes["JOINTS_0"] =
      b.add_joints_u8({{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}});
  prim.attributes["WEIGHTS_0"] =
      b.add_vec4({{1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}, {1, 0, 0, 0}});
  prim.indices = b.add_indices({0, 1, 2, 0, 2, 3});
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  b.model.meshes.push_back(mesh);
  const int node = b.add_node("quad");
  b.model.nodes[node].mesh = 0;
  b.model.nodes[node].skin = 0;
  b.write(path.string());
  return path.string();
}

TEST(CliAnnotations, VisibilityIsOccludedBehindTheMeshAndZeroOffScreen) {
  test::TempDir dir;
  const std::string quad = write_quad_with_joints(dir / "quad.gltf");
  const auto r = run_skinbake({"render", quad, (dir / "f").string(), "--size", "96x96", "--camera",
                               "front", "--annotations", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json labels = read_json(dir / "f/annotations/frame_0000.json");
  std::map<std::string, int> visibility;
  for (const json& k : labels["keypoints"]) visibility[k["name"]] = k["visibility"];
  EXPECT_EQ(visibility["root"], 2);     // on the quad's surface: within the epsilon
  EXPECT_EQ(visibility["front"], 2);    // in front of it
  EXPECT_EQ(visibility["behind"], 1);   // the quad is nearer at its pixel
  EXPECT_EQ(visibility["outside"], 0);  // off the image
  // The quad fills the middle of the image: its box, and the 3D box at z = 0.
  const json& box = labels["bbox_2d"];
  EXPECT_NEAR(box[0].get<double>() + box[2].get<double>() / 2, 48, 1.0);
  EXPECT_NEAR(labels["bbox_3d"]["min"][2].get<double>(), 0.0, 1e-6);
  // A selection in another order; an unknown joint is exit 2.
  auto sel =
      run_skinbake({"render", quad, (dir / "g").string(), "--size", "32x32", "--keypoint-joints",
                    "outside,root", "--coco", (dir / "c.json").string(), "--quiet"});
  ASSERT_EQ(sel.exit_code, 0) << sel.err;
  const json coco = read_json(dir / "c.json");
  EXPECT_EQ(coco["categories"][0]["keypoints"], json({"outside", "root"}));
  EXPECT_EQ(coco["categories"][0]["skeleton"], json({{2, 1}}));
  sel = run_skinbake(
      {"render", quad, (dir / "h").string(), "--keypoint-joints", "nope", "--annotations"});
  EXPECT_EQ(sel.exit_code, 2);
  sel = run_skinbake(
      {"render", quad, (dir / "h").string(), "--coco", (dir / "d.json").string(), "--resume"});
  EXPECT_EQ(sel.exit_code, 2);
}

TEST(CliAnnotations, LabelsAndDepthAreTheSameAtEveryMsaaSetting) {
  // The eye distance that visibility, the silhouette box and EXR's Z come from is drawn at pixel
  // centres, never averaged across MSAA samples (renderer.cpp): a silhouette pixel's mean of
  // surface and background is no depth, and made joints there occluded. Every label file and
  // every Z value at --msaa 4 equals --msaa 1's, while the colour differs. The previous build's
  // labels differed in all 21 files here (the silhouette area by up to a fifth).
  test::TempDir dir;
  auto render = [&](const char* msaa) {
    const fs::path out = dir / fmt::format("msaa{}", msaa);
    const auto r =
        run_skinbake({"render", kTube, out.string(), "--size", "160x120", "--frames", "0-20",
                      "--msaa", msaa, "--annotations", "--format", "exr", "--depth", "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  };
  const fs::path single = render("1"), multi = render("4");
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(single / "annotations")) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(test::read_file(entry.path()), test::read_file(multi / "annotations" / name)) << name;
    ++compared;
  }
  EXPECT_EQ(compared, 21);
  for (const char* frame : {"frame_0000.exr", "frame_0010.exr", "frame_0020.exr"}) {
    const test::ReadImage a = test::read_image(single / frame), b = test::read_image(multi / frame);
    ASSERT_EQ(a.channels, 5);
    ASSERT_EQ(b.channels, 5);
    size_t colour_differs = 0, surface = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        ASSERT_EQ(a.at(x, y, 4), b.at(x, y, 4)) << frame << " Z at " << x << "," << y;
        surface += a.at(x, y, 4) > 0.0f;
        colour_differs += a.at(x, y, 0) != b.at(x, y, 0);
      }
    EXPECT_GT(surface, 500u) << frame;
    EXPECT_GT(colour_differs, 20u) << frame;  // the silhouette's antialiased edge
  }
}

// The camera centre of an annotation file: C = -R^T t (OpenCV's R|t).
glm::dvec3 camera_centre(const json& labels) {
  const json& cv = labels["camera"]["world_to_camera_opencv"];
  glm::dvec3 c(0.0);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      c[col] -= cv["R"][row][col].get<double>() * cv["t"][row].get<double>();
  return c;
}

TEST(CliAnnotations, OrbitTurnsAtItsRateAndJitterIsDeterministicPerSeed) {
  test::TempDir dir;
  auto render = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"render",   kTube, (dir / out).string(), "--size", "32x32",
                                     "--frames", "0-9", "--annotations",      "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_skinbake(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  };
  auto labels = [&](const std::string& out, int frame) {
    return read_json(dir / fmt::format("{}/annotations/frame_{:04d}.json", out, frame));
  };
  // 90 degrees a second at 30 fps: 3 degrees a frame, 10 degrees above the horizon.
  render("orbit", {"--camera", "orbit:90,10"});
  const json manifest = read_json(dir / "orbit/manifest.json");
  const glm::dvec3 target(manifest["camera"]["target"][0], manifest["camera"]["target"][1],
                          manifest["camera"]["target"][2]);
  for (int frame = 0; frame <= 9; ++frame) {
    const glm::dvec3 d = camera_centre(labels("orbit", frame)) - target;
    const double azimuth = glm::degrees(std::atan2(d.x, d.z));
    const double elevation = glm::degrees(std::asin(d.y / glm::length(d)));
    EXPECT_NEAR(azimuth, 3.0 * frame, 1e-6) << frame;
    EXPECT_NEAR(elevation, 10.0, 1e-6) << frame;
  }
  // Jitter: the same seed gives the same cameras, another seed others; offsets near sigma.
  render("a", {"--camera", "front", "--camera-jitter", "7,0.05,2"});
  render("b", {"--camera", "front", "--camera-jitter", "7,0.05,2"});
  render("c", {"--camera", "front", "--camera-jitter", "8,0.05,2"});
  render("still", {"--camera", "front"});
  double spread = 0;
  for (int frame = 0; frame <= 9; ++frame) {
    EXPECT_EQ(labels("a", frame)["camera"], labels("b", frame)["camera"]) << frame;
    EXPECT_NE(labels("a", frame)["camera"], labels("c", frame)["camera"]) << frame;
    const glm::dvec3 still = camera_centre(labels("still", frame));
    spread += glm::length(camera_centre(labels("a", frame)) - still) / glm::length(still - target);
  }
  // |offset| / distance for a 3D normal of sigma 0.05 averages 0.05 * 1.6.
  EXPECT_GT(spread / 10, 0.02);
  EXPECT_LT(spread / 10, 0.2);
  EXPECT_EQ(
      run_skinbake({"render", kTube, (dir / "x").string(), "--camera", "orbit:fast"}).exit_code, 2);
  EXPECT_EQ(
      run_skinbake({"render", kTube, (dir / "x").string(), "--camera-jitter", "-1"}).exit_code, 2);
}

TEST(CliAnnotations, TheMixamoMappingGivesCoco17KeypointsOnAMixamoRig) {
  SKIP_WITHOUT_SHARED_ASSETS();
  test::TempDir dir;
  const std::string trooper =
      (test::shared_assets() / "collada/stormtrooper/stormtrooper.dae").string();
  const std::string mapping =
      "@" + (test::source_dir() / "examples/keypoints/mixamo_coco17.json").string();
  const auto r = run_skinbake({"render", trooper, (dir / "f").string(), "--size", "128x128",
                               "--frames", "0-3", "--keypoint-joints", mapping, "--annotations",
                               "--coco", (dir / "coco.json").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The rig (joints named mixamorig_*) has no eye joints: a warning names them.
  EXPECT_NE(r.err.find("left_eye (LeftEye), right_eye (RightEye)"), std::string::npos) << r.err;
  const json coco = read_json(dir / "coco.json");
  const json& category = coco["categories"][0];
  ASSERT_EQ(category["keypoints"].size(), 17u);
  EXPECT_EQ(category["keypoints"][0], "nose");
  EXPECT_EQ(category["keypoints"][16], "right_ankle");
  EXPECT_EQ(category["skeleton"].size(), 19u);  // COCO's own person skeleton
  EXPECT_EQ(category["skeleton"][0], json({16, 14}));
  // Each mapped keypoint is its joint; unmapped ones (nose, eyes, ears) are v = 0, no position.
  Diagnostics diagnostics;
  const Scene scene = load_scene(trooper, diagnostics);
  const std::vector<glm::dmat4> globals =
      global_matrices(scene, sample_clip(scene, scene.clips[0], 2 / 30.0));
  const json labels = read_json(dir / "f/annotations/frame_0002.json");
  std::map<std::string, std::string> joint_of = {{"left_shoulder", "mixamorig_LeftArm"},
                                                 {"right_knee", "mixamorig_RightLeg"},
                                                 {"left_ankle", "mixamorig_LeftFoot"}};
  for (const json& k : labels["keypoints"]) {
    const std::string name = k["name"];
    if (name == "nose" || name.find("eye") != std::string::npos ||
        name.find("ear") != std::string::npos) {
      EXPECT_EQ(k["visibility"], 0) << name;
      EXPECT_TRUE(k["world"].is_null()) << name;
      continue;
    }
    ASSERT_FALSE(k["world"].is_null()) << name;
    if (!joint_of.count(name)) continue;
    int node = -1;
    for (size_t n = 0; n < scene.nodes.size(); ++n)
      if (scene.nodes[n].name == joint_of[name]) node = static_cast<int>(n);
    ASSERT_GE(node, 0) << joint_of[name];
    const glm::dvec3 world(k["world"][0], k["world"][1], k["world"][2]);
    EXPECT_NEAR(glm::length(world - glm::dvec3(globals[node][3])), 0.0, 1e-9) << name;
  }
  const fs::path python = fs::path(SKINBAKE_TEST_VENV) / "bin/python";
  if (!fs::exists(python)) GTEST_SKIP() << "pycocotools: no test venv at " << SKINBAKE_TEST_VENV;
  const auto check = test::run_command(
      {python.string(), (test::source_dir() / "tests/e2e/coco_read_back.py").string(),
       (dir / "coco.json").string(), "4", "17"});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

TEST(CliAnnotations, ABrokenKeypointMappingIsExitTwoNamingIt) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[", "is not valid JSON"},
      {R"({"keypoints": [{"name": "a"}]})", "keypoints[0] is not"},
      {R"({"keypoints": [{"name": "a", "joint": "root"}], "skeleton": [[1, 2]]})",
       "skeleton[0] is not a pair of keypoint numbers 1..1"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path file = dir / fmt::format("map{}.json", i);
    test::write_file(file, cases[i].first);
    const auto r = run_skinbake({"render", kTube, (dir / "out").string(), "--keypoint-joints",
                                 "@" + file.string(), "--annotations", "--quiet"});
    EXPECT_EQ(r.exit_code, 2) << cases[i].first;
    EXPECT_NE(r.err.find(cases[i].second), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace skinbake
