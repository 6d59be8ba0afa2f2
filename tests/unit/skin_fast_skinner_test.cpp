// The fast CPU skinner against the double-precision reference: hand rigs with normals, morph
// targets and rigid meshes, then every frame of every clip of every shared asset, within 1e-6 of
// each frame's bounding-box diagonal.
#include "skin/fast_skinner.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "anim/frame_range.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "skin/morph.h"
#include "support/checked_frames.h"
#include "support/gltf_json.h"
#include "support/morph_assets.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

// Largest distance between the fast skinner's frame and the reference's, over the diagonal of the
// reference's bounding box; normals compared by largest component difference.
struct Agreement {
  double position = 0, normal = 0;
};

Agreement compare(const Scene& scene, const Pose& pose, const FrameVertices& fast) {
  const std::vector<SkinnedVertices> reference = cpu_pose_meshes(scene, pose);
  glm::dvec3 lo(1e300), hi(-1e300);
  double worst = 0, worst_normal = 0;
  size_t at = 0;
  for (const SkinnedVertices& mesh : reference) {
    for (size_t v = 0; v < mesh.positions.size(); ++v, ++at) {
      lo = glm::min(lo, glm::dvec3(mesh.positions[v]));
      hi = glm::max(hi, glm::dvec3(mesh.positions[v]));
      worst = std::max(worst,
                       glm::length(glm::dvec3(mesh.positions[v]) - glm::dvec3(fast.positions[at])));
      if (!mesh.normals.empty() && !fast.normals.empty()) {
        const glm::vec3 d = glm::abs(mesh.normals[v] - fast.normals[at]);
        worst_normal = std::max<double>(worst_normal, std::max({d.x, d.y, d.z}));
      }
    }
  }
  const double diagonal = glm::length(hi - lo);
  return {diagonal > 0 ? worst / diagonal : worst, worst_normal};
}

// The tests' bounds on a fast frame: positions within 1e-6 of the reference's diagonal and, with
// `normals`, every normal component within 1e-5 of the reference's.
void expect_like_reference(const Scene& scene, const Pose& pose, const FrameVertices& fast,
                           bool normals) {
  const Agreement a = compare(scene, pose, fast);
  EXPECT_LE(a.position, 1e-6);
  if (normals) {
    EXPECT_LE(a.normal, 1e-5);
  }
}

// (normals, kernel) for every kernel build this CPU runs.
std::vector<std::pair<bool, CpuKernel>> every_kernel_with_and_without_normals() {
  std::vector<std::pair<bool, CpuKernel>> cases;
  for (CpuKernel kernel : supported_cpu_kernels())
    for (bool normals : {false, true}) cases.emplace_back(normals, kernel);
  return cases;
}

TEST(FastSkinner, MorphSkinAndRigidMeshesMatchTheReference) {
  test::TempDir dir;
  test::write_morph_skin(dir / "morph_skin.gltf");
  test::write_morph_triangle(dir / "triangle.gltf", "LINEAR", {0.25, 0.5});  // rigid, morphed
  ThreadPool pool(2);
  for (const char* name : {"morph_skin.gltf", "triangle.gltf"}) {
    SCOPED_TRACE(name);
    Diagnostics diagnostics;
    const Scene scene = load_scene((dir / name).string(), diagnostics);
    for (const auto& [normals, kernel] : every_kernel_with_and_without_normals()) {
      SCOPED_TRACE(cpu_kernel_name(kernel));
      FastSkinner skinner(scene, all_meshes(scene), normals, pool, kernel);
      std::vector<Pose> poses;
      for (double t : {0.0, 0.25, 0.5, 1.0})
        poses.push_back(scene.clips.empty() ? rest_pose(scene)
                                            : sample_clip(scene, scene.clips[0], t));
      std::vector<FrameVertices> out;
      skinner.start(poses, out);
      skinner.wait();
      for (size_t f = 0; f < poses.size(); ++f) {
        SCOPED_TRACE(fmt::format("frame {}", f));
        expect_like_reference(scene, poses[f], out[f], normals);
      }
    }
  }
}

// The two-joint morph_skin rig (support/morph_assets.h), loaded.
Scene morph_skin_scene() {
  test::TempDir dir;
  test::write_morph_skin(dir / "morph_skin.gltf");
  Diagnostics diagnostics;
  return load_scene((dir / "morph_skin.gltf").string(), diagnostics);
}

