#!/usr/bin/env bash
# skinbake against Blender on the two jobs issue 11 names, side by side in one run, and the
# ratios: (1) bake BrainStem, 300 frames, to PC2; (2) render CesiumMan, 30 frames at 1024x1024, to
# PNG (skinbake's default renderer against Blender's Workbench engine). Blender (Debian's
# `blender`) is installed when absent: a benchmark dependency only, never a build or test one.
# Blender writes the PC2 from its evaluated (skinned) mesh frame by frame, as its PC2 exporter
# add-on does. Usage: bench/vs_blender.sh [BUILD_DIR]   (default build-release, from example.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-release}
skinbake=$build/cli/skinbake
[ -x "$skinbake" ] || bash scripts/example.sh >/dev/null
# Blender's glTF importer needs numpy, which Debian's blender package does not pull in.
command -v blender >/dev/null && python3 -c "import numpy" 2>/dev/null ||
  apt-get install -y -q blender python3-numpy >/dev/null
assets=../shared/assets/gltf
brainstem=$assets/BrainStem/BrainStem.glb cesium=$assets/CesiumMan/CesiumMan.gltf
[ -f "$brainstem" ] && [ -f "$cesium" ] || { echo "needs ../shared/assets" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cat >"$work/bake.py" <<'PY'
import bpy, struct, sys
import numpy
numpy.bool = bool  # Blender 3.4's glTF importer uses np.bool, gone from Debian 12's numpy 1.24
asset, out, frames = sys.argv[sys.argv.index("--") + 1:]
frames = int(frames)
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 30  # before the import, which keys the clip at the scene's rate: as skinbake's --fps
bpy.ops.import_scene.gltf(filepath=asset)
meshes = [o for o in scene.objects if o.type == "MESH"]
depsgraph = bpy.context.evaluated_depsgraph_get()
counts = [len(o.evaluated_get(depsgraph).data.vertices) for o in meshes]
with open(out, "wb") as f:
    f.write(struct.pack("<12siiffi", b"POINTCACHE2\0", 1, sum(counts), 0.0, 1.0, frames))
    for frame in range(frames):
        scene.frame_set(frame)
        depsgraph = bpy.context.evaluated_depsgraph_get()
        for o in meshes:
            e = o.evaluated_get(depsgraph)
            m = e.matrix_world
            for v in e.data.vertices:
                p = m @ v.co
                f.write(struct.pack("<3f", p.x, p.z, -p.y))  # Blender Z up -> Y up
PY
cat >"$work/render.py" <<'PY'
import bpy, sys
import numpy
numpy.bool = bool  # Blender 3.4's glTF importer uses np.bool, gone from Debian 12's numpy 1.24
asset, out, frames, size = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = 30
bpy.ops.import_scene.gltf(filepath=asset)
scene.render.engine = "BLENDER_WORKBENCH"
scene.render.resolution_x = scene.render.resolution_y = int(size)
scene.render.resolution_percentage = 100
scene.render.image_settings.file_format = "PNG"
scene.frame_start, scene.frame_end = 0, int(frames) - 1
camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
scene.collection.objects.link(camera)
scene.camera = camera
camera.location = (2.5, -2.5, 1.5)
camera.rotation_euler = (1.2, 0, 0.785)
scene.render.filepath = out + "/frame_"
bpy.ops.render.render(animation=True)
PY

seconds() { local start end; start=$(date +%s.%N); "$@" >/dev/null 2>&1; end=$(date +%s.%N); echo "$end - $start" | bc; }
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "blender: $(blender --version 2>/dev/null | head -1)"
sb_bake=$(seconds "$skinbake" bake "$brainstem" "$work/sb.pc2" --frames 0-299 --quiet)
bl_bake=$(seconds blender -b --factory-startup --python "$work/bake.py" -- "$brainstem" "$work/bl.pc2" 300)
sb_render=$(seconds "$skinbake" render "$cesium" "$work/sb_frames" --size 1024x1024 --frames 0-29 --quiet)
bl_render=$(seconds blender -b --factory-startup --python "$work/render.py" -- "$cesium" "$work/bl_frames" 30 1024)
printf '%-40s %8s %8s %8s\n' "job" "skinbake" "blender" "ratio"
printf '%-40s %7.2fs %7.2fs %7.1fx\n' "bake BrainStem 300 frames -> PC2" "$sb_bake" "$bl_bake" "$(echo "$bl_bake / $sb_bake" | bc -l)"
printf '%-40s %7.2fs %7.2fs %7.1fx\n' "render CesiumMan 30 frames 1024^2 PNG" "$sb_render" "$bl_render" "$(echo "$bl_render / $sb_render" | bc -l)"
# Both bakes must be the same animation, or the ratio means nothing. Blender keeps glTF's vertex
# order, but interpolates a rotation's four components linearly where glTF (and skinbake, and
# three.js) slerps: BrainStem's keys are 1/37.5 s apart, and its frames a quarter of the way
# between two keys differ by up to 5.1e-4 of the diagonal, those on a key or halfway (where the
# two coincide) by under 2.5e-5 (bench/PERFORMANCE.md "Against Blender"). A wrong frame or
# clip is far above 1e-3.
echo "same vertices: $("$skinbake" diff "$work/bl.pc2" "$work/sb.pc2" --cache-tol 1e-3 | head -1)"
ls "$work"/bl_frames/frame_*.png >/dev/null
