// Render throughput (Google Benchmark; not a test), MSAA 4:
//  - Draw/<asset>/<side>: frames per second of skinning + drawing + readback alone ("no encoding"),
//    and with each frame encoded on the drawing thread (png, exr), with the time split between
//    the two;
//  - EncodePng/<level>: one CesiumMan 1024x1024 frame at --png-compression 0-9: time and bytes
//    (the table behind --png-compression's default);
//  - Sequence/<asset>: render_sequence() as `skinbake render` runs it (drawing pipelined with
//    readback, encoding on the writer threads), 30 frames at 1024x1024 PNG: its fps against the
//    Draw "no_encoding" fps says whether a render is bound by drawing.
//  - Mipmaps/<how>: a 1024x1024 sRGB texture's mipmap chain in a fresh context, as a textured
//    render makes it before its first frame: the driver's glGenerateMipmap against the CPU's
//    srgb_mipmaps() uploaded level by level (upload_srgb_texture, as Renderer does).
//   build/bench/render_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <random>

#include "anim/frame_range.h"
#include "gl/gl_context.h"
#include "image/image_io.h"
#include "import/load_scene.h"
#include "render/render_sequence.h"
#include "render/renderer.h"
#include "render/texture_mipmaps.h"

namespace skinbake {
namespace {

const std::string kAssets = SKINBAKE_SHARED_ASSETS;
const std::string kBrainStem = kAssets + "/gltf/BrainStem/BrainStem.glb";
const std::string kCesiumMan = kAssets + "/gltf/CesiumMan/CesiumMan.gltf";
constexpr int kFrames = 10;
constexpr int kNoEncoding = -1;

const std::filesystem::path kOut = std::filesystem::temp_directory_path() / "skinbake_render_bench";

// Scenes stay loaded across benchmarks, and one GL context serves them all.
const Scene* scene_or_skip(const std::string& path, benchmark::State& state) {
  static std::map<std::string, Scene> scenes;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("shared assets not found");
    return nullptr;
  }
  auto it = scenes.find(path);
  if (it == scenes.end()) {
    Diagnostics diagnostics;
    it = scenes.emplace(path, load_scene(path, diagnostics)).first;
  }
  return &it->second;
}
// render_sequence() makes (and drops) its own context, so each benchmark makes its own too.
std::unique_ptr<GlContext> make_context() {
  return create_gl_context(GlOptions{});
}

Camera auto_camera(Renderer& renderer, const Scene& scene) {
  Bounds bounds;
  for (int f = 0; f < kFrames; ++f) {
    const Bounds b = renderer.bounds(sample_clip(scene, scene.clips[0], f / 30.0));
    bounds.add(b.lo), bounds.add(b.hi);
  }
  return frame_bounds(bounds, "auto", 40.0, 1.0);
}

// range(0): image side; format: kNoEncoding, else an ImageFormat encoded on this thread.
void BM_Draw(benchmark::State& state, const std::string& asset, int format) {
  const Scene* scene = scene_or_skip(asset, state);
  if (!scene) return;
  const auto context = make_context();
  Diagnostics diagnostics;
  RenderSettings settings;
  settings.width = settings.height = static_cast<int>(state.range(0));
  settings.msaa = 4;
  settings.distance = false;  // as `skinbake render` to PNG draws: no eye-distance plane
  Renderer renderer(*scene, settings, diagnostics);
  const Camera camera = auto_camera(renderer, *scene);
  std::filesystem::create_directories(kOut);
  double drawing = 0, encoding = 0;
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    for (int f = 0; f < kFrames; ++f) {
      auto start = Clock::now();
      const Image image = renderer.render(sample_clip(*scene, scene->clips[0], f / 30.0), camera);
      drawing += std::chrono::duration<double>(Clock::now() - start).count();
      if (format == kNoEncoding) continue;
      start = Clock::now();
      const auto as = static_cast<ImageFormat>(format);
      write_image(kOut / (std::string("draw") + image_extension(as)), as, image, false);
      encoding += std::chrono::duration<double>(Clock::now() - start).count();
    }
  }
  const double frames = static_cast<double>(state.iterations()) * kFrames;
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["draw_readback_ms"] = 1e3 * drawing / frames;
  state.counters["encode_ms"] = 1e3 * encoding / frames;
}

