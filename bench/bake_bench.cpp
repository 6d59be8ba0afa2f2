// Bake throughput, GPU path against the fast CPU skinner and the CPU reference, side by side in one
// run (Google Benchmark; not a test). Each case bakes a few frames to an NPY file in a temporary
// folder and reports skinned vertices x frames per second, the time split into skinning, readback
// and writing, and the process's peak RSS so far.
//   build/bench/bake_bench [--benchmark_filter=...]
// Cases: the largest shared asset (BrainStem, 34,159 vertices) and a generated mesh of about one
// million vertices on 100 joints, with 4 or 8 influences, with and without normals.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <filesystem>

#include "bake/bake.h"
#include "generated_scene.h"
#include "import/load_scene.h"

namespace skinbake {
namespace {

const std::string kBrainStem =
    std::string(SKINBAKE_SHARED_ASSETS) + "/gltf/BrainStem/BrainStem.glb";

void run_bake(benchmark::State& state, const Scene& scene, SkinnerKind skinner, bool normals,
              int frames) {
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "skinbake_bench.npy";
  BakeOptions options;
  options.output = out;
  options.format = CacheFormat::kNpy;
  options.frames = "0-" + std::to_string(frames - 1);
  options.fps = frames;  // the frames span the clip's second
  options.normals = normals;
  options.skinner = skinner;
  double skinning = 0, readback = 0, writing = 0;
  size_t vertices = 0;
  for (auto _ : state) {
    const BakeReport report = bake(scene, options);
    skinning += report.skinning_seconds, readback += report.readback_seconds,
        writing += report.writing_seconds;
    vertices = report.vertices;
  }
  const double iterations = static_cast<double>(state.iterations());
  state.counters["vertex_frames_per_s"] = benchmark::Counter(
      static_cast<double>(vertices) * frames * iterations, benchmark::Counter::kIsRate);
  state.counters["skinning_s"] = skinning / iterations;
  state.counters["readback_s"] = readback / iterations;
  state.counters["writing_s"] = writing / iterations;
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_MB"] = usage.ru_maxrss / 1024.0;
  std::filesystem::remove(out);
  std::filesystem::remove(std::filesystem::path(out).replace_extension(".npy.json"));
  std::filesystem::path manifest = out;
  manifest += ".json";
  std::filesystem::remove(manifest);
}

void BM_BrainStem(benchmark::State& state, SkinnerKind skinner) {
  if (!std::filesystem::exists(kBrainStem)) {
    state.SkipWithError("shared assets not found");
    return;
  }
  Diagnostics diagnostics;
  static const Scene scene = load_scene(kBrainStem, diagnostics);
  run_bake(state, scene, skinner, state.range(0) != 0, 30);
}

void BM_Generated(benchmark::State& state, SkinnerKind skinner) {
  const Scene scene = generated_scene(static_cast<int>(state.range(0)));
  run_bake(state, scene, skinner, state.range(1) != 0, 5);
}

BENCHMARK_CAPTURE(BM_BrainStem, gpu, SkinnerKind::kGpu)
    ->ArgName("normals")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BrainStem, cpu, SkinnerKind::kCpu)
    ->ArgName("normals")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BrainStem, reference, SkinnerKind::kReference)
    ->ArgName("normals")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Generated, gpu, SkinnerKind::kGpu)
    ->ArgNames({"influences", "normals"})
    ->ArgsProduct({{4, 8}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_Generated, cpu, SkinnerKind::kCpu)
    ->ArgNames({"influences", "normals"})
    ->ArgsProduct({{4, 8}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace skinbake

BENCHMARK_MAIN();
