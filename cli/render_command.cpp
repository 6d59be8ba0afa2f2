#include <memory>

#include "commands.h"
#include "core/error.h"
#include "import/load_scene.h"
#include "render/weight_colors.h"
#include "render_options.h"

namespace skinbake::cli {

RunFunction add_render_command(CLI::App& app) {
  struct Options {
    RenderCliOptions render;
    bool weights_pass = false;
    std::string joint, mode = "joint";
    int skin = 0;
    CheckOptions check;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("render", "Render the GPU-skinned animation to an image sequence");
  cmd->footer(
      "Examples:\n"
      "  skinbake render examples/tube/tube.gltf out/frames --size 512x512\n"
      "  skinbake render anim.dae out/exr --format exr --depth --camera three-quarter\n"
      "  skinbake render anim.glb out/frames --weights-pass --joint Hips --resume");
  add_render_options(*cmd, o->render);
  cmd->add_flag("--weights-pass", o->weights_pass,
                "Also write weight images (weights_%04d) of the same frames");
  cmd->add_option("--joint", o->joint, "With --weights-pass: joint index or name");
  cmd->add_option("--skin", o->skin, "With --weights-pass: skin index")->capture_default_str();
  cmd->add_option("--weights-mode", o->mode, "With --weights-pass: joint, dominant, count or sum")
      ->capture_default_str();
  add_check_options(*cmd, o->check);
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    RenderSequenceOptions options = to_sequence_options(o->render);
    refuse_sharded_check(o->check, options.shard);
    Diagnostics diagnostics;
    const Scene scene = load_scene(o->render.asset, diagnostics);
    if (o->weights_pass) {
      if (o->joint.empty()) throw InputError("--weights-pass needs --joint INDEX|NAME");
      const WeightMode mode = parse_weight_mode(o->mode);
      WeightColors colors =
          weight_colors(scene, o->skin, find_joint(scene, o->skin, o->joint), mode);
      options.second_pass_colors = std::move(colors.per_mesh);
      options.second_pass_map_weight = std::move(colors.map_weight);
      options.command_options["weights_pass"] = {
          {"joint", o->joint}, {"skin", o->skin}, {"mode", o->mode}};
    }
    return run_checked(o->check, o->render.output, "", [&](const std::string& output) {
      options.output_dir = output;
      RenderCliOptions cli = o->render;
      cli.output = output;
      run_render(scene, cli, options, diagnostics);
    });
  };
}

}  // namespace skinbake::cli
