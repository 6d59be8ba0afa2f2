#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "frame_options.h"
#include "import/load_scene.h"
#include "printable.h"
#include "vat/vat.h"

namespace skinbake::cli {

RunFunction add_vat_command(CLI::App& app) {
  struct Options {
    std::string asset, output, name, layout = "openvat", position = "offset", normals = "none",
                                     format = "exr-half", skinner = "auto", skinning = "linear",
                                     gl = "auto";
    FrameOptions frames;
    int max_width = 4096, device = -1;
    bool pot = false, include_rigid = false, quiet = false, verbose = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "vat", "Bake vertex animation textures (VAT) and their mesh for game engines");
  cmd->footer(
      "Examples:\n"
      "  skinbake vat examples/tube/tube.gltf out/vat\n"
      "  skinbake vat anim.glb out/vat --layout rows --format png16 --normals texture --pot\n"
      "  skinbake vat anim.dae out/vat --clip Run --fps 24 --max-width 2048 --normals packed");
  cmd->add_option("asset", o->asset, "Asset (.gltf, .glb, .dae, .fbx, ...)")->required();
  cmd->add_option("outdir", o->output, "Folder for the textures, <name>.glb and vat.json")
      ->required();
  add_frame_options(*cmd, o->frames);
  cmd->add_option(
         "--layout", o->layout,
         "openvat (OpenVAT: vertices wrap, frames below) or rows (one row block per frame)")
      ->capture_default_str();
  cmd->add_option("--max-width", o->max_width, "Most texels per row (up to 8192)")
      ->capture_default_str();
  cmd->add_flag("--pot", o->pot, "Round both sides up to powers of two");
  cmd->add_option("--position", o->position,
                  "offset (from the rest position, what VAT shaders add) or absolute")
      ->capture_default_str();
  cmd->add_option("--normals", o->normals,
                  "none, texture (a second texture) or packed (below the positions)")
      ->capture_default_str();
  cmd->add_option("--format", o->format, "exr-half, exr-float or png16")->capture_default_str();
  cmd->add_option("--name", o->name, "File name stem (default: the asset's)");
  cmd->add_flag("--include-rigid", o->include_rigid,
                "Append rigid (unskinned) meshes after the skinned ones");
  cmd->add_option("--skinner", o->skinner, "auto, gpu, cpu or reference (as for bake)")
      ->capture_default_str();
  cmd->add_option("--skinning", o->skinning, "linear or dq")->capture_default_str();
  cmd->add_option("--gl", o->gl, "GL backend: auto, egl or osmesa")->capture_default_str();
  cmd->add_option("--device", o->device, "EGL device index");
  cmd->add_flag("--verbose", o->verbose, "Print the skinner and the texture plan on stderr");
  cmd->add_flag("--quiet", o->quiet, "Print nothing but errors");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    VatOptions options;
    options.output_dir = o->output;
    options.name = o->name;
    options.layout = parse_vat_layout(o->layout);
    options.max_width = o->max_width;
    options.pot = o->pot;
    if (o->position != "offset" && o->position != "absolute")
      throw InputError(fmt::format("--position must be offset or absolute, not '{}'", o->position));
    options.offset = o->position == "offset";
    options.normals = parse_vat_normals(o->normals);
    options.format = parse_vat_format(o->format);
    options.bake.clip = o->frames.clip;
    options.bake.frames = o->frames.frames;
    options.bake.fps = o->frames.fps;
    options.bake.include_rigid = o->include_rigid;
    options.bake.skinner = parse_skinner(o->skinner);
    options.bake.skinning = parse_skinning_method(o->skinning);
    options.bake.gl = GlOptions{parse_gl_backend(o->gl), o->device};

    Diagnostics diagnostics;
    const Scene scene = load_scene(o->asset, diagnostics);
    if (!o->quiet)
      for (const std::string& w : diagnostics.warnings)
        std::cerr << "skinbake: warning: " << printable(w) << "\n";
    const VatReport report = bake_vat(scene, options);
    const VatTexture& t = report.texture;
    if (o->verbose)
      std::cerr << fmt::format(
          "skinbake: skinner {} ({}{}); {} layout, {} columns x {} blocks\n",
          skinner_name(report.bake.skinner), report.bake.skinner_reason,
          report.bake.cpu_kernel.empty() ? "" : "; kernel " + report.bake.cpu_kernel,
          vat_layout_name(t.layout), t.columns, t.blocks);
    if (!o->quiet)
      std::cout << fmt::format("{}: {} vertices x {} frames in a {}x{} texture\n", o->output,
                               t.vertices, t.frames, t.width, t.height);
    return 0;
  };
}

}  // namespace skinbake::cli
