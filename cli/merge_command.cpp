#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.h"
#include "jobs/merge.h"

namespace skinbake::cli {

RunFunction add_merge_command(CLI::App& app) {
  struct Options {
    std::string output;
    std::vector<std::string> parts;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Combine the outputs of --shard K/N runs into what one run would have written");
  cmd->footer(
      "Examples:\n"
      "  skinbake merge out/frames out/frames          # manifest.shard-*.json -> manifest.json\n"
      "  skinbake merge out/anim.pc2 out/              # anim.shard-K-of-N.pc2 -> anim.pc2\n"
      "  skinbake merge out/anim.npy out/anim.shard-*.npy");
  cmd->add_option("output", o->output,
                  "A render/weights folder (writes its manifest.json) or a cache file (.pc2, "
                  ".mdd, .npy, .obj)")
      ->required();
  cmd->add_option("parts", o->parts,
                  "The shards' manifests or caches, or folders holding them (every shard of "
                  "OUTPUT found there)")
      ->required();
  cmd->add_flag("--quiet", o->quiet, "Print nothing but errors");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    const MergeReport report = merge_shards(
        o->output, std::vector<std::filesystem::path>(o->parts.begin(), o->parts.end()));
    if (!o->quiet)
      std::cout << fmt::format("{}: {} shards merged, {} frames\n", report.written.string(),
                               report.shards, report.frames);
    return 0;
  };
}

}  // namespace skinbake::cli
