#include "render/render_sequence.h"

#include <fstream>
#include <map>
#include <regex>
#include <thread>
#include <tuple>

#include <fmt/format.h>

#include "anim/frame_range.h"
#include "anim/pose.h"
#include "cache/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "core/stop_signal.h"
#include "core/thread_pool.h"
#include "core/version.h"
#include "image/image_writer_pool.h"
#include "image/video_writer.h"
#include "render/annotations.h"
#include "render/contact_sheet.h"
#include "skin/fast_skinner.h"

namespace skinbake {

std::string frame_file_name(const std::string& pattern, int frame, ImageFormat format) {
  static const std::regex spec("%(0?)([0-9]*)d");
  std::smatch m;
  std::string name = pattern;
  if (std::regex_search(pattern, m, spec)) {
    const int width = m[2].str().empty() ? 0 : std::stoi(m[2].str());
    const std::string number = m[1].str().empty() ? fmt::format("{:{}d}", frame, width)
                                                  : fmt::format("{:0{}d}", frame, width);
    name = m.prefix().str() + number + m.suffix().str();
  } else {
    name += fmt::format("_{:04d}", frame);  // no placeholder: append the frame number
  }
  return name + image_extension(format);
}

std::string manifest_file_name(const Shard& shard) {
  return shard.sharded() ? "manifest." + shard_tag(shard) + ".json" : "manifest.json";
}

namespace {

// The frame files an earlier manifest in the folder recorded, with their sizes and hashes.
std::map<std::string, WrittenFile> recorded_files(const std::filesystem::path& manifest_path) {
  std::map<std::string, WrittenFile> files;
  std::ifstream in(manifest_path);
  if (!in) return files;
  const nlohmann::json manifest = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!manifest.is_object() || !manifest.contains("frames") || !manifest["frames"].is_array())
    return files;
  for (const nlohmann::json& frame : manifest["frames"])
    for (const auto& [file, bytes, sha] :
         {std::tuple{"file", "bytes", "sha256"},
          std::tuple{"second_pass_file", "second_pass_bytes", "second_pass_sha256"}})
      if (frame.contains(file) && frame.contains(bytes) && frame.contains(sha) &&
          frame[file].is_string() && frame[bytes].is_number_unsigned() && frame[sha].is_string())
        files[frame[file].get<std::string>()] =
            WrittenFile{frame[bytes].get<size_t>(), frame[sha].get<std::string>()};
  return files;
}

// --resume skips a frame file only when it decodes completely at the expected size and, where an
// earlier manifest recorded it, has the recorded size and hash. Verified files go into `kept`.
bool verify_frame_file(const std::filesystem::path& path, const RenderSettings& settings,
                       const std::map<std::string, WrittenFile>& previous,
                       std::map<std::string, WrittenFile>& kept) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
  if (check_image_file(path, settings.width, settings.height)) return false;
  const WrittenFile actual{static_cast<size_t>(std::filesystem::file_size(path, ec)),
                           sha256_of_file(path)};
  auto it = previous.find(path.filename().string());
  if (it != previous.end() &&
      (it->second.bytes != actual.bytes || it->second.sha256 != actual.sha256))
    return false;
  kept[path.filename().string()] = actual;
  return true;
}

}  // namespace

