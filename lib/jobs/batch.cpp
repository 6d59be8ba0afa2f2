#include "jobs/batch.h"

#include <fstream>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_file.h"

namespace skinbake {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Options a batch entry may not set: the batch owns the clip (from "clips"), the shard (batch
// shards the job list), the output verbosity, and --check (batch is for producing outputs).
const std::set<std::string> kReservedOptions = {"clip",  "shard",   "shard-count", "quiet",
                                                "check", "verbose", "help"};

[[noreturn]] void bad(const fs::path& file, const std::string& where, const std::string& what) {
  throw InputError(fmt::format("{}: {}: {}", file.string(), where, what));
}

// A string member, or a list of strings; an absent member is an empty list.
std::vector<std::string> strings(const json& entry, const char* key, const fs::path& file,
                                 const std::string& where) {
  std::vector<std::string> values;
  if (!entry.contains(key)) return values;
  const json& value = entry[key];
  if (value.is_string()) return {value.get<std::string>()};
  if (!value.is_array() || value.empty())
    bad(file, where + "." + key, "must be a string or a non-empty list of strings");
  for (size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_string() || value[i].get<std::string>().empty())
      bad(file, fmt::format("{}.{}[{}]", where, key, i), "must be a non-empty string");
    values.push_back(value[i].get<std::string>());
  }
  return values;
}

// `text` with {asset}, {clip}, {job} and {command} replaced; other braces are an error.
std::string expand(const std::string& text, const std::string& asset, const std::string& clip,
                   const std::string& job, const std::string& command, const fs::path& file,
                   const std::string& where) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '{') {
      out += text[i];
      continue;
    }
    const size_t close = text.find('}', i);
    const std::string name = close == std::string::npos ? "" : text.substr(i + 1, close - i - 1);
    if (name == "asset")
      out += asset;
    else if (name == "job")
      out += job;
    else if (name == "command")
      out += command;
    else if (name == "clip") {
      if (clip.empty()) bad(file, where, "uses {clip}, but its job lists no \"clips\"");
      out += clip;
    } else
      bad(file, where,
          fmt::format("unknown placeholder in '{}' (use {{asset}}, {{clip}}, {{job}}, "
                      "{{command}})",
                      text));
    i = close;
  }
  return out;
}

// An entry's options as command-line arguments: true -> --name, false -> nothing, a number or a
// string -> --name value. The command's own parser checks names and values later.
std::vector<std::string> option_args(const json& options, const fs::path& file,
                                     const std::string& where) {
  std::vector<std::string> args;
  if (options.is_null()) return args;
  if (!options.is_object()) bad(file, where, "must be an object of option names and values");
  for (const auto& [key, value] : options.items()) {
    const std::string at = where + "." + key;
    std::string name = key;
    for (char& c : name)
      if (c == '_') c = '-';
    if (name.empty() ||
        name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos)
      bad(file, at, "is not an option name (lower case, as in --help, without the dashes)");
    if (kReservedOptions.count(name))
      bad(file, at,
          name == "clip" ? "set clips with the job's \"clips\" list"
                         : fmt::format("--{} is set by batch itself, not per entry", name));
    if (value.is_boolean()) {
      if (value.get<bool>()) args.push_back("--" + name);
    } else if (value.is_number_integer() || value.is_number_float()) {
      args.push_back("--" + name);
      args.push_back(value.dump());
    } else if (value.is_string()) {
      args.push_back("--" + name);
      args.push_back(value.get<std::string>());
    } else {
      bad(file, at, "must be true/false, a number or a string");
    }
  }
  return args;
}

}  // namespace

