#include "jobs/merge.h"

#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cache/atomic_file.h"
#include "cache/cache_reader.h"
#include "cache/cache_writer.h"
#include "core/error.h"
#include "jobs/shard.h"
#include "render/frame_files.h"

namespace skinbake {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// Keys that differ between shards by design; every other key must be equal in all parts.
const std::set<std::string> kPerShardKeys = {"frames", "first_frame", "last_frame", "shard",
                                             "complete"};

struct Part {
  fs::path manifest_path;
  json manifest;
  Shard shard;
  int first_frame = 0, last_frame = 0;  // the whole selection, as the shard recorded it
};

json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot be read", path.string()));
  json value = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!value.is_object())
    throw InputError(
        fmt::format("{}: is not a skinbake manifest (not a JSON object)", path.string()));
  return value;
}

Part read_part(const fs::path& manifest_path) {
  Part part;
  part.manifest_path = manifest_path;
  part.manifest = read_json(manifest_path);
  const json& shard = part.manifest["shard"];
  if (!shard.is_object() || !shard["index"].is_number_integer() ||
      !shard["count"].is_number_integer() || !shard["first_frame"].is_number_integer() ||
      !shard["last_frame"].is_number_integer())
    throw InputError(
        fmt::format("{}: is not a shard's manifest (no \"shard\" record)", manifest_path.string()));
  part.shard = Shard{shard["index"].get<int>(), shard["count"].get<int>()};
  if (part.shard.count < 1 || part.shard.index < 0 || part.shard.index >= part.shard.count)
    throw InputError(fmt::format("{}: shard {}/{} is out of range", manifest_path.string(),
                                 part.shard.index, part.shard.count));
  part.first_frame = shard["first_frame"].get<int>();
  part.last_frame = shard["last_frame"].get<int>();
  if (part.last_frame < part.first_frame)
    throw InputError(fmt::format("{}: an empty frame range", manifest_path.string()));
  return part;
}

std::string names(const std::vector<int>& shards) {
  std::string text;
  for (int s : shards) text += (text.empty() ? "" : ", ") + std::to_string(s);
  return text;
}

// One part per shard index, all of one split of one selection, from the same asset and options;
// returned in shard order. Throws InputError naming what is missing, repeated or different.
std::vector<Part> check_parts(std::vector<Part> parts) {
  if (parts.empty()) throw InputError("merge: no shard outputs were found among the parts given");
  std::sort(parts.begin(), parts.end(),
            [](const Part& a, const Part& b) { return a.shard.index < b.shard.index; });
  const Part& first = parts.front();
  const int count = first.shard.count;
  std::vector<int> missing, repeated;
  std::vector<int> seen(count, 0);
  for (const Part& part : parts) {
    if (part.shard.count != count)
      throw InputError(fmt::format("{} is shard {} of {}, but {} is one of {}: parts of two splits",
                                   part.manifest_path.string(), part.shard.index, part.shard.count,
                                   first.manifest_path.string(), count));
    if (++seen[part.shard.index] == 2) repeated.push_back(part.shard.index);
  }
  for (int s = 0; s < count; ++s)
    if (!seen[s]) missing.push_back(s);
  if (!repeated.empty())
    throw InputError(fmt::format("merge: shard{} {} of {} given more than once (overlapping parts)",
                                 repeated.size() > 1 ? "s" : "", names(repeated), count));
  if (!missing.empty())
    throw InputError(fmt::format("merge: shard{} {} of {} missing (re-run {})",
                                 missing.size() > 1 ? "s" : "", names(missing), count,
                                 missing.size() > 1
                                     ? fmt::format("each with --shard K/{}", count)
                                     : fmt::format("it with --shard {}/{}", missing[0], count)));
  for (const Part& part : parts) {
    if (part.first_frame != first.first_frame || part.last_frame != first.last_frame)
      throw InputError(fmt::format("{} split frames {}-{}, {} split {}-{}: different selections",
                                   part.manifest_path.string(), part.first_frame, part.last_frame,
                                   first.manifest_path.string(), first.first_frame,
                                   first.last_frame));
    if (part.manifest.contains("complete") && part.manifest["complete"] != true)
      throw InputError(fmt::format("{}: shard {} did not finish (re-run it with --resume)",
                                   part.manifest_path.string(), part.shard.index));
    std::set<std::string> keys;
    for (const json* m : {&part.manifest, &first.manifest})
      for (const auto& item : m->items()) keys.insert(item.key());
    for (const std::string& key : keys) {
      if (kPerShardKeys.count(key)) continue;
      if (!part.manifest.contains(key) || !first.manifest.contains(key) ||
          part.manifest[key] != first.manifest[key])
        throw InputError(
            fmt::format("{} and {} differ in \"{}\" ({} vs {}): not shards of one job",
                        first.manifest_path.string(), part.manifest_path.string(), key,
                        first.manifest.contains(key) ? first.manifest[key].dump() : "absent",
                        part.manifest.contains(key) ? part.manifest[key].dump() : "absent"));
    }
  }
  return parts;
}

