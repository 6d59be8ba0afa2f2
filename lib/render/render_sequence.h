// `skinbake render`: one image per frame of the GPU-skinned animation, named by absolute frame
// number, plus manifest.json (written last, atomically; manifest.shard-K-of-N.json for a shard).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/diagnostics.h"
#include "gl/gl_context.h"
#include "image/image_io.h"
#include "jobs/shard.h"
#include "render/camera_rig.h"
#include "render/frame_files.h"
#include "render/renderer.h"
#include "scene/scene.h"

namespace skinbake {

struct RenderSequenceOptions {
  std::filesystem::path output_dir;
  std::string clip, frames;
  double fps = 30.0;
  RenderSettings settings;
  ImageFormat format = ImageFormat::kPng;
  std::string pattern = "frame_%04d";  // printf-style %d / %0Nd for the frame number
  std::string camera = "auto";         // a view or orbit:... (camera.h), or a node to look through
  // Several cameras instead (render/camera_rig.h): every frame is skinned once and drawn from
  // each into output_dir/<name>/, which then holds what a run with that camera alone writes.
  std::vector<CameraSpec> cameras;
  std::string camera_jitter;  // camera.h parse_jitter(); empty: none
  double fov = 40.0;          // vertical, degrees
  bool depth = false;         // EXR: add a Z channel
  // Render passes are settings.passes (render/passes.h): files beside each frame
  // (pass_file_name), joint_palette.json and mesh_palette.json beside them.
  int png_compression = kDefaultPngCompression;  // 0-9 (image/png_encoder.h)
  int encode_threads = 0;  // writer threads; 0: one per core, at most 4 (README "Performance")
  bool resume = false;     // skip frames whose files exist (complete: they are renamed into place)
  // This process's share of the frames (jobs/shard.h). The camera still frames the whole
  // selection; the manifest is manifest.shard-K-of-N.json, which `skinbake merge` combines.
  Shard shard;
  // A video of the frames (image/video_writer.h), encoded as they are drawn; with video_only
  // no frame files are written. `crf`: -1 for the codec's default.
  std::filesystem::path video;
  bool video_only = false;
  // false: every frame is drawn and read back as usual, then dropped: no frame, second-pass or
  // pass file is encoded or written, so the manifest lists none (annotations, COCO and a video
  // still are). render_bench's reference for how fast the sequence draws without encoding.
  bool write_frames = true;
  int crf = -1;
  // A contact sheet (render/contact_sheet.h) of up to `sheet_frames` evenly spaced frames.
  std::filesystem::path contact_sheet;
  int sheet_frames = 16;
  // Training-data labels (render/annotations.h): annotations/<pattern>.json per frame, and/or
  // one COCO keypoints file. `keypoint_joints`: "a,b,c" or empty for every skin joint;
  // `occlusion_epsilon` in metres, < 0: 5 % of the selection's bounds diagonal.
  bool annotations = false;
  std::filesystem::path coco;
  std::string keypoint_joints;
  double occlusion_epsilon = -1.0;
  GlOptions gl;
  bool rest_pose = false;  // one frame (0) of the rest pose instead of the clip's frames
  std::function<void(Image&)> overlay;  // applied to every image before it is written
  // A second pass (render --weights-pass): when set, every frame is also drawn with these
  // per-vertex colours (RenderSettings::vertex_colors) and written with `second_pattern`.
  std::vector<std::vector<glm::vec4>> second_pass_colors;
  std::vector<bool> second_pass_map_weight;  // RenderSettings::map_weight of the second pass
  std::string second_pattern = "weights_%04d";
  std::function<void(Image&)> second_overlay;
  nlohmann::json command_options;  // recorded verbatim in the manifest
};

struct RenderSequenceReport {
  int rendered = 0, skipped = 0;  // frames (each drawn from every camera)
  GlContextInfo gl;
  Camera camera;            // the (first) camera at the first frame
  nlohmann::json manifest;  // the (first camera's) manifest
  int skinning_passes = 0;  // GPU skinning passes of the draw
};

// The manifest's file name: manifest.json, or manifest.shard-K-of-N.json for a shard.
std::string manifest_file_name(const Shard& shard);

// The file name of `frame` for `pattern` (printf-style %d, %0Nd; other text kept) plus extension.
std::string frame_file_name(const std::string& pattern, int frame, ImageFormat format);

// Renders the sequence; `progress(done, total)` after each frame. Throws InputError,
// GlContextError or OutputError.
RenderSequenceReport render_sequence(const Scene& scene, const RenderSequenceOptions& options,
                                     Diagnostics& diagnostics,
                                     const std::function<void(int, int)>& progress = {});

}  // namespace skinbake
