#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "app.h"
#include "commands.h"
#include "core/error.h"
#include "jobs/batch.h"
#include "jobs/process_runner.h"
#include "jobs/shard.h"
#include "printable.h"

namespace skinbake::cli {
namespace {

// Parses a task's command line with the real subcommand parsers (a fresh app, nothing run), so a
// misspelt option or a bad value fails the whole batch before any task starts.
void check_command_line(const std::string& jobs_file, const BatchTask& task) {
  CLI::App app;
  // The run functions own the options the parsers write into: kept alive through the parse.
  const std::vector<RunFunction> commands = add_commands(app);
  std::vector<std::string> reversed(task.args.rbegin(), task.args.rend());  // CLI11's order
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InputError(fmt::format("{}: {} ({}): {} (in: skinbake {})", jobs_file, task.entry,
                                 task.name, e.what(), shell_quote(task.args)));
  }
}

// The last non-empty line of a task's output: its error message, for the progress line.
std::string last_line(const std::string& output) {
  size_t end = output.find_last_not_of("\r\n");
  if (end == std::string::npos) return "";
  const size_t begin = output.rfind('\n', end);
  return output.substr(begin == std::string::npos ? 0 : begin + 1,
                       end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

std::string self_path() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("skinbake") : self.string();
}

}  // namespace

RunFunction add_batch_command(CLI::App& app) {
  struct Options {
    std::string jobs_file, shard;
    int jobs = 0, shard_count = 0;
    bool dry_run = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Run many render, weights and bake commands from a JSON job list");
  cmd->footer(
      "Examples:\n"
      "  skinbake batch jobs.json --jobs 2\n"
      "  skinbake batch jobs.json --dry-run\n"
      "  sbatch --array=0-9 --wrap 'skinbake batch jobs.json --shard auto'\n"
      "The job file's format: README, \"Batches\".");
  cmd->add_option("jobs_file", o->jobs_file, "The job list (schema skinbake-batch/1)")->required();
  cmd->add_option("--jobs", o->jobs,
                  "Tasks run at once, each a skinbake process with its own GL context (default: "
                  "one per core)");
  cmd->add_option("--shard", o->shard,
                  "Run chunk K of N of the task list: K/N, or auto to read the scheduler's index");
  cmd->add_option(
      "--shard-count", o->shard_count,
      "With --shard auto: the number of shards, where the scheduler gives only an index");
  cmd->add_flag("--dry-run", o->dry_run, "Print each task's command line; run nothing");
  cmd->add_flag("--quiet", o->quiet, "Print only failures and the summary");
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    const Shard shard = resolve_shard(o->shard, o->shard_count, process_environment());
    if (o->jobs < 0) throw InputError(fmt::format("--jobs {} is negative", o->jobs));
    std::vector<BatchTask> tasks = read_batch(o->jobs_file);
    for (const BatchTask& task : tasks) check_command_line(o->jobs_file, task);
    const size_t all = tasks.size();
    // A scheduler's tasks split the job list, each job whole.
    const Chunk chunk = shard_chunk(static_cast<int>(tasks.size()), shard);
    tasks = std::vector<BatchTask>(tasks.begin() + chunk.first,
                                   tasks.begin() + chunk.first + chunk.count);

    const std::string program = self_path();
    std::vector<std::vector<std::string>> argvs;
    for (const BatchTask& task : tasks) {
      argvs.push_back({program});
      argvs.back().insert(argvs.back().end(), task.args.begin(), task.args.end());
      argvs.back().push_back("--quiet");
    }
    if (o->dry_run) {
      for (const auto& argv : argvs) std::cout << shell_quote(argv) << "\n";
      return 0;
    }
    if (tasks.empty()) {
      std::cout << fmt::format("batch: shard {}/{} has none of the {} tasks\n", shard.index,
                               shard.count, all);
      return 0;
    }
    const int parallel =
        o->jobs > 0 ? o->jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::vector<int> codes(tasks.size(), 0);
    size_t finished = 0;
    run_processes(argvs, parallel, [&](size_t i, const ProcessResult& result) {
      codes[i] = result.exit_code;
      ++finished;
      if (result.exit_code == 0 && o->quiet) return;
      std::string line =
          fmt::format("[{}/{}] {:<6} {} ({:.1f} s)", finished, tasks.size(),
                      result.exit_code == 0 ? "ok" : "FAILED", tasks[i].name, result.seconds);
      if (result.signal)
        line += fmt::format(": killed by signal {}", result.signal);
      else if (result.exit_code != 0)
        line += fmt::format(": exit {}: {}", result.exit_code, last_line(result.output));
      (result.exit_code == 0 ? std::cout : std::cerr) << printable(line) << std::endl;
    });
    std::vector<std::string> failed;
    int code = 0;
    for (size_t i = 0; i < tasks.size(); ++i)
      if (codes[i] != 0) {
        failed.push_back(tasks[i].name);
        if (code == 0) code = codes[i];  // the first failed task's, in job-file order
      }
    std::string summary = fmt::format("batch: {} tasks, {} ok, {} failed", tasks.size(),
                                      tasks.size() - failed.size(), failed.size());
    for (size_t i = 0; i < failed.size(); ++i) summary += (i ? ", " : ": ") + failed[i];
    (failed.empty() ? std::cout : std::cerr) << printable(summary) << "\n";
    return code;
  };
}

}  // namespace skinbake::cli