Chunk chunk_of(const Part& part) {
  return shard_chunk(part.last_frame - part.first_frame + 1, part.shard);
}

void write_manifest(const fs::path& path, const json& manifest) {
  AtomicFile file(path);
  file.write(manifest.dump(2) + "\n");
  file.commit();
}

// The parts `inputs` name: a folder stands for each file in it that `is_shard_manifest` accepts,
// any other input for the manifest `manifest_of` gives for it.
std::vector<Part> collect_parts(const std::vector<fs::path>& inputs,
                                const std::function<bool(const fs::path&)>& is_shard_manifest,
                                const std::function<fs::path(const fs::path&)>& manifest_of) {
  std::vector<Part> parts;
  for (const fs::path& input : inputs) {
    std::error_code ec;
    if (!fs::is_directory(input, ec)) {
      parts.push_back(read_part(manifest_of(input)));
      continue;
    }
    for (const auto& entry : fs::directory_iterator(input, ec))
      if (is_shard_manifest(entry.path())) parts.push_back(read_part(entry.path()));
  }
  return parts;
}

// --- image and weights sequences ------------------------------------------------------------

MergeReport merge_frames(const fs::path& folder, const std::vector<fs::path>& inputs) {
  std::vector<Part> parts = collect_parts(
      inputs,
      [](const fs::path& file) {
        return file.filename().string().rfind("manifest.shard-", 0) == 0 &&
               file.extension() == ".json" && parse_shard_tag(file.stem().string());
      },
      [](const fs::path& input) { return input; });
  parts = check_parts(std::move(parts));
  json merged = parts.front().manifest;
  merged.erase("shard");
  json frames = json::array();
  for (const Part& part : parts) {
    const Chunk chunk = chunk_of(part);
    const json& listed = part.manifest["frames"];
    if (!listed.is_array() || static_cast<int>(listed.size()) != chunk.count)
      throw InputError(fmt::format(
          "{}: lists {} frames, shard {} of {} has {}", part.manifest_path.string(),
          listed.is_array() ? listed.size() : 0, part.shard.index, part.shard.count, chunk.count));
    for (int i = 0; i < chunk.count; ++i) {
      const json& frame = listed[i];
      const int expected = part.first_frame + chunk.first + i;
      if (!frame.is_object() || frame.value("frame", expected - 1) != expected)
        throw InputError(fmt::format("{}: frame {} is not where shard {} of {} puts it",
                                     part.manifest_path.string(), expected, part.shard.index,
                                     part.shard.count));
      // The images live beside the merged manifest; each must be there, at its recorded size.
      for_each_frame_file(
          frame, [&](const json& entry, const char* key, const char* bytes_key, const char*) {
            if (!entry.contains(key)) return;
            const fs::path file = folder / entry[key].get<std::string>();
            std::error_code ec;
            const auto size = fs::file_size(file, ec);
            if (ec || !entry.contains(bytes_key) || entry[bytes_key] != size)
              throw InputError(
                  fmt::format("{}: frame {} of shard {} is missing or changed since it "
                              "was rendered",
                              file.string(), expected, part.shard.index));
          });
      frames.push_back(frame);
    }
  }
  merged["frames"] = frames;
  merged["complete"] = true;
  const fs::path path = folder / "manifest.json";
  write_manifest(path, merged);
  return MergeReport{path, static_cast<int>(parts.size()), static_cast<int>(frames.size())};
}

// --- vertex caches --------------------------------------------------------------------------

// The manifest of a shard cache given as the cache, or as its manifest.
fs::path cache_manifest_of(const fs::path& part) {
  if (part.extension() == ".json") return part;
  fs::path manifest = part;
  manifest += ".json";
  return manifest;
}