// range(0): --png-compression level (image/png_encoder.h).
void BM_EncodePng(benchmark::State& state) {
  const Scene* scene = scene_or_skip(kCesiumMan, state);
  if (!scene) return;
  static Image image;
  if (image.rgba.empty()) {
    const auto context = make_context();
    Diagnostics diagnostics;
    RenderSettings settings;
    settings.width = settings.height = 1024;
    settings.msaa = 4;
    Renderer renderer(*scene, settings, diagnostics);
    const Camera camera = auto_camera(renderer, *scene);
    image = renderer.render(sample_clip(*scene, scene->clips[0], 0.5), camera);
  }
  std::filesystem::create_directories(kOut);
  WrittenFile written;
  for (auto _ : state)
    written = write_image(kOut / "level.png", ImageFormat::kPng, image, false,
                          static_cast<int>(state.range(0)));
  state.counters["bytes"] = static_cast<double>(written.bytes);
}

// range(0): 1 the CPU's levels (texture_mipmaps.h), 0 the driver's glGenerateMipmap. Each
// iteration makes a context of its own, untimed: what the driver does once per context (its
// blitter's shaders) counts, as it does for a render.
void BM_Mipmaps(benchmark::State& state) {
  constexpr int kSide = 1024;
  std::vector<std::uint8_t> rgba(static_cast<size_t>(kSide) * kSide * 4);
  std::mt19937 random(1);
  for (std::uint8_t& c : rgba) c = static_cast<std::uint8_t>(random() & 0xff);
  const bool cpu = state.range(0) != 0;
  for (auto _ : state) {
    state.PauseTiming();
    {  // the context is made and dropped untimed
      const auto context = make_context();
      state.ResumeTiming();
      gl::Texture texture = gl::make_texture();
      glBindTexture(GL_TEXTURE_2D, texture.id());
      if (cpu) {
        upload_srgb_texture(rgba.data(), kSide, kSide);
      } else {
        glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, kSide, kSide, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                     rgba.data());
        glGenerateMipmap(GL_TEXTURE_2D);
      }
      glFinish();
      state.PauseTiming();
    }
    state.ResumeTiming();
  }
  state.SetLabel(cpu ? "srgb_mipmaps" : "glGenerateMipmap");
}

// range(0): encoding threads (0: render_sequence's default).
// write_frames false: the frames are drawn and read back as by `skinbake render`, then dropped,
// the reference for the drawing-speed goal (the sequence with PNG writing within 15 % of it).
void BM_Sequence(benchmark::State& state, const std::string& asset, bool write_frames) {
  const Scene* scene = scene_or_skip(asset, state);
  if (!scene) return;
  RenderSequenceOptions options;
  options.output_dir = kOut / "sequence";
  options.frames = "0-29";
  options.settings.width = options.settings.height = 1024;
  options.settings.msaa = 4;
  options.encode_threads = static_cast<int>(state.range(0));
  options.write_frames = write_frames;
  Diagnostics diagnostics;
  // steady_fps: from the first frame written to the last, without the set-up (context, shader
  // compilation, camera pass, loading the image codec), as the Draw benchmarks count.
  using Clock = std::chrono::steady_clock;
  double steady = 0;
  for (auto _ : state) {
    Clock::time_point first;
    render_sequence(*scene, options, diagnostics, [&](int done, int) {
      if (done == 1) first = Clock::now();
    });
    steady += std::chrono::duration<double>(Clock::now() - first).count();
  }
  const double frames = static_cast<double>(state.iterations()) * 30;
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["steady_fps"] = (frames - state.iterations()) / steady;
}

BENCHMARK_CAPTURE(BM_Draw, CesiumMan_no_encoding, kCesiumMan, kNoEncoding)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Sequence, CesiumMan_no_encoding, kCesiumMan, false)
    ->ArgName("encode_threads")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Sequence, CesiumMan, kCesiumMan, true)
    ->ArgName("encode_threads")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Draw, CesiumMan_png, kCesiumMan, static_cast<int>(ImageFormat::kPng))
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK(BM_EncodePng)->DenseRange(0, 9)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_Mipmaps)->ArgName("cpu")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK_CAPTURE(BM_Draw, BrainStem_no_encoding, kBrainStem, kNoEncoding)
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Draw, BrainStem_png, kBrainStem, static_cast<int>(ImageFormat::kPng))
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Draw, BrainStem_exr, kBrainStem, static_cast<int>(ImageFormat::kExr))
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Sequence, BrainStem, kBrainStem, true)
    ->ArgName("encode_threads")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->UseRealTime();

}  // namespace
}  // namespace skinbake

BENCHMARK_MAIN();
