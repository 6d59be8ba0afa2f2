#include "jobs/shard.h"

#include <charconv>
#include <cstdlib>
#include <regex>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

EnvironmentLookup process_environment() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* value = std::getenv(name.c_str());
    if (!value) return std::nullopt;
    return std::string(value);
  };
}

namespace {

// A whole decimal integer (no sign unless negative is allowed, no spaces, no trailing text).
std::optional<long> parse_integer(const std::string& text) {
  long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

long required_integer(const EnvironmentLookup& env, const std::string& name) {
  const std::optional<std::string> text = env(name);
  if (!text) throw InputError(fmt::format("--shard auto: {} is not set", name));
  const std::optional<long> value = parse_integer(*text);
  if (!value) throw InputError(fmt::format("--shard auto: {}='{}' is not an integer", name, *text));
  return *value;
}

Shard checked(long index, long count, const std::string& source) {
  if (count < 1 || count > 1'000'000)
    throw InputError(fmt::format("{}: the shard count {} is outside 1 .. 1000000", source, count));
  if (index < 0 || index >= count)
    throw InputError(
        fmt::format("{}: shard index {} is outside 0 .. {}", source, index, count - 1));
  return Shard{static_cast<int>(index), static_cast<int>(count)};
}

// --shard-count, else SKINBAKE_SHARD_COUNT: the schedulers that give an index but no count.
long explicit_count(int count_option, const EnvironmentLookup& env, const std::string& variable) {
  if (count_option > 0) return count_option;
  if (env("SKINBAKE_SHARD_COUNT")) return required_integer(env, "SKINBAKE_SHARD_COUNT");
  throw InputError(
      fmt::format("--shard auto: {} gives the index but not the count; add --shard-count N or set "
                  "SKINBAKE_SHARD_COUNT",
                  variable));
}

Shard from_scheduler(int count_option, const EnvironmentLookup& env) {
  if (env("SLURM_ARRAY_TASK_ID")) {
    const long id = required_integer(env, "SLURM_ARRAY_TASK_ID");
    const long min = required_integer(env, "SLURM_ARRAY_TASK_MIN");
    const long count = required_integer(env, "SLURM_ARRAY_TASK_COUNT");
    const long step =
        env("SLURM_ARRAY_TASK_STEP") ? required_integer(env, "SLURM_ARRAY_TASK_STEP") : 1;
    if (step < 1 || (id - min) % step != 0)
      throw InputError(fmt::format(
          "--shard auto: SLURM_ARRAY_TASK_ID={} is not on the array's grid (min {}, step {})", id,
          min, step));
    if (count_option > 0 && count_option != count)
      throw InputError(fmt::format("--shard-count {} disagrees with SLURM_ARRAY_TASK_COUNT={}",
                                   count_option, count));
    return checked((id - min) / step, count, "--shard auto (Slurm job array)");
  }
  // Index only: the count comes from the job's definition, passed in.
  for (const auto& [variable, base] :
       {std::pair{"JOB_COMPLETION_INDEX", 0}, std::pair{"AWS_BATCH_JOB_ARRAY_INDEX", 0},
        std::pair{"PARALLEL_SEQ", 1}}) {
    if (!env(variable)) continue;
    const long index = required_integer(env, variable) - base;
    return checked(index, explicit_count(count_option, env, variable),
                   fmt::format("--shard auto ({}={})", variable, index + base));
  }
  throw InputError(
      "--shard auto: no scheduler index is set (SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX, "
      "AWS_BATCH_JOB_ARRAY_INDEX or PARALLEL_SEQ); use --shard K/N outside a scheduler");
}

}  // namespace

Shard resolve_shard(const std::string& spec, int count_option, const EnvironmentLookup& env) {
  if (spec.empty()) {
    if (count_option > 0) throw InputError("--shard-count needs --shard auto");
    return Shard{};
  }
  if (spec == "auto") return from_scheduler(count_option, env);
  if (count_option > 0) throw InputError("--shard-count goes with --shard auto, not --shard K/N");
  const size_t slash = spec.find('/');
  const std::optional<long> index =
      slash == std::string::npos ? std::nullopt : parse_integer(spec.substr(0, slash));
  const std::optional<long> count =
      slash == std::string::npos ? std::nullopt : parse_integer(spec.substr(slash + 1));
  if (!index || !count)
    throw InputError(
        fmt::format("--shard must be K/N (0-based K, e.g. 0/4) or auto, not '{}'", spec));
  return checked(*index, *count, fmt::format("--shard {}", spec));
}

Chunk shard_chunk(int total, const Shard& shard) {
  const int base = total / shard.count, longer = total % shard.count;
  return Chunk{shard.index * base + std::min(shard.index, longer),
               base + (shard.index < longer ? 1 : 0)};
}

FrameRange shard_range(const FrameRange& range, const Shard& shard) {
  const Chunk chunk = shard_chunk(range.count(), shard);
  if (chunk.count == 0)
    throw InputError(fmt::format("--shard {}/{}: the selection has only {} frames", shard.index,
                                 shard.count, range.count()));
  FrameRange part = range;
  part.first = range.first + chunk.first;
  part.last = part.first + chunk.count - 1;
  return part;
}

std::string shard_tag(const Shard& shard) {
  return fmt::format("shard-{}-of-{}", shard.index, shard.count);
}

std::filesystem::path shard_path(const std::filesystem::path& path, const Shard& shard) {
  std::filesystem::path tagged = path.parent_path() / path.stem();
  tagged += "." + shard_tag(shard);
  tagged += path.extension();
  return tagged;
}

std::optional<Shard> parse_shard_tag(const std::string& stem) {
  static const std::regex tag("shard-([0-9]{1,7})-of-([0-9]{1,7})$");
  std::smatch m;
  if (!std::regex_search(stem, m, tag)) return std::nullopt;
  const int index = std::stoi(m[1].str()), count = std::stoi(m[2].str());
  if (count < 1 || index >= count) return std::nullopt;
  return Shard{index, count};
}

}  // namespace skinbake
