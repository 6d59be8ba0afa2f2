#include <memory>

#include <fmt/format.h>

#include "cache/atomic_file.h"
#include "commands.h"
#include "core/error.h"
#include "import/load_scene.h"
#include "render/weight_colors.h"
#include "render_options.h"

namespace skinbake::cli {

RunFunction add_weights_command(CLI::App& app) {
  struct Options {
    RenderCliOptions render;
    std::string joint, mode = "joint";
    int skin = 0, contours = 0;
    bool animate = false, legend = false;
    CheckOptions check;
  };
  auto o = std::make_shared<Options>();
  o->render.pattern = "weights_%04d";
  CLI::App* cmd =
      app.add_subcommand("weights", "Render which vertices a joint moves, and how much");
  cmd->footer(
      "Examples:\n"
      "  skinbake weights examples/tube/tube.gltf out/weights --joint 0\n"
      "  skinbake weights anim.dae out/weights --joint LeftArm --legend\n"
      "  skinbake weights anim.glb out/dominant --mode dominant --animate --frames 0-30");
  add_render_options(*cmd, o->render);
  cmd->add_option("--joint", o->joint, "Joint index (as `info` prints it) or name")->required();
  cmd->add_option("--skin", o->skin, "Skin index")->capture_default_str();
  cmd->add_option("--mode", o->mode,
                  "joint (its total weight), dominant, count (influences) or sum (weights != 1)")
      ->capture_default_str();
  cmd->add_flag("--animate", o->animate,
                "Render every frame of the clip (default: one image of the rest pose)");
  cmd->add_flag("--legend", o->legend, "Draw the colour bar (or swatches) into the image corner");
  cmd->add_option("--contours", o->contours,
                  "Joint mode: dark iso-lines every 1/K of the weight (0: none)")
      ->capture_default_str();
  add_check_options(*cmd, o->check);

  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    RenderSequenceOptions options = to_sequence_options(o->render);
    refuse_sharded_check(o->check, options.shard);
    const WeightMode mode = parse_weight_mode(o->mode);
    if (o->contours < 0 || o->contours > 100)
      throw InputError(fmt::format("--contours must be 0 to 100, not {}", o->contours));
    Diagnostics diagnostics;
    const Scene scene = load_scene(o->render.asset, diagnostics);
    const int joint = find_joint(scene, o->skin, o->joint);
    const auto colors = std::make_shared<WeightColors>(weight_colors(scene, o->skin, joint, mode));
    options.settings.vertex_colors = colors->per_mesh;
    options.settings.map_weight = colors->map_weight;
    options.settings.contours = o->contours;
    options.rest_pose = !o->animate;
    if (o->legend)
      options.overlay = [colors, mode](Image& image) { draw_weight_legend(image, mode, *colors); };
    options.command_options["joint"] = o->joint;
    options.command_options["skin"] = o->skin;
    options.command_options["mode"] = o->mode;
    options.command_options["animate"] = o->animate;
    options.command_options["legend"] = o->legend;
    options.command_options["contours"] = o->contours;
    return run_checked(o->check, o->render.output, "", [&](const std::string& output) {
      options.output_dir = output;
      RenderCliOptions cli = o->render;
      cli.output = output;
      run_render(scene, cli, options, diagnostics);
      AtomicFile legend(std::filesystem::path(output) / "weights_legend.json");
      legend.write(colors->legend.dump(2) + "\n");
      legend.commit();
    });
  };
}

}  // namespace skinbake::cli
