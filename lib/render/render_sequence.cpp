#include "render/render_sequence.h"

#include <algorithm>
#include <deque>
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
#include "render/screen_rect.h"
#include "skin/cpu_skinner.h"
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
    for_each_frame_file(frame, [&](const nlohmann::json& entry, const char* file, const char* bytes,
                                   const char* sha) {
      if (entry.contains(file) && entry.contains(bytes) && entry.contains(sha) &&
          entry[file].is_string() && entry[bytes].is_number_unsigned() && entry[sha].is_string())
        files[entry[file].get<std::string>()] =
            WrittenFile{entry[bytes].get<size_t>(), entry[sha].get<std::string>()};
    });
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

namespace {

// One camera of the run and what it writes: its folder, its frames' entries and the files
// --resume kept there.
struct View {
  std::string name;  // empty for a run with one --camera
  std::filesystem::path dir;
  std::function<Camera(int)> camera_at;
  int camera_node = -1;
  std::string camera_spec;  // what placed it (--camera, or the rig entry's view)
  std::map<int, nlohmann::json> frames;
  std::map<std::string, WrittenFile> kept;
};

// The files of `frame` a view writes, by manifest key path: the image, the second pass, passes.
nlohmann::json frame_entry(const RenderSequenceOptions& options, const FrameRange& range, int frame,
                           bool second) {
  const std::string name = frame_file_name(options.pattern, frame, options.format);
  nlohmann::json entry = {{"frame", frame}, {"time", range.time(frame)}, {"file", name}};
  if (second)
    entry["second_pass_file"] = frame_file_name(options.second_pattern, frame, options.format);
  for (const std::string& pass : pass_names(options.settings.passes))
    entry["passes"][pass] = {{"file", pass_file_name(name, pass)}};
  return entry;
}

// Run-length coding for the float passes: mostly background zeros, so 10-15 % larger files than
// zip at a fifth of its CPU time, which llvmpipe shares (bench/PERFORMANCE.md "Render passes").
const char* const kPassCompression = "rle";

// Queues the writes of one frame's passes into `dir`.
void write_passes(ImageWriterPool& writers, const std::filesystem::path& dir,
                  const nlohmann::json& entry, PassPlanes planes, int png_compression) {
  auto shared = std::make_shared<PassPlanes>(std::move(planes));
  const int w = shared->width, h = shared->height;
  auto path_of = [&](const char* pass) {
    return dir / entry["passes"][pass]["file"].get<std::string>();
  };
  if (!shared->depth.empty())
    writers.write(path_of("depth"), [path = path_of("depth"), shared, w, h] {
      return write_data_texture(path, DataTextureFormat::kExrFloat, w, h, 1, shared->depth, {"Z"},
                                kPassCompression);
    });
  if (!shared->normal.empty())
    writers.write(path_of("normal"), [path = path_of("normal"), shared, w, h] {
      return write_data_texture(path, DataTextureFormat::kExrFloat, w, h, 3, shared->normal,
                                {"R", "G", "B"}, kPassCompression);
    });
  if (!shared->joint.empty())
    writers.write(path_of("joint"), [path = path_of("joint"), shared, w, h, png_compression] {
      return write_id_image(path, w, h, shared->joint, png_compression);
    });
  if (!shared->mesh.empty())
    writers.write(path_of("mesh"), [path = path_of("mesh"), shared, w, h, png_compression] {
      return write_id_image(path, w, h, shared->mesh, png_compression);
    });
  if (!shared->uv.empty())
    writers.write(path_of("uv"), [path = path_of("uv"), shared, w, h] {
      return write_data_texture(path, DataTextureFormat::kExrFloat, w, h, 2, shared->uv, {"R", "G"},
                                kPassCompression);
    });
}

void write_json(const std::filesystem::path& path, const nlohmann::json& json) {
  AtomicFile file(path);
  file.write(json.dump(2) + "\n");
  file.commit();
}

}  // namespace

