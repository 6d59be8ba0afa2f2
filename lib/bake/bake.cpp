#include "bake/bake.h"

#include <chrono>

#include <fmt/format.h>

#include "anim/frame_range.h"
#include "anim/pose.h"
#include "cache/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "core/stop_signal.h"
#include "core/thread_pool.h"
#include "core/version.h"
#include "skin/cpu_skinner.h"
#include "skin/fast_skinner.h"
#include "skin/gpu_skinner.h"

namespace skinbake {

CacheSpace parse_space(const std::string& name) {
  if (name == "world") return CacheSpace::kWorld;
  if (name == "rest") return CacheSpace::kRest;
  throw InputError(fmt::format("--space must be world or rest, not '{}'", name));
}

std::filesystem::path bake_output_path(const BakeOptions& options) {
  // OBJ frames are named by absolute frame number, so shards share one sequence.
  if (!options.shard.sharded() || options.format == CacheFormat::kObj) return options.output;
  return shard_path(options.output, options.shard);
}

std::filesystem::path bake_manifest_path(const BakeOptions& options) {
  std::filesystem::path path =
      options.shard.sharded() ? shard_path(options.output, options.shard) : options.output;
  path += ".json";
  return path;
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Skinned meshes in scene order, then (with include_rigid) the rigid ones.
std::vector<int> select_meshes(const Scene& scene, bool include_rigid) {
  std::vector<int> meshes;
  for (size_t m = 0; m < scene.meshes.size(); ++m)
    if (scene.meshes[m].skinned()) meshes.push_back(static_cast<int>(m));
  if (include_rigid)
    for (size_t m = 0; m < scene.meshes.size(); ++m)
      if (!scene.meshes[m].skinned()) meshes.push_back(static_cast<int>(m));
  if (meshes.empty())
    throw InputError(fmt::format("{}: has no {}meshes to bake{}", scene.source,
                                 include_rigid ? "" : "skinned ",
                                 include_rigid ? "" : " (--include-rigid adds rigid ones)"));
  return meshes;
}

// Maps world-space results into each mesh's object space (its node's rest world matrix).
struct SpaceTransform {
  std::vector<std::pair<size_t, size_t>> ranges;  // first vertex, count
  std::vector<glm::dmat4> inverse;
  std::vector<glm::dmat3> normal;
  void apply(std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) const {
    for (size_t m = 0; m < ranges.size(); ++m)
      for (size_t v = ranges[m].first; v < ranges[m].first + ranges[m].second; ++v) {
        positions[v] = glm::vec3(inverse[m] * glm::dvec4(positions[v], 1.0));
        if (!normals.empty()) {
          const glm::dvec3 n = normal[m] * glm::dvec3(normals[v]);
          const double length = glm::length(n);
          normals[v] = length > 0 ? glm::vec3(n / length) : glm::vec3(0.0f);
        }
      }
  }
};

// Resolves --skinner (skinner_choice.h) into the skinner that runs, opening the GL context when it
// is the GPU; records which and why in `report`.
std::unique_ptr<GlContext> choose_skinner(const BakeOptions& options, BakeReport& report) {
  const bool dq = options.skinning == SkinningMethod::kDualQuaternion;
  // The fast skinner blends linearly only; dual quaternions on the CPU are the reference's.
  auto cpu = [&](const std::string& why) {
    report.skinner = dq ? SkinnerKind::kReference : SkinnerKind::kCpu;
    report.skinner_reason =
        dq ? why + "; --skinning dq runs on the reference (the fast CPU skinner is linear only)"
           : why;
    return nullptr;
  };
  std::unique_ptr<GlContext> context;
  switch (options.skinner) {
    case SkinnerKind::kReference:
      report.skinner = SkinnerKind::kReference;
      report.skinner_reason = "--skinner reference";
      return nullptr;
    case SkinnerKind::kCpu:
      return cpu("--skinner cpu");
    case SkinnerKind::kGpu:
      context = create_gl_context(options.gl);
      report.skinner = SkinnerKind::kGpu;
      report.skinner_reason = "--skinner gpu";
      break;
    case SkinnerKind::kAuto:
      if (options.gl.backend == GlBackend::kAuto && !gpu_device_node_present())
        return cpu("auto: no GPU device node (/dev/dri/renderD*, /dev/nvidia*)");
      try {
        context = create_gl_context(options.gl);
      } catch (const GlContextError&) {
        return cpu("auto: no GL context could be made");
      }
      if (is_software_renderer(context->info().renderer))
        return cpu(fmt::format("auto: GL renderer '{}' is a software rasterizer",
                               context->info().renderer));
      report.skinner = SkinnerKind::kGpu;
      report.skinner_reason =
          fmt::format("auto: GL renderer '{}' is a hardware driver", context->info().renderer);
      break;
  }
  report.gl = context->info();
  return context;
}

}  // namespace

BakeReport skin_frames(const Scene& scene, const BakeOptions& options,
                       const std::function<void(const CacheLayout&)>& ready, const FrameSink& sink,
                       const std::function<void(int, int)>& progress) {
  const FrameSelection selection = select_frames(scene, options.clip, options.fps, options.frames);
  const std::vector<int> meshes = select_meshes(scene, options.include_rigid);
  const FrameRange range = shard_range(selection.range, options.shard);  // this process's frames

  BakeReport report;
  report.selection = selection;
  CacheLayout& layout = report.layout;
  layout.first_frame = range.first;
  layout.frame_count = range.count();
  layout.fps = range.fps;
  layout.normals = options.normals;
  SpaceTransform space;
  const std::vector<glm::dmat4> rest_globals = global_matrices(scene, rest_pose(scene));
  for (int m : meshes) {
    const Mesh& mesh = scene.meshes[m];
    CacheLayout::MeshPart part{mesh.name,    layout.vertices, mesh.positions.size(),
                               mesh.indices, mesh.uv0,        m};
    const glm::dmat4 world = mesh.node >= 0 ? rest_globals[mesh.node] : glm::dmat4(1.0);
    space.ranges.emplace_back(layout.vertices, mesh.positions.size());
    space.inverse.push_back(glm::inverse(world));
    space.normal.push_back(glm::transpose(glm::dmat3(world)));  // inverse-transpose of the inverse
    layout.vertices += mesh.positions.size();
    layout.meshes.push_back(std::move(part));
  }

  report.frames = range.count();
  report.vertices = layout.vertices;
  auto pose_at = [&](int frame) {
    return selection.clip ? sample_clip(scene, scene.clips[*selection.clip], range.time(frame))
                          : rest_pose(scene);
  };

  // The GL context comes before any output exists, so exit code 3 leaves nothing behind.
  const std::unique_ptr<GlContext> context = choose_skinner(options, report);
  std::unique_ptr<GpuSkinner> gpu;
  if (context) gpu = std::make_unique<GpuSkinner>(scene, meshes, options.skinning);
  if (ready) ready(layout);

  std::vector<glm::vec3> positions, normals;
  auto write = [&](int frame) {
    if (options.space == CacheSpace::kRest) space.apply(positions, normals);
    if (!options.normals) normals.clear();
    const auto start = Clock::now();
    sink(frame, range.time(frame), positions, normals);
    report.writing_seconds += seconds_since(start);
    if (progress) progress(frame - range.first + 1, range.count());
    if (const int signal = stop_requested()) throw Interrupted(signal);  // nothing is kept
  };

  if (gpu) {
    // Keep the GPU one frame ahead: frame k + 1 is skinned while frame k is read and written.
    int submitted = range.first;
    for (int frame = range.first; frame <= range.last; ++frame) {
      auto start = Clock::now();
      while (submitted <= range.last && gpu->in_flight() < GpuSkinner::kFramesInFlight)
        gpu->submit(pose_at(submitted++));
      report.skinning_seconds += seconds_since(start);
      start = Clock::now();
      gpu->retrieve(positions, normals);
      report.readback_seconds += seconds_since(start);
      write(frame);
    }
  } else if (report.skinner == SkinnerKind::kCpu) {
    // Batches of frames, double-buffered: the pool skins batch b + 1 while this thread writes b.
    // Declared so that `fast` is destroyed first: it waits for a running batch, which writes
    // into `frames` (an error in write() leaves one running).
    ThreadPool pool;
    std::vector<Pose> poses[2];
    std::vector<FrameVertices> frames[2];
    FastSkinner fast(scene, meshes, options.normals, pool);
    report.cpu_kernel = cpu_kernel_name(fast.kernel());
    const int batch = 4 * pool.threads();
    int next = range.first;
    auto submit = [&](int slot) {
      const auto start = Clock::now();
      poses[slot].clear();
      while (next <= range.last && static_cast<int>(poses[slot].size()) < batch)
        poses[slot].push_back(pose_at(next++));
      fast.start(poses[slot], frames[slot]);
      report.skinning_seconds += seconds_since(start);
    };
    submit(0);
    for (int frame = range.first, slot = 0; frame <= range.last; slot = 1 - slot) {
      const auto start = Clock::now();
      fast.wait();
      report.skinning_seconds += seconds_since(start);
      const size_t ready = frames[slot].size();
      if (next <= range.last) submit(1 - slot);
      for (size_t i = 0; i < ready; ++i) {
        positions.swap(frames[slot][i].positions);
        normals.swap(frames[slot][i].normals);
        write(frame++);
      }
    }
  } else {
    for (int frame = range.first; frame <= range.last; ++frame) {
      const auto start = Clock::now();
      const std::vector<SkinnedVertices> posed =
          cpu_pose_meshes(scene, pose_at(frame), options.skinning);
      positions.clear();
      normals.clear();
      for (int m : meshes) {
        const SkinnedVertices& s = posed[m];
        positions.insert(positions.end(), s.positions.begin(), s.positions.end());
        if (s.normals.empty())
          normals.insert(normals.end(), s.positions.size(), glm::vec3(0.0f));
        else
          normals.insert(normals.end(), s.normals.begin(), s.normals.end());
      }
      report.skinning_seconds += seconds_since(start);
      write(frame);
    }
  }

  return report;
}

BakeReport bake(const Scene& scene, const BakeOptions& options,
                const std::function<void(int, int)>& progress) {
  std::error_code ec;
  if (std::filesystem::is_directory(options.output, ec))
    throw OutputError(fmt::format("{}: is a folder, not a cache file", options.output.string()));
  if (options.shard.sharded() && options.format == CacheFormat::kUsda)
    throw InputError(
        "--shard: a USD text cache cannot be sharded; bake the shards as PC2, MDD, NPY or OBJ");
  // The folder is made as render makes its own, so that a batch's outputs can be "out/{asset}/...".
  if (!options.output.parent_path().empty())
    std::filesystem::create_directories(options.output.parent_path(), ec);
  remove_stale_temporaries(options.output.parent_path());  // left by a killed bake
  std::unique_ptr<CacheWriter> writer;
  BakeReport report = skin_frames(
      scene, options,
      [&](const CacheLayout& layout) {
        writer = open_cache_writer(options.format, bake_output_path(options), layout);
      },
      [&](int frame, double time, std::vector<glm::vec3>& positions,
          std::vector<glm::vec3>& normals) {
        writer->write_frame(frame, time, positions, normals);
      },
      progress);
  const FrameSelection& selection = report.selection;
  const CacheLayout& layout = report.layout;
  const FrameRange range{layout.first_frame, layout.first_frame + layout.frame_count - 1,
                         layout.fps};

  // Manifest first, cache last: a cache in place always has its manifest.
  nlohmann::json& manifest = report.manifest;
  manifest["skinbake_version"] = kVersion;
  manifest["asset"] = scene.source;
  manifest["asset_sha256"] = sha256_of_file(scene.source);  // what `merge` checks shards against
  manifest["format"] = cache_format_name(options.format);
  manifest["clip"] =
      selection.clip ? nlohmann::json(scene.clips[*selection.clip].name) : nlohmann::json(nullptr);
  manifest["fps"] = range.fps;
  manifest["first_frame"] = range.first;
  manifest["last_frame"] = range.last;
  manifest["frames"] = range.count();
  manifest["vertices"] = layout.vertices;
  manifest["space"] = options.space == CacheSpace::kWorld ? "world" : "rest";
  manifest["normals"] = options.normals;
  manifest["skinner"] = skinner_name(report.skinner);
  manifest["skinner_reason"] = report.skinner_reason;
  manifest["skinning"] = skinning_method_name(options.skinning);
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& part : layout.meshes)
    parts.push_back(
        {{"name", part.name}, {"first_vertex", part.first_vertex}, {"vertices", part.vertices}});
  manifest["meshes"] = parts;
  if (options.shard.sharded())
    manifest["shard"] = {{"index", options.shard.index},
                         {"count", options.shard.count},
                         {"first_frame", selection.range.first},
                         {"last_frame", selection.range.last}};
  if (report.gl)
    manifest["gl"] = {{"backend", report.gl->backend},
                      {"device", report.gl->device},
                      {"renderer", report.gl->renderer},
                      {"version", report.gl->version}};
  const std::filesystem::path manifest_path = bake_manifest_path(options);
  AtomicFile file(manifest_path);
  file.write(manifest.dump(2) + "\n");
  file.commit();
  try {
    writer->finish();
  } catch (...) {
    std::filesystem::remove(manifest_path, ec);  // no manifest without its cache
    throw;
  }
  return report;
}

}  // namespace skinbake