// Normals come from the blended skin matrix only when every joint is a similarity of one shared
// scale; a joint scaled on its own, uniformly or not, must take the normal matrices. Vertex 2 of
// the rig is half on each joint, so a wrong choice turns its normal.
TEST(FastSkinner, NormalsUnderScaledJointsMatchTheReference) {
  Scene scene = morph_skin_scene();
  ASSERT_EQ(scene.meshes.size(), 1u);
  const glm::vec3 slanted = glm::normalize(glm::vec3(1, 2, 3));
  scene.meshes[0].normals.assign(scene.meshes[0].positions.size(), slanted);
  const int root = 0, child = 1;
  ASSERT_EQ(scene.nodes[child].name, "child");
  const Pose base = sample_clip(scene, scene.clips[0], 0.5);
  struct Case {
    const char* name;
    int node;
    glm::dvec3 scale;
  };
  ThreadPool pool(2);
  for (CpuKernel kernel : supported_cpu_kernels())
    for (const Case& c :
         {Case{"rigid", root, {1, 1, 1}}, Case{"global scale", root, {0.01, 0.01, 0.01}},
          Case{"child non-uniform", child, {1, 3, 0.5}}, Case{"child uniform", child, {2, 2, 2}}}) {
      SCOPED_TRACE(fmt::format("{}, {}", c.name, cpu_kernel_name(kernel)));
      FastSkinner skinner(scene, all_meshes(scene), /*normals=*/true, pool, kernel);
      Pose pose = base;
      pose[c.node].scale = c.scale;
      const std::vector<Pose> poses{pose};
      std::vector<FrameVertices> out;
      skinner.start(poses, out);
      skinner.wait();
      expect_like_reference(scene, pose, out[0], /*normals=*/true);
    }
}

// Normals asked for, a mesh that has none: its positions are skinned as usual and its normals are
// zero, as FrameVertices says (the kernel takes its positions-only path for such a mesh).
TEST(FastSkinner, AMeshWithoutNormalsGetsZeroNormals) {
  Scene scene = morph_skin_scene();
  ASSERT_EQ(scene.meshes.size(), 1u);
  scene.meshes[0].normals.clear();
  for (MorphTarget& target : scene.meshes[0].targets) target.normal_deltas.clear();
  ThreadPool pool(2);
  FastSkinner skinner(scene, all_meshes(scene), /*normals=*/true, pool);
  const std::vector<Pose> poses{sample_clip(scene, scene.clips[0], 0.5)};
  // Reused output keeps its old values where nothing writes: the skinner must write the zeros.
  std::vector<FrameVertices> out(1);
  out[0].normals.assign(scene.meshes[0].positions.size(), glm::vec3(7.0f));
  skinner.start(poses, out);
  skinner.wait();
  ASSERT_EQ(out[0].normals.size(), scene.meshes[0].positions.size());
  for (const glm::vec3& n : out[0].normals) EXPECT_EQ(n, glm::vec3(0.0f));
  EXPECT_LE(compare(scene, poses[0], out[0]).position, 1e-6);
}

// `poses` skinned in one start() (`together`), and each frame skinned alone (`alone[f]`).
struct TogetherAndAlone {
  std::vector<FrameVertices> together, alone;
};
TogetherAndAlone skin_together_and_alone(FastSkinner& skinner, const std::vector<Pose>& poses) {
  TogetherAndAlone out;
  skinner.start(poses, out.together);
  skinner.wait();
  for (const Pose& pose : poses) {
    std::vector<FrameVertices> one;
    skinner.start({pose}, one);
    skinner.wait();
    out.alone.push_back(std::move(one.at(0)));
  }
  return out;
}

// Bit for bit, so that -0 and +0 differ (== would take them as equal). Empty vectors may hold
// null, which memcmp must not get even for 0 bytes (UBSan).
bool same_bits(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec3)) == 0);
}

// Every frame skinned together with the others has the bits of the same frame skinned alone, and
// is within the tests' bounds of the reference.
void expect_together_as_alone(const Scene& scene, const std::vector<Pose>& poses,
                              const TogetherAndAlone& frames, bool normals) {
  ASSERT_EQ(frames.together.size(), poses.size());
  ASSERT_EQ(frames.alone.size(), poses.size());
  for (size_t f = 0; f < poses.size(); ++f) {
    SCOPED_TRACE(fmt::format("frame {}", f));
    EXPECT_TRUE(same_bits(frames.together[f].positions, frames.alone[f].positions));
    EXPECT_TRUE(same_bits(frames.together[f].normals, frames.alone[f].normals));
    expect_like_reference(scene, poses[f], frames.together[f], normals);
  }
}

