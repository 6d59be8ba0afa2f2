// Skinning throughput of every skinner, side by side in one run (Google Benchmark; not a test):
// the CPU reference, the fast CPU skinner on 1 and 2 threads, and the GPU path (submit + readback;
// llvmpipe where there is no GPU). Nothing is written: vertex x frames per second of skinning
// alone, on BrainStem (34,159 vertices, as the asset binds them) and on the generated sheet of a
// million vertices with 1, 4 or 8 influences each, with and without normals, on a 40,000-vertex
// one with 4, and on the million-vertex one with an animated morph target.
//   build/bench/skinner_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <memory>

#include "anim/sampler.h"
#include "core/thread_pool.h"
#include "generated_scene.h"
#include "gl/gl_context.h"
#include "import/load_scene.h"
#include "skin/cpu_skinner.h"
#include "skin/fast_skinner.h"
#include "skin/gpu_skinner.h"

namespace skinbake {
namespace {

const std::string kBrainStem =
    std::string(SKINBAKE_SHARED_ASSETS) + "/gltf/BrainStem/BrainStem.glb";

std::vector<int> skinned_meshes(const Scene& scene) {
  std::vector<int> meshes;
  for (size_t m = 0; m < scene.meshes.size(); ++m)
    if (scene.meshes[m].skinned()) meshes.push_back(static_cast<int>(m));
  return meshes;
}

std::vector<Pose> poses_of(const Scene& scene, int frames) {
  std::vector<Pose> poses;
  for (int f = 0; f < frames; ++f)
    poses.push_back(sample_clip(scene, scene.clips[0], scene.clips[0].duration * f / frames));
  return poses;
}

size_t vertex_count(const Scene& scene, const std::vector<int>& meshes) {
  size_t n = 0;
  for (int m : meshes) n += scene.meshes[m].positions.size();
  return n;
}

void report(benchmark::State& state, size_t vertices, size_t frames_per_iteration) {
  state.counters["vertex_frames_per_s"] =
      benchmark::Counter(static_cast<double>(vertices * frames_per_iteration) *
                             static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

enum class Path { kReference, kFast1, kFast2, kGpu };

void skin(benchmark::State& state, const Scene& scene, Path path, bool normals, int frames) {
  const std::vector<int> meshes = skinned_meshes(scene);
  const std::vector<Pose> poses = poses_of(scene, frames);
  const size_t vertices = vertex_count(scene, meshes);
  switch (path) {
    case Path::kReference:
      // The reference always computes normals where the mesh has them.
      if (!normals) state.SetLabel("normals always");
      for (auto _ : state)
        for (const Pose& pose : poses) benchmark::DoNotOptimize(cpu_pose_meshes(scene, pose));
      break;
    case Path::kFast1:
    case Path::kFast2: {
      ThreadPool pool(path == Path::kFast1 ? 1 : 2);
      FastSkinner fast(scene, meshes, normals, pool);
      std::vector<FrameVertices> out;
      for (auto _ : state) {
        fast.start(poses, out);
        fast.wait();
        benchmark::DoNotOptimize(out.data());
      }
      break;
    }
    case Path::kGpu: {
      std::unique_ptr<GlContext> context;
      try {
        context = create_gl_context({});
      } catch (const Error& e) {
        state.SkipWithError(e.what());
        return;
      }
      state.SetLabel(context->info().renderer);
      GpuSkinner gpu(scene, meshes);
      std::vector<glm::vec3> positions, out_normals;
      for (auto _ : state) {
        size_t submitted = 0;
        for (size_t f = 0; f < poses.size(); ++f) {
          while (submitted < poses.size() && gpu.in_flight() < GpuSkinner::kFramesInFlight)
            gpu.submit(poses[submitted++]);
          gpu.retrieve(positions, out_normals);
        }
        benchmark::DoNotOptimize(positions.data());
      }
      break;
    }
  }
  report(state, vertices, poses.size());
}

void BM_BrainStem(benchmark::State& state, Path path) {
  if (!std::filesystem::exists(kBrainStem)) {
    state.SkipWithError("shared assets not found");
    return;
  }
  Diagnostics diagnostics;
  static const Scene scene = load_scene(kBrainStem, diagnostics);
  skin(state, scene, path, state.range(0) != 0, 32);
}

void BM_Generated(benchmark::State& state, Path path) {
  static std::map<int, Scene> scenes;
  const int influences = static_cast<int>(state.range(0));
  if (!scenes.count(influences)) scenes.emplace(influences, generated_scene(influences));
  skin(state, scenes.at(influences), path, state.range(1) != 0, 4);
}

// A game character's size: one 40,000-vertex mesh (a 200 x 200 sheet), 8 frames a call as
// `bake` hands the fast skinner a batch on two threads. Here the split into chunks decides
// whether both threads are busy.
void BM_Sheet40k(benchmark::State& state, Path path) {
  static std::map<int, Scene> scenes;
  const int influences = static_cast<int>(state.range(0));
  if (!scenes.count(influences)) scenes.emplace(influences, generated_scene(influences, 200));
  skin(state, scenes.at(influences), path, state.range(1) != 0, 8);
}

// The 1 M sheet with 4 influences and 1 or 8 morph targets, their weights animated
// (generated_scene's `targets`): every frame is morphed anew, as for a character whose face or
// muscles move.
void BM_Morphed(benchmark::State& state, Path path) {
  static std::map<int, Scene> scenes;
  const int targets = static_cast<int>(state.range(0));
  if (!scenes.count(targets)) scenes.emplace(targets, generated_scene(4, 1000, targets));
  skin(state, scenes.at(targets), path, state.range(1) != 0, 4);
}

// Every case's timing: milliseconds of wall time, at least half a second of iterations.
void timed(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->MinTime(0.5)->UseRealTime();
}
// With and without normals.
void normals_cases(benchmark::internal::Benchmark* b) {
  b->ArgName("normals")->Arg(0)->Arg(1)->Apply(timed);
}

#define SKINNER_CASES(name, path)                                    \
  BENCHMARK_CAPTURE(BM_BrainStem, name, path)->Apply(normals_cases); \
  BENCHMARK_CAPTURE(BM_Generated, name, path)                        \
      ->ArgNames({"influences", "normals"})                          \
      ->ArgsProduct({{1, 4, 8}, {0, 1}})                             \
      ->Apply(timed);                                                \
  BENCHMARK_CAPTURE(BM_Sheet40k, name, path)                         \
      ->ArgNames({"influences", "normals"})                          \
      ->ArgsProduct({{4}, {0, 1}})                                   \
      ->Apply(timed);                                                \
  BENCHMARK_CAPTURE(BM_Morphed, name, path)                          \
      ->ArgNames({"targets", "normals"})                             \
      ->ArgsProduct({{1, 8}, {0, 1}})                                \
      ->Apply(timed)

SKINNER_CASES(reference, Path::kReference);
SKINNER_CASES(fast_1_thread, Path::kFast1);
SKINNER_CASES(fast_2_threads, Path::kFast2);
SKINNER_CASES(gpu, Path::kGpu);

}  // namespace
}  // namespace skinbake

BENCHMARK_MAIN();
