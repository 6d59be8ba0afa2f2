#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "core/error.h"
#include "frame_options.h"
#include "import/load_scene.h"
#include "report/scene_info.h"

namespace skinbake::cli {

RunFunction add_info_command(CLI::App& app) {
  struct Options {
    std::string asset;
    bool json = false;
    FrameOptions frames;
  };
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("info",
                                     "Describe an asset: meshes, skins, joint tree, clips, the "
                                     "frames a command would step, warnings");
  cmd->footer(
      "Examples:\n"
      "  skinbake info examples/tube/tube.gltf\n"
      "  skinbake info anim.dae --json > anim.json\n"
      "  skinbake info anim.glb --clip Walk --fps 24");
  cmd->add_option("asset", options->asset, "glTF (.gltf/.glb) asset")->required();
  cmd->add_flag("--json", options->json, "Print the report as JSON (schema in README)");
  add_frame_options(*cmd, options->frames);

  return [cmd, options]() -> int {
    if (!cmd->parsed()) return -1;
    Diagnostics diagnostics;
    // Lenient load: list every data problem instead of stopping at the first.
    const Scene scene = load_scene(options->asset, diagnostics, LoadOptions{/*strict=*/false});
    const FrameSelection selection = select_frames(scene, options->frames);
    const nlohmann::json info = scene_info(scene, diagnostics, selection);
    std::cout << (options->json ? info.dump(2) + "\n" : format_scene_info(info)) << std::flush;
    if (!scene.report.errors.empty()) {
      throw InputError(fmt::format("{} ({} problem{} listed in the report)",
                                   scene.report.errors.front(), scene.report.errors.size(),
                                   scene.report.errors.size() == 1 ? "" : "s"));
    }
    return 0;
  };
}

}  // namespace skinbake::cli
