#include "app.h"

#include "core/version.h"

namespace skinbake::cli {

std::vector<RunFunction> add_commands(CLI::App& app) {
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);
  return {add_info_command(app),    add_bake_command(app), add_render_command(app),
          add_weights_command(app), add_diff_command(app), add_vat_command(app),
          add_merge_command(app),   add_batch_command(app)};
}

}  // namespace skinbake::cli