RenderSequenceReport render_sequence(const Scene& scene, const RenderSequenceOptions& options,
                                     Diagnostics& diagnostics,
                                     const std::function<void(int, int)>& progress) {
  FrameSelection selection = select_frames(scene, options.clip, options.fps, options.frames);
  if (options.rest_pose)
    selection = FrameSelection{std::nullopt, frame_range(0.0, options.fps, "0")};
  const FrameRange& range = selection.range;  // what the camera frames
  const Chunk chunk = shard_chunk(range.count(), options.shard);
  if (chunk.count == 0)
    throw InputError(fmt::format("--shard {}/{}: the selection has only {} frames",
                                 options.shard.index, options.shard.count, range.count()));
  FrameRange todo_range = range;  // what this process renders
  todo_range.first = range.first + chunk.first;
  todo_range.last = todo_range.first + chunk.count - 1;
  const RenderSettings& settings = options.settings;
  if (settings.width < 1 || settings.height < 1 || settings.width > kMaxImageSize ||
      settings.height > kMaxImageSize)
    throw InputError(fmt::format("--size {}x{} is outside 1x1 .. {}x{}", settings.width,
                                 settings.height, kMaxImageSize, kMaxImageSize));
  if (!options.video.empty()) {
    check_video_settings(video_container_of(options.video), settings.width, settings.height,
                         options.crf);
    if (options.resume)
      throw InputError("--video needs every frame drawn, in order: it does not go with --resume");
    if (options.shard.sharded())
      throw InputError("--video needs every frame in one process: it does not go with --shard");
  } else if (options.video_only) {
    throw InputError("--video-only needs --video FILE");
  }
  if (!options.coco.empty() && (options.resume || options.shard.sharded()))
    throw InputError(
        "--coco gathers every frame of one process: it does not go with --resume or --shard "
        "(--annotations writes a file per frame, which does)");
  if (!options.contact_sheet.empty()) {
    parse_image_format(options.contact_sheet.extension().string().substr(
        std::min<size_t>(1, options.contact_sheet.extension().string().size())));
    if (options.sheet_frames < 1 || options.sheet_frames > 400)
      throw InputError(fmt::format("--sheet-frames {} is outside 1 .. 400", options.sheet_frames));
    if (options.resume || options.shard.sharded())
      throw InputError(
          "--contact-sheet needs every frame drawn in one process: it does not go with "
          "--resume or --shard");
  }
  std::error_code ec;
  std::filesystem::create_directories(options.output_dir, ec);
  if (!std::filesystem::is_directory(options.output_dir))
    throw OutputError(
        fmt::format("{}: cannot be created as an output folder", options.output_dir.string()));
  remove_stale_temporaries(options.output_dir);  // left by a killed run
  auto pose_at = [&](int frame) {
    return selection.clip ? sample_clip(scene, scene.clips[*selection.clip], range.time(frame))
                          : rest_pose(scene);
  };

  RenderSequenceReport report;
  // The image codec links in while the context is made and the camera pass runs.
  const std::future<void> codec_loading = prefetch_image_codec();
  const std::unique_ptr<GlContext> context = create_gl_context(options.gl);
  report.gl = context->info();
  Renderer renderer(scene, settings, diagnostics);
  std::unique_ptr<Renderer> second;
  if (!options.second_pass_colors.empty()) {
    RenderSettings second_settings = settings;
    second_settings.vertex_colors = options.second_pass_colors;
    second_settings.map_weight = options.second_pass_map_weight;
    second = std::make_unique<Renderer>(scene, second_settings, diagnostics);
  }

  // One camera for the whole sequence: the union of the skinned bounds over every frame, from
  // the fast CPU skinner (positions only, batches of frames on every core) rather than a second
  // GPU skinning pass; dual-quaternion skinning, which it does not do, keeps the GPU pass.
  Bounds bounds;
  if (settings.skinning == SkinningMethod::kLinear) {
    ThreadPool pool;
    std::vector<Pose> poses;
    std::vector<FrameVertices> posed;
    FastSkinner fast(scene, all_meshes(scene), /*normals=*/false, pool);
    for (int frame = range.first; frame <= range.last; ++frame) {
      poses.push_back(pose_at(frame));
      if (frame < range.last && poses.size() < 32) continue;
      fast.start(poses, posed);
      fast.wait();
      for (const FrameVertices& f : posed)
        for (const glm::vec3& p : f.positions) bounds.add(glm::dvec3(p));
      poses.clear();
    }
  } else {
    for (int frame = range.first; frame <= range.last; ++frame) {
      const Bounds b = renderer.bounds(pose_at(frame));
      if (!b.empty()) bounds.add(b.lo), bounds.add(b.hi);
    }
  }
  const double aspect = static_cast<double>(settings.width) / settings.height;
  // A named view frames the bounds once; a node name follows that node (it may be animated),
  // looking down its local -Z with its local +Y up, as glTF and COLLADA cameras do.
  const std::optional<Orbit> orbit = parse_orbit(options.camera);
  const std::optional<Jitter> jitter = parse_jitter(options.camera_jitter);
  const bool named = is_named_view(options.camera) || orbit;
  int camera_node = -1;
  for (size_t n = 0; n < scene.nodes.size() && !named; ++n)
    if (scene.nodes[n].name == options.camera) camera_node = static_cast<int>(n);
  if (!named && camera_node < 0)
    throw InputError(
        fmt::format("{}: --camera '{}' is neither a view (auto, front, back, left, right, top, "
                    "three-quarter, orbit:DEG_PER_S[,ELEVATION]) nor a node of the asset",
                    scene.source, options.camera));
  // A camera of the asset on that node brings its field of view.
  double fov = options.fov;
  for (const SceneCamera& c : scene.cameras)
    if (c.node == camera_node && c.yfov_degrees > 0) fov = c.yfov_degrees;
  report.camera =
      frame_bounds(bounds, is_named_view(options.camera) ? options.camera : "auto", fov, aspect);
  const Camera framing = report.camera;  // the node camera starts from it (field of view)
  auto placed_at = [&](int frame) {
    if (orbit) return orbit_camera(bounds, *orbit, range.time(frame), fov, aspect);
    if (camera_node < 0) return framing;
    const glm::dmat4 world = global_matrices(scene, pose_at(frame))[camera_node];
    Camera camera = framing;
    camera.position = glm::dvec3(world[3]);
    camera.target = camera.position - glm::normalize(glm::dvec3(world[2]));
    camera.up = glm::normalize(glm::dvec3(world[1]));
    const double reach = glm::length(bounds.center() - camera.position) + bounds.radius() * 1.5;
    camera.near = std::max(reach * 1e-4, 1e-3);
    camera.far = reach;
    return camera;
  };
  auto camera_at = [&](int frame) {
    return jitter ? jitter_camera(placed_at(frame), *jitter, frame) : placed_at(frame);
  };
  report.camera = camera_at(range.first);  // what the manifest records
  const std::filesystem::path manifest_path =
      options.output_dir / manifest_file_name(options.shard);

  // Pipeline: frame k + 1 is drawn while frame k's pixels come back (pixel buffer objects), and
  // encoding runs on worker threads (bounded queue, so memory stays flat).
  nlohmann::json frames = nlohmann::json::array();
  std::vector<int> todo;
  const std::map<std::string, WrittenFile> previous =
      options.resume ? recorded_files(manifest_path) : std::map<std::string, WrittenFile>{};
  std::map<std::string, WrittenFile> kept;  // frames --resume verified and skips
  for (int frame = todo_range.first; frame <= todo_range.last; ++frame) {
    const std::string name = frame_file_name(options.pattern, frame, options.format);
    frames.push_back({{"frame", frame}, {"time", range.time(frame)}, {"file", name}});
    std::vector<std::string> files = {name};
    if (second) {
      files.push_back(frame_file_name(options.second_pattern, frame, options.format));
      frames.back()["second_pass_file"] = files.back();
    }
    bool complete = options.resume;
    for (const std::string& file : files)
      complete = complete && verify_frame_file(options.output_dir / file, settings, previous, kept);
    if (complete)
      ++report.skipped;
    else
      todo.push_back(frame);
  }
  const int threads =
      options.encode_threads > 0
          ? options.encode_threads
          : static_cast<int>(std::max(1u, std::min(4u, std::thread::hardware_concurrency())));
  ImageWriterPool writers(threads, 2 * threads, options.png_compression);
  // Annotations: the keypoints and the epsilon are fixed for the run; each frame's 3D box comes
  // from the fast CPU skinner (positions only), not a second GPU pass.
  const bool annotate = options.annotations || !options.coco.empty();
  std::vector<Keypoint> keypoints;
  std::unique_ptr<CocoWriter> coco;
  std::unique_ptr<ThreadPool> annotation_pool;
  std::unique_ptr<FastSkinner> box_skinner;
  const double epsilon = options.occlusion_epsilon >= 0 ? options.occlusion_epsilon
                                                        : 0.05 * glm::length(bounds.hi - bounds.lo);
  if (annotate) {
    keypoints = select_keypoints(scene, options.keypoint_joints);
    if (!options.coco.empty())
      coco = std::make_unique<CocoWriter>(keypoints,
                                          std::filesystem::path(scene.source).stem().string());
    annotation_pool = std::make_unique<ThreadPool>();
    box_skinner = std::make_unique<FastSkinner>(scene, all_meshes(scene), false, *annotation_pool);
    if (options.annotations)
      std::filesystem::create_directories(options.output_dir / "annotations");
  }
  std::unique_ptr<ContactSheet> sheet;
  if (!options.contact_sheet.empty())
    sheet = std::make_unique<ContactSheet>(todo, options.sheet_frames, settings.width,
                                           settings.height, range.fps);
  std::unique_ptr<VideoWriter> video;
  if (!options.video.empty())
    video = std::make_unique<VideoWriter>(options.video, settings.width, settings.height, range.fps,
                                          options.crf);
  size_t submitted = 0;
  for (size_t done = 0; done < todo.size(); ++done) {
    while (submitted < todo.size() && renderer.in_flight() < Renderer::kFramesInFlight) {
      const Pose pose = pose_at(todo[submitted]);
      const Camera camera = camera_at(todo[submitted]);
      renderer.submit(pose, camera);
      if (second) second->submit(pose, camera);  // the same pose and camera
      ++submitted;
    }
    const int frame = todo[done];
    Image image = renderer.retrieve();
    if (options.overlay) options.overlay(image);
    if (video) video->add(image);  // in frame order, on this thread: the encoder is sequential
    if (sheet && sheet->wants(frame)) sheet->add(frame, image);
    if (annotate) {
      const Pose pose = pose_at(frame);
      std::vector<FrameVertices> posed;
      box_skinner->start({pose}, posed);
      box_skinner->wait();
      Bounds box;
      for (const glm::vec3& p : posed[0].positions) box.add(glm::dvec3(p));
      const nlohmann::json labels = annotate_frame(
          frame, range.time(frame), scene, pose, keypoints,
          pinhole(camera_at(frame), settings.width, settings.height), image, epsilon, box);
      if (options.annotations) {
        std::filesystem::path name = frame_file_name(options.pattern, frame, options.format);
        AtomicFile file(options.output_dir / "annotations" / name.replace_extension(".json"));
        file.write(labels.dump(2) + "\n");
        file.commit();
      }
      if (coco) coco->add(labels, frame_file_name(options.pattern, frame, options.format));
    }
    if (!options.video_only)
      writers.write(options.output_dir / frame_file_name(options.pattern, frame, options.format),
                    options.format, std::move(image), options.depth);
    if (second) {
      Image pass = second->retrieve();
      if (options.second_overlay) options.second_overlay(pass);
      writers.write(
          options.output_dir / frame_file_name(options.second_pattern, frame, options.format),
          options.format, std::move(pass), options.depth);
    }
    ++report.rendered;
    if (progress) progress(report.skipped + report.rendered, todo_range.count());
    if (stop_requested()) break;  // the frames in flight are dropped; the written ones kept
  }
  writers.finish();
  if (coco && !stop_requested()) {
    AtomicFile file(options.coco);
    file.write(coco->json().dump() + "\n");
    file.commit();
  }
  std::optional<WrittenFile> sheet_file;
  if (sheet && !stop_requested()) {
    const std::string ext = options.contact_sheet.extension().string();
    sheet_file = write_image(options.contact_sheet, parse_image_format(ext.substr(1)),
                             sheet->finish(), false, options.png_compression);
  }
  std::optional<WrittenFile> video_file;
  if (video && !stop_requested()) video_file = video->finish();  // a stopped run keeps no video
  // Each frame's size and hash, so that --resume can tell a complete frame from a broken one.
  std::map<std::string, WrittenFile> on_disk = kept;
  for (const auto& [path, file] : writers.written()) on_disk[path.filename().string()] = file;
  const int signal = stop_requested();
  nlohmann::json listed = nlohmann::json::array();
  for (nlohmann::json& frame : frames) {
    bool done = true;
    for (const char* key : {"file", "second_pass_file"}) {
      if (!frame.contains(key)) continue;
      auto it = on_disk.find(frame[key].get<std::string>());
      if (it == on_disk.end()) {
        done = false;
        continue;
      }
      frame[std::string(key) == "file" ? "bytes" : "second_pass_bytes"] = it->second.bytes;
      frame[std::string(key) == "file" ? "sha256" : "second_pass_sha256"] = it->second.sha256;
    }
    if (done) listed.push_back(frame);
  }
  frames = listed;
  if (todo.empty() && progress) progress(todo_range.count(), todo_range.count());

  nlohmann::json& manifest = report.manifest;
  manifest["skinbake_version"] = kVersion;
  manifest["asset"] = {{"path", scene.source}, {"sha256", sha256_of_file(scene.source)}};
  manifest["clip"] =
      selection.clip ? nlohmann::json(scene.clips[*selection.clip].name) : nlohmann::json(nullptr);
  manifest["fps"] = range.fps;
  manifest["skinning"] = skinning_method_name(settings.skinning);
  manifest["frames"] = frames;
  manifest["image"] = {{"width", settings.width},
                       {"height", settings.height},
                       {"format", image_extension(options.format)},
                       {"msaa", renderer.samples()}};
  const Camera& camera = report.camera;
  manifest["camera_node"] =
      camera_node >= 0 ? nlohmann::json(options.camera) : nlohmann::json(nullptr);
  manifest["camera"] = {{"position", {camera.position.x, camera.position.y, camera.position.z}},
                        {"target", {camera.target.x, camera.target.y, camera.target.z}},
                        {"up", {camera.up.x, camera.up.y, camera.up.z}},
                        {"fov_y", camera.fov_y}};
  manifest["gl"] = {{"backend", report.gl.backend},
                    {"renderer", report.gl.renderer},
                    {"version", report.gl.version}};
  if (video_file)
    manifest["video"] = {{"file", options.video.string()},
                         {"format", video_container_of(options.video)},
                         {"frames", video->frames()},
                         {"bytes", video_file->bytes},
                         {"sha256", video_file->sha256}};
  if (annotate)
    manifest["annotations"] = {
        {"folder", options.annotations ? nlohmann::json("annotations") : nlohmann::json(nullptr)},
        {"coco",
         options.coco.empty() ? nlohmann::json(nullptr) : nlohmann::json(options.coco.string())},
        {"keypoints", keypoints.size()},
        {"occlusion_epsilon", epsilon}};
  if (sheet_file)
    manifest["contact_sheet"] = {{"file", options.contact_sheet.string()},
                                 {"frames", sheet->frames()},
                                 {"columns", sheet->columns()},
                                 {"rows", sheet->rows()},
                                 {"bytes", sheet_file->bytes},
                                 {"sha256", sheet_file->sha256}};
  manifest["options"] = options.command_options;
  manifest["complete"] = signal == 0;
  if (options.shard.sharded())
    manifest["shard"] = {{"index", options.shard.index},
                         {"count", options.shard.count},
                         {"first_frame", range.first},
                         {"last_frame", range.last}};
  AtomicFile file(manifest_path);
  file.write(manifest.dump(2) + "\n");
  file.commit();
  if (signal) throw Interrupted(signal);
  return report;
}

}  // namespace skinbake
