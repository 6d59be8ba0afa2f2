#include "render_options.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <fmt/format.h>

#include "core/error.h"
#include "image/image_io.h"
#include "printable.h"

namespace skinbake::cli {
namespace {

// "1024x768" -> (1024, 768).
std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw InputError(fmt::format("--size '{}' is not WIDTHxHEIGHT", text));
  return {w, h};
}

// "R,G,B[,A]" in 0..1 (sRGB, as colour pickers give it) or "transparent" -> linear RGBA.
glm::vec4 parse_background(const std::string& text) {
  if (text == "transparent") return glm::vec4(0.0f);
  float c[4] = {0, 0, 0, 1};
  const int n = std::sscanf(text.c_str(), "%f,%f,%f,%f", &c[0], &c[1], &c[2], &c[3]);
  if (n != 3 && n != 4)
    throw InputError(fmt::format("--background '{}' is not R,G,B[,A] or transparent", text));
  return glm::vec4(srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]), c[3]);
}

}  // namespace

void add_render_options(CLI::App& cmd, RenderCliOptions& o) {
  cmd.add_option("asset", o.asset, "Asset (.gltf, .glb, .dae, .fbx, ...)")->required();
  cmd.add_option("outdir", o.output, "Folder for the images and manifest.json")->required();
  add_frame_options(cmd, o.frames);
  add_shard_options(cmd, o.frames);
  cmd.add_option("--size", o.size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd.add_option("--format", o.format, "png, exr, tif or jpg")->capture_default_str();
  cmd.add_option("--pattern", o.pattern, "File name pattern, printf-style frame number")
      ->capture_default_str();
  cmd.add_option("--camera", o.camera,
                 "auto, front, back, left, right, top, three-quarter, orbit:DEG_PER_S[,ELEVATION] "
                 "(a turntable), or a node name to look through")
      ->capture_default_str();
  cmd.add_option("--cameras", o.cameras,
                 "FILE.json of named cameras (view, or position/target/up/fov): each frame is "
                 "skinned once and drawn from every camera into OUTDIR/<name>/")
      ->excludes(cmd.get_option("--camera"));
  cmd.add_option("--camera-jitter", o.camera_jitter,
                 "SEED[,POS_SIGMA,ANGLE_SIGMA]: deterministic per-frame camera jitter (position "
                 "as a fraction of the distance, default 0.02; angle in degrees, default 1)");
  cmd.add_option("--fov", o.fov, "Vertical field of view, degrees")->capture_default_str();
  cmd.add_option("--background", o.background, "R,G,B[,A] (sRGB, 0..1) or transparent")
      ->capture_default_str();
  cmd.add_option("--msaa", o.msaa, "Samples per pixel: 1, 2, 4 or 8")->capture_default_str();
  cmd.add_option("--shading", o.shading, "lit, normals or unlit")->capture_default_str();
  cmd.add_option("--skinning", o.skinning,
                 "linear (linear blend) or dq (dual quaternion: keeps the volume of bent joints)")
      ->capture_default_str();
  cmd.add_flag("--depth", o.depth, "EXR: add a Z channel (eye distance)");
  cmd.add_option("--png-compression", o.png_compression,
                 "PNG: 0 (stored, largest), 1 (igzip: fast), 2-9 (zlib: smaller, slower)")
      ->capture_default_str();
  cmd.add_flag("--resume", o.resume, "Skip frames whose files already exist");
  cmd.add_option("--video", o.video,
                 "Also encode the frames as FILE.mp4 (H.264), FILE.webm (VP9) or FILE.gif, as "
                 "they are drawn");
  cmd.add_flag("--video-only", o.video_only, "With --video: write the video, no frame files");
  cmd.add_option("--crf", o.crf,
                 "With --video: constant quality, 0 (best) to 51 (mp4, default 23) or 63 (webm, "
                 "default 31)");
  cmd.add_option("--contact-sheet", o.contact_sheet,
                 "Also write a grid of evenly spaced frames, labelled with frame and time "
                 "(FILE.png, .jpg, .tif or .exr)");
  cmd.add_option("--sheet-frames", o.sheet_frames, "With --contact-sheet: at most N frames")
      ->capture_default_str();
  cmd.add_flag("--annotations", o.annotations,
               "Write annotations/frame_NNNN.json: keypoints (world, camera, pixel, visibility), "
               "camera K and R|t, 2D and 3D boxes");
  cmd.add_option("--coco", o.coco, "Write one COCO keypoints file for the render");
  cmd.add_option("--keypoint-joints", o.keypoint_joints,
                 "Keypoints: joint names a,b,c in this order (default: every skin joint)");
  cmd.add_option("--occlusion-epsilon", o.occlusion_epsilon,
                 "A keypoint is occluded when the surface at its pixel is nearer by more than "
                 "this, metres (default: 5 % of the animation's bounds diagonal)");
  cmd.add_option("--passes", o.passes,
                 "Also write render passes of the same draw beside each frame: depth, normal, "
                 "uv (float EXR), joint, mesh (16-bit id PNG), comma-separated");
  cmd.add_option("--gl", o.gl, "GL backend: auto, egl or osmesa")->capture_default_str();
  cmd.add_option("--device", o.device, "EGL device index");
  cmd.add_flag("--quiet", o.quiet, "No progress bar");
  cmd.add_flag("--verbose", o.verbose, "Print the GL context and camera on stderr");
}

RenderSequenceOptions to_sequence_options(const RenderCliOptions& o) {
  RenderSequenceOptions options;
  options.output_dir = o.output;
  options.clip = o.frames.clip;
  options.frames = o.frames.frames;
  options.fps = o.frames.fps;
  const auto [w, h] = parse_size(o.size);
  options.settings.width = w;
  options.settings.height = h;
  if (o.msaa != 1 && o.msaa != 2 && o.msaa != 4 && o.msaa != 8)
    throw InputError(fmt::format("--msaa must be 1, 2, 4 or 8, not {}", o.msaa));
  options.settings.msaa = o.msaa;
  options.settings.shading = parse_shading(o.shading);
  options.settings.skinning = parse_skinning_method(o.skinning);
  options.settings.background = parse_background(o.background);
  options.format = parse_image_format(o.format);
  options.pattern = o.pattern;
  options.camera = o.camera;
  options.camera_jitter = o.camera_jitter;
  if (!o.cameras.empty()) options.cameras = read_camera_rig(o.cameras);
  options.settings.passes = parse_passes(o.passes);
  parse_orbit(o.camera);  // malformed: exit 2 before the asset loads
  parse_jitter(o.camera_jitter);
  if (!(o.fov > 1.0 && o.fov < 179.0))
    throw InputError(fmt::format("--fov {} is outside 1..179 degrees", o.fov));
  options.fov = o.fov;
  options.depth = o.depth;
  check_png_compression(o.png_compression);  // before the asset is loaded
  options.png_compression = o.png_compression;
  options.resume = o.resume;
  options.shard = resolve_shard(o.frames);
  options.video = o.video;
  options.video_only = o.video_only;
  options.crf = o.crf;
  options.contact_sheet = o.contact_sheet;
  options.sheet_frames = o.sheet_frames;
  options.annotations = o.annotations;
  options.coco = o.coco;
  options.keypoint_joints = o.keypoint_joints;
  options.occlusion_epsilon = o.occlusion_epsilon;
  options.gl = GlOptions{parse_gl_backend(o.gl), o.device};
  options.command_options = {{"clip", o.frames.clip},
                             {"fps", o.frames.fps},
                             {"frames", o.frames.frames},
                             {"size", o.size},
                             {"format", o.format},
                             {"pattern", o.pattern},
                             {"camera", o.camera},
                             {"fov", o.fov},
                             {"background", o.background},
                             {"msaa", o.msaa},
                             {"shading", o.shading},
                             {"skinning", o.skinning},
                             {"depth", o.depth},
                             {"png_compression", o.png_compression},
                             {"gl", o.gl},
                             {"device", o.device}};
  if (!o.passes.empty()) options.command_options["passes"] = o.passes;
  if (!o.cameras.empty()) options.command_options["cameras"] = o.cameras;
  return options;
}

int run_render(const Scene& scene, const RenderCliOptions& cli, RenderSequenceOptions& options,
               Diagnostics& diagnostics) {
  const bool bar = !cli.quiet && isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  auto progress = [&](int done, int total) {
    if (!bar) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double fps = elapsed > 0 ? done / elapsed : 0.0;
    const int filled = total ? 30 * done / total : 30;
    std::cerr << fmt::format("\r[{:<30}] {}/{} frames, {:.1f} fps, ETA {:.0f} s ",
                             std::string(filled, '#'), done, total, fps,
                             fps > 0 ? (total - done) / fps : 0.0)
              << std::flush;
    if (done == total) std::cerr << "\n";
  };
  const RenderSequenceReport report = render_sequence(scene, options, diagnostics, progress);
  if (!cli.quiet)
    for (const std::string& w : diagnostics.warnings)
      std::cerr << "skinbake: warning: " << printable(w) << "\n";
  if (cli.verbose) {
    std::cerr << fmt::format("skinbake: GL {}: {} | {}\n", report.gl.backend, report.gl.renderer,
                             report.gl.version);
    const Camera& c = report.camera;
    std::cerr << fmt::format(
        "skinbake: camera at ({:.3f}, {:.3f}, {:.3f}) looking at ({:.3f}, {:.3f}, {:.3f})\n",
        c.position.x, c.position.y, c.position.z, c.target.x, c.target.y, c.target.z);
    std::cerr << fmt::format("skinbake: {} GPU skinning passes for {} frames drawn\n",
                             report.skinning_passes, report.rendered);
  }
  if (options.cameras.size() > 1)
    std::cout << fmt::format(
        "{}: {} frames rendered from {} cameras ({} skinning passes), {} "
        "skipped\n",
        cli.output, report.rendered, options.cameras.size(), report.skinning_passes,
        report.skipped);
  else
    std::cout << fmt::format("{}: {} frames rendered, {} skipped\n", cli.output, report.rendered,
                             report.skipped);
  return 0;
}

}  // namespace skinbake::cli