std::vector<BatchTask> read_batch(const fs::path& path) {
  const json root = read_json_file(path);
  if (!root.is_object() || !root.contains("jobs") || !root["jobs"].is_array())
    bad(path, "(file)", "must be an object with a \"jobs\" list (README, \"Batches\")");
  if (root.contains("schema") && root["schema"] != "skinbake-batch/1")
    bad(path, "schema", "must be \"skinbake-batch/1\"");
  for (const auto& [key, value] : root.items())
    if (key != "jobs" && key != "schema") bad(path, key, "is not a batch key (schema, jobs)");
  const fs::path base = path.parent_path();
  auto resolve = [&](const std::string& p) {
    return fs::path(p).is_absolute() || base.empty() ? p : (base / p).string();
  };

  std::vector<BatchTask> tasks;
  std::set<std::string> outputs;  // two tasks writing one output would race
  const json& jobs = root["jobs"];
  if (jobs.empty()) bad(path, "jobs", "is empty");
  for (size_t j = 0; j < jobs.size(); ++j) {
    const std::string where = fmt::format("jobs[{}]", j);
    const json& job = jobs[j];
    if (!job.is_object()) bad(path, where, "must be an object");
    for (const auto& [key, value] : job.items())
      if (key != "name" && key != "asset" && key != "assets" && key != "clips" && key != "outputs")
        bad(path, where + "." + key, "is not a job key (name, asset or assets, clips, outputs)");
    if (job.contains("asset") == job.contains("assets"))
      bad(path, where, "needs exactly one of \"asset\" and \"assets\"");
    const std::vector<std::string> assets =
        strings(job, job.contains("asset") ? "asset" : "assets", path, where);
    std::vector<std::string> clips = strings(job, "clips", path, where);
    const bool named_clips = !clips.empty();
    if (!named_clips) clips.push_back("");  // the asset's first clip
    if (job.contains("name") &&
        (!job["name"].is_string() || job["name"].get<std::string>().empty()))
      bad(path, where + ".name", "must be a non-empty string");
    if (!job.contains("outputs") || !job["outputs"].is_array() || job["outputs"].empty())
      bad(path, where + ".outputs", "must be a non-empty list of outputs");
    const json& outs = job["outputs"];
    for (const std::string& asset : assets) {
      const std::string stem = fs::path(asset).stem().string();
      const std::string job_name = job.value("name", stem);
      for (const std::string& clip : clips)
        for (size_t o = 0; o < outs.size(); ++o) {
          const std::string at = fmt::format("{}.outputs[{}]", where, o);
          const json& out = outs[o];
          if (!out.is_object()) bad(path, at, "must be an object");
          for (const auto& [key, value] : out.items())
            if (key != "command" && key != "output" && key != "options")
              bad(path, at + "." + key, "is not an output key (command, output, options)");
          const std::string command = out.value("command", "");
          if (command != "render" && command != "weights" && command != "bake")
            bad(path, at + ".command", "must be \"render\", \"weights\" or \"bake\"");
          if (!out.contains("output") || !out["output"].is_string() ||
              out["output"].get<std::string>().empty())
            bad(path, at + ".output", "must be a non-empty path");
          const std::string output = resolve(expand(out["output"].get<std::string>(), stem, clip,
                                                    job_name, command, path, at + ".output"));
          const std::string key = fs::path(output).lexically_normal().string();
          if (!outputs.insert(key).second)
            bad(path, at + ".output",
                fmt::format("'{}' is written by an earlier task too (add {{asset}} or {{clip}})",
                            output));
          BatchTask task;
          task.name = job_name + (named_clips ? "/" + clip : "") + "/" + command;
          task.entry = at;
          task.args = {command, resolve(asset), output};
          if (named_clips) task.args.insert(task.args.end(), {"--clip", clip});
          const std::vector<std::string> options =
              option_args(out.contains("options") ? out["options"] : json(), path, at + ".options");
          task.args.insert(task.args.end(), options.begin(), options.end());
          tasks.push_back(std::move(task));
        }
    }
  }
  return tasks;
}

std::string shell_quote(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& arg : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                           "0123456789-_./=:,+%@") == std::string::npos;
    if (plain) {
      line += arg;
      continue;
    }
    line += '\'';
    for (char c : arg) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

}  // namespace skinbake