// Two consecutive frames are skinned in one pass (their shared inputs read once), each morphed by
// its own weights; a last odd frame alone. Either way each frame must be what skinning it alone
// gives, bit for bit, and the reference's within 1e-6: a pass that mixed up the frames' palettes,
// morph weights or outputs fails here. The poses: 0 and 1 morph differently, 2 and 3 alike, 4
// and 5 not at all (all three paired), 6 alone at the end.
TEST(FastSkinner, FramesSkinnedInPairsEqualFramesSkinnedAlone) {
  const Scene scene = morph_skin_scene();
  std::vector<Pose> poses;
  for (double t : {0.1, 0.3, 0.4, 0.6, 0.7, 0.8, 0.9})
    poses.push_back(sample_clip(scene, scene.clips[0], t));
  auto morph_weights = [](Pose& pose) -> std::vector<double>& {
    for (NodePose& node : pose)
      if (!node.weights.empty()) return node.weights;
    throw std::logic_error("no morph weights in the pose");
  };
  morph_weights(poses[3]) = morph_weights(poses[2]);
  for (int f : {4, 5})
    for (double& w : morph_weights(poses[f])) w = 0.0;
  ASSERT_NE(morph_weights(poses[0]), morph_weights(poses[1]));
  ThreadPool pool(2);
  for (const auto& [normals, kernel] : every_kernel_with_and_without_normals()) {
    SCOPED_TRACE(fmt::format("{}, normals {}", cpu_kernel_name(kernel), normals));
    FastSkinner skinner(scene, all_meshes(scene), normals, pool, kernel);
    expect_together_as_alone(scene, poses, skin_together_and_alone(skinner, poses), normals);
  }
}

// The same on meshes of thousands of vertices with four influences: the project's tube, and three
// shared assets when present. The tiny rig above cannot tell a pass that fuses another product
// into its multiply-adds; on CesiumMan and Fox, frames skinned in pairs differed from the same
// frames skinned alone in the last bit of hundreds of vertices until the blend's first product
// was rounded on its own (fast_skinner.cpp, scaled()). A frame's bytes must not depend on its
// neighbours: a bake split into shards must merge into the unsplit bake.
TEST(FastSkinner, FramesSkinnedInPairsEqualFramesSkinnedAloneOnRealMeshes) {
  std::vector<std::filesystem::path> files{test::source_dir() / "examples/tube/tube.gltf"};
  if (test::have_shared_assets())
    for (const char* name :
         {"gltf/CesiumMan/CesiumMan.gltf", "gltf/Fox/Fox.glb", "gltf/BrainStem/BrainStem.glb"})
      files.push_back(test::shared_assets() / name);
  ThreadPool pool(2);
  for (const std::filesystem::path& file : files) {
    SCOPED_TRACE(file.string());
    Diagnostics diagnostics;
    const Scene scene = load_scene(file.string(), diagnostics);
    ASSERT_FALSE(scene.clips.empty());
    std::vector<Pose> poses;
    for (int f = 0; f < 5; ++f)
      poses.push_back(sample_clip(scene, scene.clips[0], 0.13 + 0.21 * f));
    for (const auto& [normals, kernel] : every_kernel_with_and_without_normals()) {
      SCOPED_TRACE(fmt::format("{}, normals {}", cpu_kernel_name(kernel), normals));
      FastSkinner skinner(scene, all_meshes(scene), normals, pool, kernel);
      const auto [together, alone] = skin_together_and_alone(skinner, poses);
      for (size_t f = 0; f < poses.size(); ++f) {
        ASSERT_EQ(together[f].positions.size(), alone[f].positions.size());
        size_t positions = 0, normals_differing = 0;
        for (size_t v = 0; v < alone[f].positions.size(); ++v)
          positions += together[f].positions[v] != alone[f].positions[v];
        for (size_t v = 0; v < alone[f].normals.size(); ++v)
          normals_differing += together[f].normals[v] != alone[f].normals[v];
        EXPECT_EQ(positions, 0u) << "positions differing in frame " << f;
        EXPECT_EQ(normals_differing, 0u) << "normals differing in frame " << f;
      }
    }
  }
}

