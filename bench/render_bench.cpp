// Render throughput (Google Benchmark; not a test): frames per second of the largest shared
// asset (BrainStem) at 512x512 and 1024x1024, MSAA 4, PNG and EXR, with the time split between
// skinning+drawing+readback and encoding, beside a run that skips encoding.
//   build/bench/render_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>

#include "anim/frame_range.h"
#include "gl/gl_context.h"
#include "image/image_io.h"
#include "import/load_scene.h"
#include "render/renderer.h"

namespace skinbake {
namespace {

const std::string kBrainStem =
    std::string(SKINBAKE_SHARED_ASSETS) + "/gltf/BrainStem/BrainStem.glb";
constexpr int kFrames = 10;

// range(0): image side; format: -1 = no encoding, else ImageFormat.
void BM_RenderBrainStem(benchmark::State& state, int format) {
  if (!std::filesystem::exists(kBrainStem)) {
    state.SkipWithError("shared assets not found");
    return;
  }
  Diagnostics diagnostics;
  static const Scene scene = load_scene(kBrainStem, diagnostics);
  static const std::unique_ptr<GlContext> context = create_gl_context(GlOptions{});
  RenderSettings settings;
  settings.width = settings.height = static_cast<int>(state.range(0));
  settings.msaa = 4;
  Renderer renderer(scene, settings, diagnostics);
  Bounds bounds;
  for (int f = 0; f < kFrames; ++f) {
    const Bounds b = renderer.bounds(sample_clip(scene, scene.clips[0], f / 30.0));
    bounds.add(b.lo), bounds.add(b.hi);
  }
  const Camera camera = frame_bounds(bounds, "auto", 40.0, 1.0);
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "skinbake_render_bench";
  double drawing = 0, encoding = 0;
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    for (int f = 0; f < kFrames; ++f) {
      auto start = Clock::now();
      const Image image = renderer.render(sample_clip(scene, scene.clips[0], f / 30.0), camera);
      drawing += std::chrono::duration<double>(Clock::now() - start).count();
      if (format < 0) continue;
      start = Clock::now();
      write_image(out.string() + image_extension(static_cast<ImageFormat>(format)),
                  static_cast<ImageFormat>(format), image, false);
      encoding += std::chrono::duration<double>(Clock::now() - start).count();
    }
  }
  const double frames = static_cast<double>(state.iterations()) * kFrames;
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["draw_readback_ms"] = 1e3 * drawing / frames;
  state.counters["encode_ms"] = 1e3 * encoding / frames;
}

BENCHMARK_CAPTURE(BM_RenderBrainStem, no_encoding, -1)
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderBrainStem, png, static_cast<int>(ImageFormat::kPng))
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderBrainStem, exr, static_cast<int>(ImageFormat::kExr))
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();

}  // namespace
}  // namespace skinbake

BENCHMARK_MAIN();
