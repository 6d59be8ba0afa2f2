// Every COLLADA file in ../shared/assets/collada: loads (or, for the two that Assimp 5.2 cannot
// read, fails with a clear error), lists its joints and clips, CPU-skins every frame to finite
// values, and — where the file's animation starts at its bind pose — gives back the stored mesh.
#include <cmath>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "anim/frame_range.h"
#include "anim/pose.h"
#include "anim/sampler.h"
#include "core/error.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "support/gltf_json.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

std::vector<std::filesystem::path> dae_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(test::shared_assets() / "collada"))
    if (entry.path().extension() == ".dae") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Read from the file's text, independently of Assimp: the skin's joint names and its
// bind_shape_matrix (row-major).
std::vector<std::string> controller_joint_names(const std::string& text) {
  std::smatch m;
  std::vector<std::string> names;
  if (std::regex_search(
          text, m, std::regex("<Name_array[^>]*skin-joints-array[^>]*>([^<]*)</Name_array>"))) {
    std::istringstream in(m[1].str());
    for (std::string name; in >> name;) names.push_back(name);
  }
  return names;
}

glm::dmat4 bind_shape_matrix(const std::string& text) {
  std::smatch m;
  glm::dmat4 bsm(1.0);
  if (std::regex_search(text, m, std::regex("<bind_shape_matrix>([^<]*)</bind_shape_matrix>"))) {
    std::istringstream in(m[1].str());
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) in >> bsm[c][r];
  }
  return bsm;
}

TEST(SharedColladaAssets, AllLoadOrFailClearly) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const auto files = dae_files();
  ASSERT_GE(files.size(), 8u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    Diagnostics diagnostics;
    if (test::assimp_cannot_read(file)) {
      try {
        load_scene(file.string(), diagnostics);
        ADD_FAILURE() << "expected an InputError";
      } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": Assimp could not read it: ", 0),
                  0u)
            << e.what();
      }
      continue;
    }
    const Scene scene = load_scene(file.string(), diagnostics);
    ASSERT_EQ(scene.skins.size(), 1u);  // each of these has one skin controller
    std::set<std::string> joints;
    for (int j : scene.skins[0].joints) joints.insert(scene.nodes[j].name);
    const std::string text = test::read_file(file);
    // Every joint the controller names is a joint of the imported skin (names map id -> name
    // the way Blender writes them: the Name_array holds node sids/ids).
    for (const std::string& name : controller_joint_names(text)) {
      bool found = joints.count(name) > 0;
      for (const std::string& j : joints) found = found || name.ends_with(j) || j.ends_with(name);
      EXPECT_TRUE(found) << "controller joint '" << name << "' is missing from the skin";
    }
    const bool animated = text.find("<library_animations>") != std::string::npos;
    EXPECT_EQ(!scene.clips.empty(), animated);

    for (const Clip& clip : scene.clips) {
      const FrameRange range = frame_range(clip.duration, 30.0, "");
      size_t bad = 0;
      for (int frame = range.first; frame <= range.last; ++frame)
        for (const SkinnedVertices& mesh :
             cpu_pose_meshes(scene, sample_clip(scene, clip, range.time(frame))))
          for (const glm::vec3& p : mesh.positions)
            bad += !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z);
      EXPECT_EQ(bad, 0u) << "clip '" << clip.name << "'";
    }
  }
}

// Max distance between two vertex sets, relative to the first one's bounding-box diagonal.
double relative_distance(const std::vector<glm::vec3>& a, const std::vector<glm::dvec3>& b) {
  glm::dvec3 lo(1e300), hi(-1e300);
  double worst = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    lo = glm::min(lo, b[i]), hi = glm::max(hi, b[i]);
    worst = std::max(worst, glm::length(glm::dvec3(a[i]) - b[i]));
  }
  return worst / std::max(glm::length(hi - lo), 1e-12);
}