// Vertex v bound to 1 + v % 4 joints: groups of every influence count interleaved through the
// mesh, no two vertices of a group in a row.
int cycling_influences(std::size_t v) {
  return 1 + static_cast<int>(v % 4);
}

// A side x side sheet of vertices over a chain of `joints` joints that bend, vertex v bound to
// influences(v) of them (1 to 4), with normals, so that chunk boundaries fall inside groups.
Scene bending_sheet(int side, int (*influences_of)(std::size_t) = cycling_influences,
                    int joints = 4) {
  Scene scene;
  scene.source = "bending sheet";
  Skin skin;
  Clip clip;
  clip.name = "bend";
  clip.duration = 1.0f;
  for (int j = 0; j < joints; ++j) {
    Node node;
    node.name = fmt::format("j{}", j);
    node.parent = j - 1;
    node.rest.translation = glm::dvec3(0, j ? 1.0 : 0.0, 0);
    if (j > 0) scene.nodes[j - 1].children.push_back(j);
    scene.nodes.push_back(node);
    skin.joints.push_back(j);
    skin.inverse_bind.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(0, -float(j), 0)));
    Channel channel;
    channel.node = j;
    channel.path = ChannelPath::kRotation;
    channel.times = {0.0f, 1.0f};
    const glm::quat q = glm::angleAxis(0.3f * float(j + 1), glm::normalize(glm::vec3(1, 0, 2)));
    channel.values = {glm::vec4(0, 0, 0, 1), glm::vec4(q.x, q.y, q.z, q.w)};
    clip.channels.push_back(channel);
  }
  scene.skins.push_back(skin);
  scene.clips.push_back(clip);
  Mesh mesh;
  mesh.name = "sheet";
  mesh.skin = 0;
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      const std::size_t v = mesh.positions.size();
      mesh.positions.emplace_back(float(c) / side, 4.0f * float(r) / side, 0.0f);
      mesh.normals.push_back(glm::normalize(glm::vec3(0.1f * float(c % 7), 0.2f, 1.0f)));
      std::array<std::uint16_t, kMaxInfluences> joints{};
      std::array<float, kMaxInfluences> weights{};
      const int influences = influences_of(v);
      for (int i = 0; i < influences; ++i)
        joints[i] = static_cast<std::uint16_t>(i), weights[i] = float(i + 1);
      mesh.joints.push_back(joints);
      mesh.weights.push_back(weights);
    }
  scene.meshes.push_back(std::move(mesh));
  return scene;
}

// How the vertices are cut into chunks depends on the pool's size (a 40,000-vertex mesh makes
// 8192-vertex chunks on one thread, 4096 on two, 2048 on three), and must not change a bit of
// the result: every pool gives the one-thread pool's frames, and those match the reference.
TEST(FastSkinner, ThePoolsSizeDoesNotChangeTheResult) {
  const Scene scene = bending_sheet(200);
  std::vector<Pose> poses;
  for (int f = 0; f < 8; ++f) poses.push_back(sample_clip(scene, scene.clips[0], f / 7.0));
  for (const auto& [normals, kernel] : every_kernel_with_and_without_normals()) {
    SCOPED_TRACE(fmt::format("{}, normals {}", cpu_kernel_name(kernel), normals));
    std::vector<FrameVertices> first;
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE(fmt::format("{} threads", threads));
      ThreadPool pool(threads);
      FastSkinner skinner(scene, all_meshes(scene), normals, pool, kernel);
      std::vector<FrameVertices> out;
      skinner.start(poses, out);
      skinner.wait();
      ASSERT_EQ(out.size(), poses.size());
      if (threads == 1) {
        first = out;
        for (size_t f = 0; f < poses.size(); f += 7) {
          SCOPED_TRACE(fmt::format("frame {}", f));
          expect_like_reference(scene, poses[f], out[f], normals);
        }
        continue;
      }
      for (size_t f = 0; f < poses.size(); ++f) {
        EXPECT_TRUE(out[f].positions == first[f].positions) << "positions of frame " << f;
        EXPECT_TRUE(out[f].normals == first[f].normals) << "normals of frame " << f;
      }
    }
  }
}

