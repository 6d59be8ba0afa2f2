// `skinbake batch JOBS.json`: many assets x clips x outputs, each one skinbake command line.
// The file format (schema "skinbake-batch/1") is documented in README ("Batches"); this module
// validates it and expands it into tasks, with errors that name the bad entry.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace skinbake {

struct BatchTask {
  std::string name;               // "<job>/<clip>/<command>", for progress lines and the summary
  std::string entry;              // where it comes from in the file: "jobs[J].outputs[O]"
  std::vector<std::string> args;  // the command line after the program name
};

// Reads and expands `path`: relative asset and output paths are taken from the file's folder.
// Throws InputError naming the entry ("jobs[2].outputs[0].options.fps: ...").
std::vector<BatchTask> read_batch(const std::filesystem::path& path);

// One shell-quoted command line (for --dry-run and the logs).
std::string shell_quote(const std::vector<std::string>& argv);

}  // namespace skinbake
