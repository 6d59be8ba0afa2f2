// `skinbake bake`: step the animation, skin every frame (GPU, fast CPU or CPU reference; see
// skin/skinner_choice.h), and stream the vertices into a cache writer, with a JSON manifest beside
// the cache. Memory stays flat with the frame count: a few frames are held at a time.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "anim/frame_range.h"
#include "cache/cache_writer.h"
#include "gl/gl_context.h"
#include "jobs/shard.h"
#include "scene/scene.h"
#include "skin/skinner_choice.h"
#include "skin/skinning_method.h"

namespace skinbake {

enum class CacheSpace { kWorld, kRest };

CacheSpace parse_space(const std::string& name);  // "world" | "rest"; throws InputError

struct BakeOptions {
  std::filesystem::path output;
  CacheFormat format = CacheFormat::kPc2;
  std::string clip, frames;  // as for --clip / --frames
  double fps = 30.0;
  CacheSpace space = CacheSpace::kWorld;
  bool normals = false;
  bool include_rigid = false;
  SkinnerKind skinner = SkinnerKind::kAuto;
  SkinningMethod skinning = SkinningMethod::kLinear;
  GlOptions gl;
  // This process's share of the frames (jobs/shard.h): a single-file cache is written as
  // "<stem>.shard-K-of-N<ext>" holding its own frames from its own start frame, OBJ frames go
  // beside the others; `skinbake merge` combines the parts. USD text cannot be sharded.
  Shard shard;
};

// The cache file a bake writes (`options.output`, or its shard name) and its manifest
// ("<cache>.json"; for an OBJ sequence "<output>.json", tagged for a shard).
std::filesystem::path bake_output_path(const BakeOptions& options);
std::filesystem::path bake_manifest_path(const BakeOptions& options);

struct BakeReport {
  int frames = 0;
  size_t vertices = 0;
  SkinnerKind skinner = SkinnerKind::kGpu;  // the one that ran (never kAuto)
  std::string skinner_reason;               // why it did, for --verbose and the manifest
  // The fast CPU skinner's kernel build (cpu_kernel_name()), when it ran: --verbose only, so
  // that shards baked on different CPUs still merge.
  std::string cpu_kernel;
  std::optional<GlContextInfo> gl;  // set for the GPU skinner
  double skinning_seconds = 0, readback_seconds = 0, writing_seconds = 0;
  nlohmann::json manifest;   // what was written to "<output>.json"
  FrameSelection selection;  // the clip and the whole selection (before the shard)
  CacheLayout layout;        // this process's frames and the meshes, in cache order
};

// Receives each frame's vertices in cache order and `BakeOptions::space` (normals empty unless
// asked for), in frame order, on the calling thread; it may take the vectors' contents.
using FrameSink = std::function<void(int frame, double time, std::vector<glm::vec3>& positions,
                                     std::vector<glm::vec3>& normals)>;

// bake() without the writing, for the outputs that are not caches (vat): steps and skins this
// shard's frames with the skinner `options` choose and hands each to `sink`. `ready(layout)`
// runs once the skinner is set up (after the GL context, before the first frame), so that
// outputs opened there do not exist when there is no GL. Throws as bake() does.
BakeReport skin_frames(const Scene& scene, const BakeOptions& options,
                       const std::function<void(const CacheLayout&)>& ready, const FrameSink& sink,
                       const std::function<void(int, int)>& progress = {});

// Bakes `scene` as `options` say; `progress(done, total)` is called after each frame. Throws
// InputError (bad options for this asset), GlContextError (no GL) or OutputError.
BakeReport bake(const Scene& scene, const BakeOptions& options,
                const std::function<void(int, int)>& progress = {});

}  // namespace skinbake