// 20,160 vertices over a chain of eight joints that bend: runs of 40 vertices bound to 2, 3, ...
// 8 joints in turn, each run's joints its own (where the count leaves room), each vertex naming
// them in its own order (rotated) with its own weights. In every run one vertex takes other
// joints and one names a joint twice, so that the blocks around them do not share one set.
Scene shared_joint_sheet() {
  constexpr int kJoints = 8, kRun = 40;
  Scene scene = bending_sheet(0, cycling_influences, kJoints);
  Mesh& mesh = scene.meshes[0];
  mesh.normals.clear();
  for (std::size_t v = 0; v < 20160; ++v) {
    const std::size_t run = v / kRun, at = v % kRun;
    const int influences = 2 + static_cast<int>(run % 7);
    int base = static_cast<int>(run / 7) % (kJoints - influences + 1);
    if (at == 13) base = (base + 1) % (kJoints - influences + 1);
    mesh.positions.emplace_back(float(v % 100) / 100, 8.0f * float(v) / 20160,
                                0.1f * float(at % 3));
    std::array<std::uint16_t, kMaxInfluences> joints{};
    std::array<float, kMaxInfluences> weights{};
    for (int i = 0; i < influences; ++i) {
      joints[i] = static_cast<std::uint16_t>(base + (i + v) % influences);
      weights[i] = 1.0f + float((v * 7 + 3 * i) % 5);
    }
    if (at == 27) joints[1] = joints[0];
    mesh.joints.push_back(joints);
    mesh.weights.push_back(weights);
  }
  return scene;
}

// Positions of meshes without morph targets go through blocks of eight vertices that share one
// joint set (fast_skinner.cpp, skin_blocks), the vertices between blocks through the per-vertex
// loops: together they must match the reference, give each frame the bits of skinning it alone,
// and give every pool's chunks the same bits. A block that took a wrong lane's weight, joint
// order or output fails the first.
TEST(FastSkinner, BlocksOfSharedJointsMatchTheReference) {
  const Scene scene = shared_joint_sheet();
  std::vector<Pose> poses;
  for (int f = 0; f < 7; ++f) poses.push_back(sample_clip(scene, scene.clips[0], f / 6.0));
  for (CpuKernel kernel : supported_cpu_kernels()) {
    SCOPED_TRACE(cpu_kernel_name(kernel));
    std::vector<FrameVertices> first;
    for (int threads : {1, 2, 3}) {
      SCOPED_TRACE(fmt::format("{} threads", threads));
      ThreadPool pool(threads);
      FastSkinner skinner(scene, all_meshes(scene), /*normals=*/false, pool, kernel);
      // Most vertices are in blocks; those near the odd vertices and the runs' ends are not.
      EXPECT_GT(skinner.block_vertices(), skinner.vertices() / 2);
      EXPECT_LT(skinner.block_vertices(), skinner.vertices());
      if (threads == 1) {
        const TogetherAndAlone frames = skin_together_and_alone(skinner, poses);
        expect_together_as_alone(scene, poses, frames, false);
        first = frames.together;
        continue;
      }
      std::vector<FrameVertices> out;
      skinner.start(poses, out);
      skinner.wait();
      ASSERT_EQ(out.size(), first.size());
      for (size_t f = 0; f < out.size(); ++f)
        EXPECT_TRUE(same_bits(out[f].positions, first[f].positions)) << "frame " << f;
    }
    // With normals, or with a morph target, no block is taken.
    ThreadPool pool(1);
    EXPECT_EQ(FastSkinner(scene, all_meshes(scene), true, pool, kernel).block_vertices(), 0u);
    Scene morphed = scene;
    MorphTarget target;
    target.position_deltas.assign(morphed.meshes[0].positions.size(), glm::vec3(0, 0, 1));
    morphed.meshes[0].targets.push_back(target);
    EXPECT_EQ(FastSkinner(morphed, all_meshes(morphed), false, pool, kernel).block_vertices(), 0u);
  }
}

// Vertices in runs of 1, 2, 3, 4, 5, 7, 9 and 12 in turn, run r bound to 1 + r % 4 joints: each
// group holds runs of two lengths, some of four vertices or more, at every offset.
int influences_in_runs(std::size_t v) {
  constexpr std::size_t kLengths[] = {1, 2, 3, 4, 5, 7, 9, 12};  // 43 vertices a cycle
  std::size_t at = v % 43, run = 0;
  while (at >= kLengths[run]) at -= kLengths[run++];
  return 1 + static_cast<int>(run % 4);
}