RenderSequenceReport render_sequence(const Scene& scene, const RenderSequenceOptions& options,
                                     Diagnostics& diagnostics,
                                     const std::function<void(int, int)>& progress) {
  FrameSelection selection = select_frames(scene, options.clip, options.fps, options.frames);
  if (options.rest_pose)
    selection = FrameSelection{std::nullopt, frame_range(0.0, options.fps, "0")};
  const FrameRange& range = selection.range;                        // what the camera frames
  const FrameRange todo_range = shard_range(range, options.shard);  // what this process renders
  const RenderSettings& settings = options.settings;
  if (settings.width < 1 || settings.height < 1 || settings.width > kMaxImageSize ||
      settings.height > kMaxImageSize)
    throw InputError(fmt::format("--size {}x{} is outside 1x1 .. {}x{}", settings.width,
                                 settings.height, kMaxImageSize, kMaxImageSize));
  const bool rig = !options.cameras.empty();
  if (rig && (!options.video.empty() || !options.contact_sheet.empty()) &&
      options.cameras.size() > 1)
    throw InputError(
        "--video and --contact-sheet show one camera: they do not go with several --cameras");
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
  std::optional<ImageFormat> sheet_format;
  if (!options.contact_sheet.empty()) {
    const std::string ext = options.contact_sheet.extension().string();
    sheet_format = parse_image_format(ext.substr(std::min<size_t>(1, ext.size())));
    if (options.sheet_frames < 1 || options.sheet_frames > 400)
      throw InputError(fmt::format("--sheet-frames {} is outside 1 .. 400", options.sheet_frames));
    if (options.resume || options.shard.sharded())
      throw InputError(
          "--contact-sheet needs every frame drawn in one process: it does not go with "
          "--resume or --shard");
  }
  auto pose_at = [&](int frame) {
    return selection.clip ? sample_clip(scene, scene.clips[*selection.clip], range.time(frame))
                          : rest_pose(scene);
  };

  RenderSequenceReport report;
  // The image codec links in on another thread once the context is made: begun before, it held
  // the loader's lock, and the context's own dlopen() of Mesa and LLVM waited for the whole of
  // OpenImageIO's (strace). The lock is held throughout, and pthread_create() takes it too, so
  // the fast CPU skinner's threads (camera bounds, annotation boxes) start before: made after,
  // they kept a CesiumMan render's main thread waiting 0.3-0.4 s. The renderer's set-up (its
  // textures wait for the codec, at the first frame) and the camera pass then overlap the load;
  // the first frame's shader compilation cannot, since llvmpipe's JIT looks symbols up under
  // the same lock (a frame drawn early to compile them waited for the whole load: gdb).
  const std::unique_ptr<GlContext> context = create_gl_context(options.gl);
  ThreadPool skinning_pool;
  const std::future<void> codec_loading = prefetch_image_codec();
  report.gl = context->info();
  RenderSettings draw_settings = settings;
  draw_settings.views = rig ? static_cast<int>(options.cameras.size()) : 1;
  // Per-frame labels (--annotations, --coco) read the eye distance: visibility, silhouette box.
  const bool annotate = options.annotations || !options.coco.empty();
  // The eye distance is read back only for what reads it: EXR's Z channel and the labels.
  draw_settings.distance = (options.depth && options.format == ImageFormat::kExr) || annotate;
  Renderer renderer(scene, draw_settings, diagnostics);
  std::unique_ptr<Renderer> second;
  if (!options.second_pass_colors.empty()) {
    RenderSettings second_settings = draw_settings;
    second_settings.vertex_colors = options.second_pass_colors;
    second_settings.map_weight = options.second_pass_map_weight;
    second_settings.passes = PassSet{};
    second = std::make_unique<Renderer>(scene, second_settings, diagnostics);
  }

  // One framing for the whole sequence: the union of the skinned bounds over every frame, from
  // the fast CPU skinner (positions only, batches of frames on every core) rather than a second
  // GPU skinning pass; dual-quaternion skinning, which it does not do, keeps the GPU pass.
  Bounds bounds;
  if (settings.skinning == SkinningMethod::kLinear) {
    std::vector<Pose> poses;
    std::vector<FrameVertices> posed;
    FastSkinner fast(scene, all_meshes(scene), /*normals=*/false, skinning_pool);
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
  const std::optional<Jitter> jitter = parse_jitter(options.camera_jitter);

  // The views. A named view frames the bounds once; a node name follows that node (it may be
  // animated), looking down its local -Z with its local +Y up, as glTF and COLLADA cameras do.
  std::vector<CameraSpec> specs = options.cameras;
  if (!rig) specs.push_back(CameraSpec{"", options.camera});
  std::vector<View> views;
  for (const CameraSpec& spec : specs) {
    View& view = views.emplace_back();
    view.name = spec.name;
    view.dir = rig ? options.output_dir / spec.name : options.output_dir;
    double fov = spec.fov > 0 ? spec.fov : options.fov;
    std::function<Camera(int)> placed_at;
    if (spec.view.empty()) {
      view.camera_spec = "look-at";
      const Camera fixed = look_at_camera(bounds, spec.position, spec.target, spec.up, fov);
      placed_at = [fixed](int) { return fixed; };
    } else {
      view.camera_spec = spec.view;
      const std::optional<Orbit> orbit = parse_orbit(spec.view);
      const bool named = is_named_view(spec.view) || orbit;
      for (size_t n = 0; n < scene.nodes.size() && !named; ++n)
        if (scene.nodes[n].name == spec.view) view.camera_node = static_cast<int>(n);
      if (!named && view.camera_node < 0)
        throw InputError(fmt::format(
            "{}: {} '{}' is neither a view (auto, front, back, left, right, top, "
            "three-quarter, orbit:DEG_PER_S[,ELEVATION]) nor a node of the asset",
            scene.source, rig ? fmt::format("--cameras: camera '{}': view", spec.name) : "--camera",
            spec.view));
      // A camera of the asset on that node brings its field of view.
      for (const SceneCamera& c : scene.cameras)
        if (c.node == view.camera_node && c.yfov_degrees > 0) fov = c.yfov_degrees;
      const Camera framing =
          frame_bounds(bounds, is_named_view(spec.view) ? spec.view : "auto", fov, aspect);
      const int node = view.camera_node;
      placed_at = [&, orbit, framing, node, fov](int frame) {
        if (orbit) return orbit_camera(bounds, *orbit, range.time(frame), fov, aspect);
        if (node < 0) return framing;
        const glm::dmat4 world = global_matrices(scene, pose_at(frame))[node];
        const glm::dvec3 position(world[3]);
        return look_at_camera(bounds, position, position - glm::normalize(glm::dvec3(world[2])),
                              glm::dvec3(world[1]), framing.fov_y);
      };
    }
    view.camera_at = [placed_at, jitter](int frame) {
      return jitter ? jitter_camera(placed_at(frame), *jitter, frame) : placed_at(frame);
    };
    std::error_code ec;
    std::filesystem::create_directories(view.dir, ec);
    if (!std::filesystem::is_directory(view.dir))
      throw OutputError(
          fmt::format("{}: cannot be created as an output folder", view.dir.string()));
    remove_stale_temporaries(view.dir);  // left by a killed run
  }
  report.camera = views.front().camera_at(range.first);  // what the manifest records

  // Which frames are still to draw: with --resume, a frame is skipped only when every file of
  // every view verifies.
  std::vector<int> todo;
  for (View& view : views) {
    const std::map<std::string, WrittenFile> previous =
        options.resume ? recorded_files(view.dir / manifest_file_name(options.shard))
                       : std::map<std::string, WrittenFile>{};
    for (int frame = todo_range.first; frame <= todo_range.last; ++frame)
      view.frames[frame] = frame_entry(options, range, frame, second != nullptr);
    if (!options.resume) continue;
    for (auto& [frame, entry] : view.frames)
      for_each_frame_file(entry, [&](const nlohmann::json& e, const char* file, const char*,
                                     const char*) {
        if (e.contains(file))
          verify_frame_file(view.dir / e[file].get<std::string>(), settings, previous, view.kept);
      });
  }
  for (int frame = todo_range.first; frame <= todo_range.last; ++frame) {
    bool complete = options.resume;
    for (const View& view : views)
      for_each_frame_file(view.frames.at(frame),
                          [&](const nlohmann::json& e, const char* file, const char*, const char*) {
                            if (e.contains(file))
                              complete = complete && view.kept.count(e[file].get<std::string>());
                          });
    if (complete)
      ++report.skipped;
    else
      todo.push_back(frame);
  }

  // Pipeline: frame k + 1 is drawn while frame k's pixels come back (pixel buffer objects), and
  // encoding runs on worker threads (bounded queue, so memory stays flat).
  const int threads =
      options.encode_threads > 0
          ? options.encode_threads
          : static_cast<int>(std::max(1u, std::min(4u, std::thread::hardware_concurrency())));
  ImageWriterPool writers(threads, 2 * threads * static_cast<int>(views.size()),
                          options.png_compression);
  const PassSet& passes = settings.passes;
  for (const View& view : views) {
    if (passes.joint) write_json(view.dir / "joint_palette.json", joint_palette(scene));
    if (passes.mesh) write_json(view.dir / "mesh_palette.json", mesh_palette(scene));
  }
  // Annotations: the keypoints and the epsilon are fixed for the run; each frame's 3D box comes
  // from the CPU-skinned vertices, once for all views, not a second GPU pass. The same vertices
  // give each view the rectangle outside which it is background, which the renderer neither
  // resolves nor reads back (submit()): so they must be those of the run's skinning method, the
  // fast CPU skinner's for linear blending and the reference's for dual quaternions, which the
  // fast one does not do (from linear blending, the rectangle cut away what dual quaternions
  // keep of a twisted joint).
  KeypointSet keypoints;
  std::unique_ptr<CocoWriter> coco;
  FastSkinner posed_skinner(scene, all_meshes(scene), false, skinning_pool);
  std::vector<FrameVertices> posed;
  auto posed_vertices = [&](const Pose& pose) -> const std::vector<glm::vec3>& {
    if (settings.skinning == SkinningMethod::kLinear) {
      posed_skinner.start({pose}, posed);
      posed_skinner.wait();
    } else {
      posed.assign(1, FrameVertices{});
      for (const SkinnedVertices& mesh : cpu_pose_meshes(scene, pose, settings.skinning))
        posed[0].positions.insert(posed[0].positions.end(), mesh.positions.begin(),
                                  mesh.positions.end());
    }
    return posed[0].positions;
  };
  const double epsilon = options.occlusion_epsilon >= 0 ? options.occlusion_epsilon
                                                        : 0.05 * glm::length(bounds.hi - bounds.lo);
  if (annotate) {
    keypoints = select_keypoints(scene, options.keypoint_joints, diagnostics);
    if (!options.coco.empty())
      coco = std::make_unique<CocoWriter>(keypoints,
                                          std::filesystem::path(scene.source).stem().string());
    if (options.annotations)
      for (const View& view : views) std::filesystem::create_directories(view.dir / "annotations");
  }
  std::unique_ptr<ContactSheet> sheet;
  if (sheet_format)
    sheet = std::make_unique<ContactSheet>(todo, options.sheet_frames, settings.width,
                                           settings.height, range.fps);
  std::unique_ptr<VideoWriter> video;
  if (!options.video.empty())
    video = std::make_unique<VideoWriter>(options.video, settings.width, settings.height, range.fps,
                                          options.crf);
  // Each frame to draw's cameras and rectangles (one per view) and box, and each view's area, the
  // union of its rectangles, to which the renderers confine their multisampled targets (a third
  // of the image for CesiumMan, whose full-size clears were a seventh of a 1024x1024 render's CPU
  // time: perf). The area spans every frame of the selection, not this process's only, so that a
  // shard, a resumed run and a one-camera run draw each frame at the same place as one process
  // drawing every frame and view, and give the same bytes (tested).
  struct Framed {
    std::vector<Camera> cameras;
    std::vector<PixelRect> drawn;
    Bounds box;
  };
  std::map<int, Framed> framed;
  {
    std::vector<PixelRect> areas(views.size());
    for (int frame = range.first; frame <= range.last; ++frame) {
      const std::vector<glm::vec3>& positions = posed_vertices(pose_at(frame));
      Framed f;
      for (std::size_t v = 0; v < views.size(); ++v) {
        f.cameras.push_back(views[v].camera_at(frame));
        f.drawn.push_back(
            screen_rect(positions, f.cameras.back(), settings.width, settings.height));
        areas[v] = bounding(areas[v], f.drawn.back());
      }
      if (!std::binary_search(todo.begin(), todo.end(), frame)) continue;  // todo is ascending
      for (const glm::vec3& p : positions) f.box.add(glm::dvec3(p));
      framed.emplace(frame, std::move(f));
    }
    renderer.confine(areas);
    if (second) second->confine(areas);
  }
  std::deque<Pose> poses_in_flight;  // of the frames submitted and not yet retrieved
  size_t submitted = 0;
  for (size_t done = 0; done < todo.size(); ++done) {
    while (submitted < todo.size() && renderer.in_flight() < Renderer::kFramesInFlight) {
      const Framed& f = framed.at(todo[submitted]);
      poses_in_flight.push_back(pose_at(todo[submitted]));
      renderer.submit(poses_in_flight.back(), f.cameras, f.drawn);
      if (second) second->submit(poses_in_flight.back(), f.cameras, f.drawn);  // the same views
      ++submitted;
    }
    const int frame = todo[done];
    const Pose pose = std::move(poses_in_flight.front());
    poses_in_flight.pop_front();
    const Framed& placed = framed.at(frame);  // its cameras and box, for the annotations
    std::vector<PassPlanes> planes;
    std::vector<Image> images = renderer.retrieve_views(passes.any() ? &planes : nullptr);
    std::vector<Image> second_images;
    if (second) second_images = second->retrieve_views();
    for (size_t v = 0; v < views.size(); ++v) {
      const View& view = views[v];
      const nlohmann::json& entry = view.frames.at(frame);
      Image& image = images[v];
      if (options.overlay) options.overlay(image);
      if (video) video->add(image);  // in frame order, on this thread: the encoder is sequential
      if (sheet && sheet->wants(frame)) sheet->add(frame, image);
      if (annotate) {
        const nlohmann::json labels =
            annotate_frame(frame, range.time(frame), scene, pose, keypoints.keypoints,
                           pinhole(placed.cameras[v], settings.width, settings.height), image,
                           epsilon, placed.box);
        std::filesystem::path name = entry["file"].get<std::string>();
        if (options.annotations) {
          // On a writer thread, as the frames are: written here, each file's fsync held up the
          // drawing (512², 30 frames: 0.03 s of a 0.9 s render).
          const auto path = view.dir / "annotations" / name.replace_extension(".json");
          writers.write(path, [path, labels] {
            write_json(path, labels);
            return WrittenFile{};  // not a manifest entry: no size or hash to record
          });
        }
        if (coco)
          coco->add(labels, rig ? view.name + "/" + entry["file"].get<std::string>()
                                : entry["file"].get<std::string>());
      }
      if (!options.write_frames) continue;
      if (passes.any())
        write_passes(writers, view.dir, entry, std::move(planes[v]), options.png_compression);
      if (!options.video_only)
        writers.write(view.dir / entry["file"].get<std::string>(), options.format, std::move(image),
                      options.depth);
      if (second) {
        Image& pass = second_images[v];
        if (options.second_overlay) options.second_overlay(pass);
        writers.write(view.dir / entry["second_pass_file"].get<std::string>(), options.format,
                      std::move(pass), options.depth);
      }
    }
    ++report.rendered;
    if (progress) progress(report.skipped + report.rendered, todo_range.count());
    if (stop_requested()) break;  // the frames in flight are dropped; the written ones kept
  }
  writers.finish();
  report.skinning_passes = renderer.skinning_passes();
  if (coco && !stop_requested()) {
    AtomicFile file(options.coco);
    file.write(coco->json().dump() + "\n");
    file.commit();
  }
  std::optional<WrittenFile> sheet_file;
  if (sheet && !stop_requested())
    sheet_file = write_image(options.contact_sheet, *sheet_format, sheet->finish(), false,
                             options.png_compression);
  std::optional<WrittenFile> video_file;
  if (video && !stop_requested()) video_file = video->finish();  // a stopped run keeps no video
  if (todo.empty() && progress) progress(todo_range.count(), todo_range.count());
  const int signal = stop_requested();
  const std::map<std::filesystem::path, WrittenFile> written = writers.written();

  // One manifest per view. Each frame lists its files' sizes and hashes, so that --resume can
  // tell a complete frame from a broken one; a frame with a file missing is not listed.
  for (size_t v = 0; v < views.size(); ++v) {
    View& view = views[v];
    std::map<std::string, WrittenFile> on_disk = view.kept;
    for (const auto& [path, file] : written)
      if (path.parent_path() == view.dir) on_disk[path.filename().string()] = file;
    nlohmann::json frames = nlohmann::json::array();
    for (auto& [frame, entry] : view.frames) {
      bool done = true;
      for_each_frame_file(
          entry, [&](nlohmann::json& e, const char* file, const char* bytes, const char* sha) {
            if (!e.contains(file)) return;
            auto it = on_disk.find(e[file].get<std::string>());
            if (it == on_disk.end()) {
              done = false;
              return;
            }
            e[bytes] = it->second.bytes;
            e[sha] = it->second.sha256;
          });
      if (done) frames.push_back(entry);
    }

    nlohmann::json manifest;
    manifest["skinbake_version"] = kVersion;
    manifest["asset"] = {{"path", scene.source}, {"sha256", sha256_of_file(scene.source)}};
    manifest["clip"] = selection.clip ? nlohmann::json(scene.clips[*selection.clip].name)
                                      : nlohmann::json(nullptr);
    manifest["fps"] = range.fps;
    manifest["skinning"] = skinning_method_name(settings.skinning);
    manifest["frames"] = frames;
    manifest["image"] = {{"width", settings.width},
                         {"height", settings.height},
                         {"format", image_extension(options.format)},
                         {"msaa", renderer.samples()}};
    const Camera camera = view.camera_at(range.first);
    if (rig) manifest["view"] = view.name;
    manifest["camera_node"] =
        view.camera_node >= 0 ? nlohmann::json(view.camera_spec) : nlohmann::json(nullptr);
    manifest["camera"] = {{"position", {camera.position.x, camera.position.y, camera.position.z}},
                          {"target", {camera.target.x, camera.target.y, camera.target.z}},
                          {"up", {camera.up.x, camera.up.y, camera.up.z}},
                          {"fov_y", camera.fov_y}};
    manifest["gl"] = {{"backend", report.gl.backend},
                      {"renderer", report.gl.renderer},
                      {"version", report.gl.version}};
    if (passes.any()) {
      nlohmann::json info = {{"names", pass_names(passes)}, {"sampling", "pixel centre"}};
      if (passes.depth) info["depth"] = "camera-space z along the view axis, metres; 0: none";
      if (passes.normal) info["normal"] = "world-space unit normal towards the camera; 0: none";
      if (passes.joint) info["joint_palette"] = "joint_palette.json";
      if (passes.mesh) info["mesh_palette"] = "mesh_palette.json";
      if (passes.uv) info["uv"] = "TEXCOORD_0; 0: none";
      manifest["passes"] = info;
    }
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
          {"keypoints", keypoints.keypoints.size()},
          {"occlusion_epsilon", epsilon}};
    if (sheet_file)
      manifest["contact_sheet"] = {{"file", options.contact_sheet.string()},
                                   {"frames", sheet->frames()},
                                   {"columns", sheet->columns()},
                                   {"rows", sheet->rows()},
                                   {"bytes", sheet_file->bytes},
                                   {"sha256", sheet_file->sha256}};
    if (rig) {
      nlohmann::json names = nlohmann::json::array();
      for (const View& other : views) names.push_back(other.name);
      manifest["cameras"] = names;
    }
    manifest["options"] = options.command_options;
    manifest["complete"] = signal == 0;
    if (options.shard.sharded())
      manifest["shard"] = {{"index", options.shard.index},
                           {"count", options.shard.count},
                           {"first_frame", range.first},
                           {"last_frame", range.last}};
    write_json(view.dir / manifest_file_name(options.shard), manifest);
    if (v == 0) report.manifest = manifest;
  }
  if (signal) throw Interrupted(signal);
  return report;
}

}  // namespace skinbake
