// Subcommand registration: each adds itself to the CLI11 app and returns the function that runs
// it after parsing. A run function returns the process exit code; errors are thrown as
// skinbake::Error and reported once in main().
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

#include "compare/diff.h"
#include "jobs/shard.h"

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

// `skinbake diff EXPECTED ACTUAL [--fail T] [--failpercent P] [--warn T] [--warnpercent P]
//  [--hardfail T] [--cache-tol REL] [--diff-dir DIR] [--report FILE.json] [--junit FILE.xml]`
RunFunction add_diff_command(CLI::App& app);

// `skinbake vat ASSET OUTDIR [frame options] [--layout openvat|rows] [--max-width N] [--pot]
//  [--position offset|absolute] [--normals none|texture|packed] [--format exr-half|exr-float|png16]
//  [--name N] [--include-rigid] [--skinner] [--skinning] [--gl] [--device] [--verbose] [--quiet]`
RunFunction add_vat_command(CLI::App& app);

// `skinbake merge OUT PARTS...|FOLDER [--quiet]`: shard outputs into one (jobs/merge.h).
RunFunction add_merge_command(CLI::App& app);

// `skinbake batch JOBS.json [--jobs N] [--shard K/N|auto] [--dry-run] [--quiet]`: many
// commands, each in a child process (jobs/batch.h, jobs/process_runner.h).
RunFunction add_batch_command(CLI::App& app);

// The comparison options, shared by `diff` and the commands' --check.
struct DiffCliOptions {
  DiffOptions options;
  std::string diff_dir, report, junit;
};
void add_diff_options(CLI::App& cmd, DiffCliOptions& options);
// Writes the reports asked for, prints the summary, returns the exit code (0 pass, 1 failure).
int report_diff(const DiffResult& result, const DiffCliOptions& options);

// --check EXPECTED [--keep-actual DIR] [--update-goldens] plus the diff options, on render,
// weights and bake.
struct CheckOptions {
  std::string expected, keep_actual;
  bool update_goldens = false;
  DiffCliOptions diff;
};
void add_check_options(CLI::App& cmd, CheckOptions& options);
// With --check: runs `produce(dir)` into a temporary folder, then compares `dir / name` (name
// empty: the whole folder) with EXPECTED, keeps or promotes the outputs as asked, and returns
// diff's exit code. Without --check: produce(output) and 0.
int run_checked(const CheckOptions& check, const std::string& output, const std::string& name,
                const std::function<void(const std::string& output)>& produce);
// --check compares whole outputs: with a shard it throws InputError (merge, then diff).
void refuse_sharded_check(const CheckOptions& check, const Shard& shard);

}  // namespace skinbake::cli