// A two-frame pass stores four vertices whose outputs are consecutive as whole 16-byte pieces
// (fast_skinner.cpp, store_piece), other vertices one by one, and a frame skinned alone every
// vertex one by one: on a mesh whose groups mix runs of every length, the pieces must hold the
// bits of the vertices stored one by one, at every chunk boundary, and match the reference.
TEST(FastSkinner, FourVerticesStoredTogetherEqualVerticesStoredOneByOne) {
  const Scene scene = bending_sheet(100, influences_in_runs);
  std::vector<Pose> poses;
  for (int f = 0; f < 5; ++f) poses.push_back(sample_clip(scene, scene.clips[0], 0.1 + 0.2 * f));
  ThreadPool pool(3);  // 10,000 vertices in 1024-vertex chunks, which cut runs
  for (const auto& [normals, kernel] : every_kernel_with_and_without_normals()) {
    SCOPED_TRACE(fmt::format("{}, normals {}", cpu_kernel_name(kernel), normals));
    FastSkinner skinner(scene, all_meshes(scene), normals, pool, kernel);
    expect_together_as_alone(scene, poses, skin_together_and_alone(skinner, poses), normals);
  }
}

// The sheet with one morph target, a bulge of its positions and a tilt of its normals, whose
// weight the clip takes from 0 to 1: no two frames of the clip share their morphed vertices.
Scene with_animated_morph(Scene scene) {
  Mesh& mesh = scene.meshes[0];
  MorphTarget bulge;
  bulge.name = "bulge";
  for (const glm::vec3& p : mesh.positions) {
    const float bump = std::sin(3.0f * p.x) * std::sin(p.y);
    bulge.position_deltas.emplace_back(0.1f * bump, 0.0f, 0.5f * bump);
    bulge.normal_deltas.emplace_back(0.3f * bump, -0.2f * bump, 0.0f);
  }
  mesh.targets.push_back(std::move(bulge));
  Node node;  // instances the sheet and carries its morph weight
  node.name = "sheet";
  node.weights = {0.0f};
  mesh.node = static_cast<int>(scene.nodes.size());
  scene.nodes.push_back(node);
  Channel channel;
  channel.node = mesh.node;
  channel.path = ChannelPath::kWeights;
  channel.times = {0.0f, 1.0f};
  channel.targets = 1;
  channel.weights = {0.0f, 1.0f};
  scene.clips[0].channels.push_back(channel);
  return scene;
}

// Two frames whose morph weights differ are skinned in one pass too, each morphed by its own
// weights (fast_skinner.cpp, skin_pair's kMorphed): every frame must still be what skinning it
// alone gives, bit for bit, positions and normals, on groups of one to four influences in runs of
// every length.
TEST(FastSkinner, FramesMorphedApartSkinnedInPairsEqualFramesSkinnedAlone) {
  const Scene scene = with_animated_morph(bending_sheet(60, influences_in_runs));
  std::vector<Pose> poses;
  for (int f = 0; f < 5; ++f) poses.push_back(sample_clip(scene, scene.clips[0], 0.1 + 0.2 * f));
  ThreadPool pool(2);
  for (const auto& [normals, kernel] : every_kernel_with_and_without_normals()) {
    SCOPED_TRACE(fmt::format("{}, normals {}", cpu_kernel_name(kernel), normals));
    FastSkinner skinner(scene, all_meshes(scene), normals, pool, kernel);
    expect_together_as_alone(scene, poses, skin_together_and_alone(skinner, poses), normals);
  }
}

