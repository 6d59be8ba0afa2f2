// Subcommand registration: each adds itself to the CLI11 app and returns the function that runs
// it after parsing. A run function returns the process exit code; errors are thrown as
// skinbake::Error and reported once in main().
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace skinbake::cli {

using RunFunction = std::function<int()>;

// `skinbake info ASSET [--json] [--clip C] [--fps F] [--frames A-B]`
RunFunction add_info_command(CLI::App& app);

// `skinbake bake ASSET OUT [--format] [frame options] [--space] [--normals] [--include-rigid]
//  [--skinner gpu|cpu] [--gl auto|egl|osmesa] [--device N] [--verbose] [--quiet]`
RunFunction add_bake_command(CLI::App& app);

// `skinbake render ASSET OUTDIR [frame options] [--size WxH] [--format] [--pattern] [--camera]
//  [--fov] [--background] [--msaa] [--shading] [--depth] [--resume] [--gl] [--device] [--quiet]`
RunFunction add_render_command(CLI::App& app);

// `skinbake weights ASSET OUTDIR --joint INDEX|NAME [--skin N] [--mode joint|dominant|count|sum]
//  [--animate] [--legend]` plus the render options.
RunFunction add_weights_command(CLI::App& app);

}  // namespace skinbake::cli
