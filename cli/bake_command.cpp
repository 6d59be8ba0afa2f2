#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "bake/bake.h"
#include "commands.h"
#include "frame_options.h"
#include "import/load_scene.h"
#include "printable.h"

namespace skinbake::cli {

RunFunction add_bake_command(CLI::App& app) {
  struct Options {
    std::string asset, output, format, space = "world", skinner = "auto", gl = "auto",
                                       skinning = "linear";
    FrameOptions frames;
    int device = -1;
    bool normals = false, include_rigid = false, verbose = false, quiet = false;
    CheckOptions check;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("bake", "Write the skinned vertices of every frame as a vertex cache");
  cmd->footer(
      "Examples:\n"
      "  skinbake bake examples/tube/tube.gltf out/tube.pc2\n"
      "  skinbake bake anim.dae out/anim.npy --frames 0-120 --fps 24 --normals\n"
      "  skinbake bake anim.glb out/anim.obj --include-rigid --skinning dq --skinner cpu");
  cmd->add_option("asset", options->asset, "Asset to bake (.gltf, .glb, .dae, .fbx, ...)")
      ->required();
  cmd->add_option("output", options->output,
                  "Cache file (.pc2, .mdd, .npy, .obj for an OBJ sequence, .usda)")
      ->required();
  cmd->add_option("--format", options->format,
                  "pc2, mdd, npy, obj or usda (default: from the output's extension)");
  add_frame_options(*cmd, options->frames);
  add_shard_options(*cmd, options->frames);
  cmd->add_option("--space", options->space,
                  "world (Y up, metres) or rest (each mesh's object space)")
      ->capture_default_str();
  cmd->add_flag("--normals", options->normals,
                "Also write skinned normals (NPY: a second array; OBJ: vn; USD: normals)");
  cmd->add_flag("--include-rigid", options->include_rigid,
                "Append rigid (unskinned) meshes after the skinned ones");
  cmd->add_option("--skinner", options->skinner,
                  "auto (GPU on a hardware GL driver, else cpu), gpu (offscreen GL), cpu (the fast "
                  "CPU skinner) or reference (the double-precision CPU reference)")
      ->capture_default_str();
  cmd->add_option("--skinning", options->skinning,
                  "linear (linear blend) or dq (dual quaternion: keeps the volume of bent joints)")
      ->capture_default_str();
  cmd->add_option("--gl", options->gl, "GL backend: auto, egl or osmesa")->capture_default_str();
  cmd->add_option("--device", options->device, "EGL device index (default: the first GPU)");
  cmd->add_flag("--verbose", options->verbose, "Print the GL context and timings on stderr");
  cmd->add_flag("--quiet", options->quiet, "Print nothing but errors");
  add_check_options(*cmd, options->check);

  return [cmd, options]() -> int {
    if (!cmd->parsed()) return -1;
    BakeOptions bake_options;
    bake_options.output = options->output;
    bake_options.format = options->format.empty() ? cache_format_of(options->output)
                                                  : parse_cache_format(options->format);
    bake_options.clip = options->frames.clip;
    bake_options.frames = options->frames.frames;
    bake_options.fps = options->frames.fps;
    bake_options.space = parse_space(options->space);
    bake_options.normals = options->normals;
    bake_options.include_rigid = options->include_rigid;
    bake_options.skinner = parse_skinner(options->skinner);
    bake_options.skinning = parse_skinning_method(options->skinning);
    bake_options.gl = GlOptions{parse_gl_backend(options->gl), options->device};
    bake_options.shard = resolve_shard(options->frames);
    refuse_sharded_check(options->check, bake_options.shard);

    Diagnostics diagnostics;
    const Scene scene = load_scene(options->asset, diagnostics);
    if (!options->quiet)
      for (const std::string& w : diagnostics.warnings)
        std::cerr << "skinbake: warning: " << printable(w) << "\n";
    // With --check the cache is baked under its own name in a temporary folder and compared.
    BakeReport report;
    const int code = run_checked(options->check, options->output,
                                 std::filesystem::path(options->output).filename().string(),
                                 [&](const std::string& output) {
                                   bake_options.output = output;
                                   report = bake(scene, bake_options);
                                 });
    if (!options->check.expected.empty()) return code;
    if (options->verbose) {
      std::cerr << fmt::format("skinbake: skinner {} ({})\n", skinner_name(report.skinner),
                               report.skinner_reason);
      if (!report.cpu_kernel.empty())
        std::cerr << fmt::format("skinbake: fast CPU skinner kernel {}\n", report.cpu_kernel);
      if (report.gl)
        std::cerr << fmt::format("skinbake: GL {} (device {}): {} | {}\n", report.gl->backend,
                                 report.gl->device, report.gl->renderer, report.gl->version);
      std::cerr << fmt::format(
          "skinbake: {} frames x {} vertices; skinning {:.3f} s, readback {:.3f} s, writing {:.3f} "
          "s\n",
          report.frames, report.vertices, report.skinning_seconds, report.readback_seconds,
          report.writing_seconds);
    }
    if (!options->quiet)
      std::cout << fmt::format("{}: {} frames x {} vertices ({})\n",
                               bake_output_path(bake_options).string(), report.frames,
                               report.vertices, cache_format_name(bake_options.format));
    return 0;
  };
}

}  // namespace skinbake::cli