// A pass whose frames have different targets active adds the inactive ones' deltas times 0 to the
// other frame: exactly nothing, unless the sum is -0, which 0 * delta turns into +0. A normal of
// (-0, -0, -0) kept its zeros' signs through an unmorphed frame's transform (the identity here)
// and lost them in a pair with a morphed frame, so that the frame's bits depended on its
// neighbour; the skinner takes every prepared -0 as +0. The rigid mesh's other vertices move.
TEST(FastSkinner, ATargetActiveInOneFrameOfAPairLeavesTheOtherAsAlone) {
  Scene scene;
  scene.source = "minus zero";
  Node node;
  node.name = "node";
  node.weights = {0.0f};
  scene.nodes.push_back(node);
  Mesh mesh;
  mesh.name = "mesh";
  mesh.node = 0;
  MorphTarget target;
  target.name = "target";
  for (int v = 0; v < 40; ++v) {
    mesh.positions.emplace_back(v == 0 ? -0.0f : 0.1f * v, -0.0f, v % 3 ? -0.0f : 1.0f);
    mesh.normals.push_back(v == 0 ? glm::vec3(-0.0f) : glm::vec3(0.0f, -0.0f, 1.0f));
    target.position_deltas.emplace_back(v == 0 ? 0.0f : 0.5f, 0.0f, 0.25f);
    target.normal_deltas.emplace_back(v == 0 ? 0.0f : 0.2f, 0.0f, 0.0f);
  }
  mesh.targets.push_back(std::move(target));
  scene.meshes.push_back(std::move(mesh));
  // Active in frames 0 and 3 only: pairs (0, 1) and (2, 3) each have one frame unmorphed.
  std::vector<Pose> poses(5, rest_pose(scene));
  poses[0][0].weights = {0.5};
  poses[3][0].weights = {0.75};
  ThreadPool pool(1);
  for (const auto& [normals, kernel] : every_kernel_with_and_without_normals()) {
    SCOPED_TRACE(fmt::format("{}, normals {}", cpu_kernel_name(kernel), normals));
    FastSkinner skinner(scene, all_meshes(scene), normals, pool, kernel);
    const TogetherAndAlone frames = skin_together_and_alone(skinner, poses);
    expect_together_as_alone(scene, poses, frames, normals);
    EXPECT_NE(frames.together[0].positions[1], frames.together[1].positions[1]);
  }
}

// A render loads the image codec on another thread while its camera pass skins every frame, and
// that dlopen() holds the dynamic loader's lock for 0.3-0.5 s. The skinner must not need the
// lock: the first use of a thread_local vector (the morphed positions once were) registers its
// destructor under it, and the camera pass then waited for the whole load. Here a module holds
// the lock inside dlopen() while pool threads, started before, skin morph targets for the first
// time; a watchdog releases the module after 30 s, so that a regression fails, not hangs.
TEST(FastSkinner, SkinsWhileAnotherThreadHoldsTheLoaderLock) {
  const Scene scene = morph_skin_scene();
  const Pose pose = sample_clip(scene, scene.clips[0], 0.5);
  const std::vector<double> weights = mesh_morph_weights(scene.meshes[0], pose);
  ASSERT_TRUE(std::any_of(weights.begin(), weights.end(), [](double w) { return w != 0; }));
  ThreadPool pool(2);  // as render_sequence's: started before the codec's load
  int entered[2], release[2];
  ASSERT_EQ(pipe(entered), 0);
  ASSERT_EQ(pipe(release), 0);
  setenv("SKINBAKE_LOADER_LOCK_ENTERED_FD", std::to_string(entered[1]).c_str(), 1);
  setenv("SKINBAKE_LOADER_LOCK_RELEASE_FD", std::to_string(release[0]).c_str(), 1);
  std::mutex mutex;
  std::condition_variable changed;
  bool skinned = false, released = false;
  auto release_module = [&] {  // with `mutex` held
    if (released) return;
    released = true;
    const char byte = 1;
    EXPECT_EQ(write(release[1], &byte, 1), 1);
  };
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait_for(lock, std::chrono::seconds(30), [&] { return skinned; });
    release_module();
  });
  std::thread loader([] { EXPECT_NE(dlopen(SKINBAKE_LOADER_LOCK_MODULE, RTLD_NOW), nullptr); });
  char byte = 0;
  EXPECT_EQ(read(entered[0], &byte, 1), 1);  // the module's constructor runs: the lock is held

  FastSkinner skinner(scene, all_meshes(scene), /*normals=*/true, pool);
  std::vector<FrameVertices> out;
  skinner.start({pose}, out);
  skinner.wait();
  bool skinned_while_held = false;
  {
    std::lock_guard<std::mutex> lock(mutex);
    skinned_while_held = !released;
    skinned = true;
    release_module();
  }
  changed.notify_all();
  watchdog.join();
  loader.join();
  unsetenv("SKINBAKE_LOADER_LOCK_ENTERED_FD");
  unsetenv("SKINBAKE_LOADER_LOCK_RELEASE_FD");
  for (int fd : {entered[0], entered[1], release[0], release[1]}) close(fd);
  EXPECT_TRUE(skinned_while_held) << "the skinner waited for the loader's lock";
  EXPECT_LE(compare(scene, pose, out[0]).position, 1e-6);
}

}  // namespace