MergeReport merge_cache(const fs::path& output, const std::vector<fs::path>& inputs) {
  const CacheFormat format = cache_format_of(output);
  if (format == CacheFormat::kUsda)
    throw InputError(
        fmt::format("{}: USD text caches are not sharded, so not merged", output.string()));
  const std::string stem = output.stem().string(), ext = output.extension().string();
  // In a folder: every "<stem>.shard-K-of-N<ext>.json".
  std::vector<Part> parts = collect_parts(
      inputs,
      [&](const fs::path& file) {
        const std::string name = file.filename().string(), tail = ext + ".json";
        if (name.size() <= stem.size() + tail.size() + 1 || name.rfind(stem + ".", 0) != 0 ||
            name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
          return false;
        const std::string middle =
            name.substr(stem.size() + 1, name.size() - stem.size() - 1 - tail.size());
        return middle.rfind("shard-", 0) == 0 && parse_shard_tag(middle).has_value();
      },
      cache_manifest_of);
  parts = check_parts(std::move(parts));
  const json& model = parts.front().manifest;
  if (model.value("format", "") != cache_format_name(format))
    throw InputError(fmt::format("{}: holds a {} cache, not {}",
                                 parts.front().manifest_path.string(), model.value("format", "?"),
                                 cache_format_name(format)));
  for (const Part& part : parts) {
    const Chunk chunk = chunk_of(part);
    if (part.manifest.value("first_frame", -1) != part.first_frame + chunk.first ||
        part.manifest.value("frames", -1) != chunk.count)
      throw InputError(fmt::format("{}: does not hold the frames of shard {} of {}",
                                   part.manifest_path.string(), part.shard.index,
                                   part.shard.count));
  }

  CacheLayout layout;
  layout.first_frame = parts.front().first_frame;
  layout.frame_count = parts.front().last_frame - parts.front().first_frame + 1;
  layout.fps = model.value("fps", 30.0);
  layout.normals = model.value("normals", false);
  layout.vertices = model.value("vertices", size_t{0});

  json merged = model;
  merged.erase("shard");
  merged["first_frame"] = layout.first_frame;
  merged["last_frame"] = layout.first_frame + layout.frame_count - 1;
  merged["frames"] = layout.frame_count;
  fs::path manifest_path = output;
  manifest_path += ".json";

  if (format == CacheFormat::kObj) {
    // Every shard wrote its frames into the one sequence; each must be there.
    for (int frame = layout.first_frame; frame < layout.first_frame + layout.frame_count; ++frame) {
      const fs::path file =
          output.parent_path() / (frame < 0 ? fmt::format("{}_-{:04d}.obj", stem, -frame)
                                            : fmt::format("{}_{:04d}.obj", stem, frame));
      std::error_code ec;
      if (!fs::is_regular_file(file, ec))
        throw InputError(
            fmt::format("{}: frame {} of the OBJ sequence is missing", file.string(), frame));
    }
    write_manifest(manifest_path, merged);
    return MergeReport{manifest_path, static_cast<int>(parts.size()), layout.frame_count};
  }

  // The whole cache through the same writer a single bake uses, so the bytes are the same.
  const std::unique_ptr<CacheWriter> writer = open_cache_writer(format, output, layout);
  for (const Part& part : parts) {
    fs::path cache = part.manifest_path;
    cache.replace_extension();  // "<stem>.shard-K-of-N<ext>"
    const CacheData positions = read_cache(cache);
    CacheData normals;
    if (layout.normals && format == CacheFormat::kNpy)
      normals = read_cache(cache.parent_path() / (cache.stem().string() + "_normals.npy"));
    const Chunk chunk = chunk_of(part);
    if (positions.points != static_cast<int>(layout.vertices) ||
        static_cast<int>(positions.frames.size()) != chunk.count ||
        (!normals.frames.empty() && normals.frames.size() != positions.frames.size()))
      throw InputError(fmt::format("{}: holds {} frames of {} vertices; its manifest says {} of {}",
                                   cache.string(), positions.frames.size(), positions.points,
                                   chunk.count, layout.vertices));
    for (int i = 0; i < chunk.count; ++i) {
      const int frame = part.first_frame + chunk.first + i;
      writer->write_frame(frame, frame / layout.fps, positions.frames[i],
                          normals.frames.empty() ? std::span<const glm::vec3>()
                                                 : std::span<const glm::vec3>(normals.frames[i]));
    }
  }
  // As bake does: manifest first, cache last, so a cache in place always has its manifest.
  write_manifest(manifest_path, merged);
  try {
    writer->finish();
  } catch (...) {
    std::error_code ec;
    fs::remove(manifest_path, ec);
    throw;
  }
  return MergeReport{output, static_cast<int>(parts.size()), layout.frame_count};
}

bool is_frames_output(const fs::path& output) {
  std::error_code ec;
  if (fs::is_directory(output, ec) || output.filename() == "manifest.json") return true;
  std::string ext = output.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return !(ext == ".pc2" || ext == ".mdd" || ext == ".npy" || ext == ".obj" || ext == ".usda");
}

}  // namespace

MergeReport merge_shards(const fs::path& output, const std::vector<fs::path>& parts) {
  if (parts.empty()) throw InputError("merge: give the shard outputs (or their folder) after OUT");
  if (!is_frames_output(output)) return merge_cache(output, parts);
  const fs::path folder = output.filename() == "manifest.json" ? output.parent_path() : output;
  return merge_frames(folder.empty() ? fs::path(".") : folder, parts);
}

}  // namespace skinbake