TEST(SharedColladaAssets, RestAndFirstFrameAgainstTheStoredMesh) {
  SKIP_WITHOUT_SHARED_ASSETS();
  // The stored mesh in world space is root * bind_shape_matrix * v (root: Assimp's up-axis and
  // unit conversion), computed here without Assimp's offset matrices. Which files' rest pose and
  // first frame sit at the bind pose was found by running this test; it is documented in README.
  // stormtrooper's visual scene holds a pose away from its bind pose (off by about 0.19 of the
  // diagonal); only RiggedSimple's animation starts at the bind pose.
  const std::set<std::string> rest_at_bind = {"CesiumMan.dae", "RiggedFigure.dae",
                                              "RiggedSimple.dae", "box_nested_animation.dae",
                                              "simpleBone.dae"};
  const std::set<std::string> first_frame_at_bind = {"RiggedSimple.dae"};
  for (const auto& file : dae_files()) {
    if (test::assimp_cannot_read(file)) continue;
    SCOPED_TRACE(file.string());
    Diagnostics diagnostics;
    const Scene scene = load_scene(file.string(), diagnostics);
    const glm::dmat4 to_world =
        global_matrices(scene, rest_pose(scene))[0] * bind_shape_matrix(test::read_file(file));
    std::vector<glm::dvec3> stored;
    for (const glm::vec3& v : scene.meshes[0].positions)
      stored.emplace_back(to_world * glm::dvec4(v, 1.0));

    const double rest =
        relative_distance(cpu_pose_meshes(scene, rest_pose(scene))[0].positions, stored);
    EXPECT_EQ(rest <= 1e-5, rest_at_bind.count(file.filename().string()) > 0)
        << "rest pose off by " << rest;
    if (scene.clips.empty()) continue;
    const Clip& clip = scene.clips[0];
    double first_key = clip.duration;
    for (const Channel& c : clip.channels)
      first_key = std::min(first_key, static_cast<double>(c.times.front()));
    const double first = relative_distance(
        cpu_pose_meshes(scene, sample_clip(scene, clip, first_key))[0].positions, stored);
    EXPECT_EQ(first <= 1e-5, first_frame_at_bind.count(file.filename().string()) > 0)
        << "first frame (t = " << first_key << ") off by " << first;
  }
}

}  // namespace
}  // namespace skinbake

namespace skinbake {
namespace {

// Largest distance, over the frames at 30 fps, between a COLLADA asset and its glTF twin, as a
// fraction of the glTF frame's bounding-box diagonal. Vertex orders differ (Assimp merges
// vertices), so each COLLADA vertex is paired with the nearest glTF vertex at frame 0.
double twin_distance(const std::string& dae, const std::string& gltf) {
  Diagnostics diagnostics;
  const Scene a = load_scene(dae, diagnostics), b = load_scene(gltf, diagnostics);
  const FrameRange range = frame_range(b.clips.at(0).duration, 30.0, "");
  auto posed = [&](const Scene& scene, int frame) {
    return cpu_pose_meshes(scene, sample_clip(scene, scene.clips.at(0), range.time(frame)))
        .at(0)
        .positions;
  };
  const std::vector<glm::vec3> a0 = posed(a, 0), b0 = posed(b, 0);
  std::vector<size_t> pair(a0.size());
  for (size_t i = 0; i < a0.size(); ++i) {
    double best = INFINITY;
    for (size_t j = 0; j < b0.size(); ++j)
      if (const double d = glm::distance(a0[i], b0[j]); d < best) best = d, pair[i] = j;
  }
  double worst = 0.0;
  for (int frame = range.first; frame <= range.last; ++frame) {
    const std::vector<glm::vec3> pa = posed(a, frame), pb = posed(b, frame);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const glm::vec3& p : pb) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diagonal = glm::distance(lo, hi);
    for (size_t i = 0; i < pa.size(); ++i)
      worst = std::max(worst, glm::distance(glm::dvec3(pa[i]), glm::dvec3(pb[pair[i]])) / diagonal);
  }
  return worst;
}

TEST(SharedColladaAssets, RiggedSimpleEqualsItsGltfTwinOnEveryFrame) {
  // Matrix keys at 0.042, 1.042 and 2.083 s: element-wise interpolation was 2.1e-2 of the
  // diagonal off half-way between them; decomposed keys agree with the glTF's TRS keys.
  SKIP_WITHOUT_SHARED_ASSETS();
  const auto dir = test::shared_assets();
  const double distance = twin_distance((dir / "collada/RiggedSimple/RiggedSimple.dae").string(),
                                        (dir / "gltf/RiggedSimple/RiggedSimple.gltf").string());
  RecordProperty("max_distance_over_diagonal", fmt::format("{:.3g}", distance));
  EXPECT_LE(distance, 1e-5);
}

}  // namespace
}  // namespace skinbake