// Test names and failure messages print a kernel by its name, not its bytes.
void PrintTo(CpuKernel kernel, std::ostream* os) {
  *os << cpu_kernel_name(kernel);
}

namespace {

TEST(FastSkinner, PicksTheBestKernelAndRefusesOneTheCpuLacks) {
  const std::vector<CpuKernel> supported = supported_cpu_kernels();
  ASSERT_FALSE(supported.empty());
  EXPECT_EQ(supported.back(), CpuKernel::kBaseline);
  const Scene scene = morph_skin_scene();
  ThreadPool pool(1);
  EXPECT_EQ(FastSkinner(scene, all_meshes(scene), false, pool).kernel(), supported.front());
  if (!cpu_runs(CpuKernel::kAvx512)) {
    EXPECT_THROW(FastSkinner(scene, all_meshes(scene), false, pool, CpuKernel::kAvx512),
                 std::invalid_argument);
  }
}

// Each build of the kernel (CpuKernel) this CPU runs, not only the best one, on every shared
// asset: together they hold vertices of 1 to 8 influences, morph targets and rigid meshes.
class FastSkinnerKernel : public testing::TestWithParam<CpuKernel> {};

// With normals every vertex takes the per-vertex loops; positions alone take blocks of eight
// vertices that share their joints wherever a mesh has them (most of CesiumMan's and Fox's).
TEST_P(FastSkinnerKernel, EveryFrameOfEveryClipOfEverySharedAssetMatchesTheReference) {
  SKIP_WITHOUT_SHARED_ASSETS();
  if (!cpu_runs(GetParam())) GTEST_SKIP() << "this CPU lacks " << cpu_kernel_name(GetParam());
  ThreadPool pool(2);
  int frames = 0;
  std::size_t block_vertices = 0;
  for (const auto& file : test::loadable_shared_assets()) {
    SCOPED_TRACE(file.string());
    Diagnostics diagnostics;
    const Scene scene = load_scene(file.string(), diagnostics);
    for (bool normals : {true, false}) {
      SCOPED_TRACE(fmt::format("normals {}", normals));
      FastSkinner skinner(scene, all_meshes(scene), normals, pool, GetParam());
      block_vertices += skinner.block_vertices();
      Agreement worst;
      for (size_t c = 0; c < std::max<size_t>(1, scene.clips.size()); ++c) {
        std::vector<Pose> poses;
        if (scene.clips.empty()) {
          poses.push_back(rest_pose(scene));
        } else {
          const FrameRange range = select_frames(scene, std::to_string(c), 30.0, "").range;
          for (int f : test::checked_frames(range))
            poses.push_back(sample_clip(scene, scene.clips[c], range.time(f)));
        }
        std::vector<FrameVertices> out;
        skinner.start(poses, out);
        skinner.wait();
        for (size_t f = 0; f < poses.size(); ++f, ++frames) {
          const Agreement a = compare(scene, poses[f], out[f]);
          worst.position = std::max(worst.position, a.position);
          worst.normal = std::max(worst.normal, a.normal);
        }
      }
      EXPECT_LE(worst.position, 1e-6);
      EXPECT_LE(worst.normal, 1e-4);
      if (normals)
        std::printf("%s: fast vs reference %.2e of the diagonal, normals %.2e\n",
                    file.filename().string().c_str(), worst.position, worst.normal);
      else
        std::printf("%s, positions alone: %.2e of the diagonal, %zu of %zu vertices in blocks\n",
                    file.filename().string().c_str(), worst.position, skinner.block_vertices(),
                    skinner.vertices());
    }
  }
  EXPECT_GT(frames, 2 * 1000 / test::checked_frame_stride());
  EXPECT_GT(block_vertices, 0u);
}

INSTANTIATE_TEST_SUITE_P(Kernels, FastSkinnerKernel,
                         testing::Values(CpuKernel::kAvx512, CpuKernel::kAvx2,
                                         CpuKernel::kBaseline),
                         [](const testing::TestParamInfo<CpuKernel>& info) -> std::string {
                           switch (info.param) {
                             case CpuKernel::kAvx512:
                               return "avx512";
                             case CpuKernel::kAvx2:
                               return "avx2";
                             case CpuKernel::kBaseline:
                               return "baseline";
                           }
                           return "unknown";
                         });

}  // namespace
}  // namespace skinbake
