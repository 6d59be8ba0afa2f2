#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <stdlib.h>

#include "cache/atomic_file.h"
#include "commands.h"
#include "compare/diff.h"
#include "core/error.h"
#include "memory_option.h"

namespace skinbake::cli {

void add_diff_options(CLI::App& cmd, DiffCliOptions& o) {
  cmd.add_option("--fail", o.options.fail,
                 "Per-channel difference (0..1) above which a pixel fails")
      ->capture_default_str();
  cmd.add_option("--failpercent", o.options.fail_percent,
                 "A frame fails when more than this % of pixels fail")
      ->capture_default_str();
  cmd.add_option("--warn", o.options.warn, "Per-channel difference above which a pixel warns")
      ->capture_default_str();
  cmd.add_option("--warnpercent", o.options.warn_percent,
                 "A frame warns when more than this % of pixels warn")
      ->capture_default_str();
  cmd.add_option("--hardfail", o.options.hard_fail, "Any pixel above this fails the frame")
      ->capture_default_str();
  cmd.add_option("--cache-tol", o.options.cache_tolerance,
                 "Vertex caches: max distance / bounding-box diagonal")
      ->capture_default_str();
  cmd.add_option("--diff-dir", o.diff_dir, "Write a heat map of each failing image here");
  cmd.add_option("--report", o.report, "Write a JSON report (every file's metrics and verdict)");
  cmd.add_option("--junit", o.junit, "Write a JUnit XML report (one test case per file)");
}

int report_diff(const DiffResult& result, const DiffCliOptions& o) {
  auto write = [](const std::string& path, const std::string& text) {
    AtomicFile file(path);
    file.write(text);
    file.commit();
  };
  if (!o.report.empty()) write(o.report, result.report().dump(2) + "\n");
  if (!o.junit.empty()) write(o.junit, result.junit_xml());
  std::cout << result.summary();
  return result.exit_code();
}

void add_check_options(CLI::App& cmd, CheckOptions& o) {
  cmd.add_option("--check", o.expected,
                 "Compare the outputs with these goldens (exit 1 on a regression)");
  cmd.add_option("--keep-actual", o.keep_actual,
                 "With --check: keep the outputs here when they fail");
  cmd.add_flag("--update-goldens", o.update_goldens,
               "With --check: overwrite the goldens with the new outputs");
  add_diff_options(cmd, o.diff);
}

int run_checked(const CheckOptions& check, const std::string& output, const std::string& name,
                const std::function<void(const std::string& output)>& produce) {
  if (check.expected.empty()) {
    produce(output);
    return 0;
  }
  std::string pattern = (std::filesystem::temp_directory_path() / "skinbake-check-XXXXXX").string();
  if (!mkdtemp(pattern.data())) throw OutputError("cannot create a temporary folder for --check");
  const std::filesystem::path temp = pattern;
  struct Cleanup {
    std::filesystem::path path;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  } cleanup{temp};
  const std::filesystem::path produced = name.empty() ? temp : temp / name;
  produce(produced.string());
  auto copy_out = [&](const std::filesystem::path& to) {
    std::error_code ec;
    if (name.empty()) {
      std::filesystem::create_directories(to, ec);
      std::filesystem::copy(temp, to,
                            std::filesystem::copy_options::overwrite_existing |
                                std::filesystem::copy_options::recursive,
                            ec);
    } else {
      if (to.has_parent_path()) std::filesystem::create_directories(to.parent_path(), ec);
      std::filesystem::copy_file(produced, to, std::filesystem::copy_options::overwrite_existing,
                                 ec);
    }
    if (ec) throw OutputError(fmt::format("{}: cannot be written: {}", to.string(), ec.message()));
  };
  if (check.update_goldens) {
    copy_out(check.expected);
    std::cout << fmt::format("{}: goldens updated\n", check.expected);
    return 0;
  }
  const DiffResult result =
      diff_paths(check.expected, produced, check.diff.options, check.diff.diff_dir);
  const int code = report_diff(result, check.diff);
  if (code != 0 && !check.keep_actual.empty()) copy_out(check.keep_actual);
  return code;
}

RunFunction add_diff_command(CLI::App& app) {
  struct Options {
    std::string expected, actual;
    DiffCliOptions diff;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("diff", "Compare outputs with goldens: images, vertex caches, manifests");
  cmd->footer(
      "Examples:\n"
      "  skinbake diff goldens/ out/frames/ --fail 0.047 --failpercent 0.1\n"
      "  skinbake diff goldens/tube.pc2 out/tube.pc2 --cache-tol 1e-5\n"
      "  skinbake diff goldens/ out/ --report out/diff.json --junit out/diff.xml --diff-dir "
      "out/heat");
  cmd->add_option("expected", o->expected, "Golden file or folder")->required();
  cmd->add_option("actual", o->actual, "File or folder to check")->required();
  add_diff_options(*cmd, o->diff);
  add_memory_option(*cmd);
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    return report_diff(diff_paths(o->expected, o->actual, o->diff.options, o->diff.diff_dir),
                       o->diff);
  };
}

void refuse_sharded_check(const CheckOptions& check, const Shard& shard) {
  if (shard.sharded() && !check.expected.empty())
    throw InputError("--check compares a whole output: merge the shards, then run skinbake diff");
}

}  // namespace skinbake::cli
