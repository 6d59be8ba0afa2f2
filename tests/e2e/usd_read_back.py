"""Reads a skinbake USD point cache back with OpenUSD (usd-core) and checks it against the PC2
bake of the same frames: stage metadata, one Mesh per cache mesh in cache order, triangle
topology, and at every time code the points equal to the PC2's floats exactly, the extent equal
to their bounds, and (given an NPY of normals) the normals equal to it.

usage: usd_read_back.py CACHE.usda CACHE.pc2 FPS [NORMALS.npy]
Prints one line per mesh and "ok"; exits 1 with the first difference.
"""
import struct
import sys

from pxr import Usd, UsdGeom


def fail(message):
    print("FAILED: " + message)
    sys.exit(1)


def read_pc2(path):
    data = open(path, "rb").read()
    if data[:12] != b"POINTCACHE2\0":
        fail(path + " is not a PC2 file")
    _, points, start, rate, samples = struct.unpack_from("<iiffi", data, 12)
    floats = struct.unpack_from("<%df" % (samples * points * 3), data, 32)
    frames = [floats[f * points * 3:(f + 1) * points * 3] for f in range(samples)]
    return int(start), frames


def read_npy(path):
    data = open(path, "rb").read()
    header_len = struct.unpack_from("<H", data, 8)[0]
    header = data[10:10 + header_len].decode("latin1")
    shape = eval(header)["shape"]  # the header is a Python literal (NPY format 1.0)
    count = shape[0] * shape[1] * 3
    floats = struct.unpack_from("<%df" % count, data, 10 + header_len)
    per_frame = shape[1] * 3
    return [floats[f * per_frame:(f + 1) * per_frame] for f in range(shape[0])]


def flat(vec3_array):
    return [c for v in vec3_array for c in (v[0], v[1], v[2])]


def main():
    usda, pc2, fps = sys.argv[1], sys.argv[2], float(sys.argv[3])
    normals_npy = sys.argv[4] if len(sys.argv) > 4 else None
    start, frames = read_pc2(pc2)
    normals = read_npy(normals_npy) if normals_npy else None
    stage = Usd.Stage.Open(usda)
    if not stage:
        fail("usd-core cannot open " + usda)
    expect = {
        "timeCodesPerSecond": (stage.GetTimeCodesPerSecond(), fps),
        "framesPerSecond": (stage.GetFramesPerSecond(), fps),
        "startTimeCode": (stage.GetStartTimeCode(), start),
        "endTimeCode": (stage.GetEndTimeCode(), start + len(frames) - 1),
        "upAxis": (UsdGeom.GetStageUpAxis(stage), UsdGeom.Tokens.y),
        "metersPerUnit": (UsdGeom.GetStageMetersPerUnit(stage), 1.0),
    }
    for name, (got, want) in expect.items():
        if got != want:
            fail("%s is %r, not %r" % (name, got, want))
    root = stage.GetDefaultPrim()
    if not root or not root.IsA(UsdGeom.Xform):
        fail("the default prim is not an Xform")
    meshes = [UsdGeom.Mesh(p) for p in root.GetChildren() if p.IsA(UsdGeom.Mesh)]
    if not meshes:
        fail("no Mesh under " + str(root.GetPath()))
    first = 0
    for mesh in meshes:
        counts = mesh.GetFaceVertexCountsAttr().Get()
        indices = mesh.GetFaceVertexIndicesAttr().Get()
        if any(c != 3 for c in counts) or len(indices) != 3 * len(counts):
            fail("%s: not a triangle list" % mesh.GetPath())
        if mesh.GetSubdivisionSchemeAttr().Get() != UsdGeom.Tokens.none:
            fail("%s: subdivisionScheme is not none" % mesh.GetPath())
        times = mesh.GetPointsAttr().GetTimeSamples()
        if times != [float(start + f) for f in range(len(frames))]:
            fail("%s: points are sampled at %s" % (mesh.GetPath(), times[:5]))
        vertices = None
        for f, t in enumerate(times):
            points = flat(mesh.GetPointsAttr().Get(t))
            vertices = len(points) // 3
            if indices and max(indices) >= vertices:
                fail("%s: an index past its %d points" % (mesh.GetPath(), vertices))
            expected = list(frames[f][3 * first:3 * (first + vertices)])
            if points != expected:
                at = next(i for i in range(len(points)) if points[i] != expected[i])
                fail("%s, time %g: point %d is %r, the PC2 has %r"
                     % (mesh.GetPath(), t, at // 3, points[at], expected[at]))
            lo = [min(points[c::3]) for c in range(3)]
            hi = [max(points[c::3]) for c in range(3)]
            if flat(mesh.GetExtentAttr().Get(t)) != lo + hi:
                fail("%s, time %g: extent is not the points' bounds" % (mesh.GetPath(), t))
            if normals is not None:
                got = flat(mesh.GetNormalsAttr().Get(t))
                if got != list(normals[f][3 * first:3 * (first + vertices)]):
                    fail("%s, time %g: normals differ from the NPY" % (mesh.GetPath(), t))
                if mesh.GetNormalsInterpolation() != UsdGeom.Tokens.vertex:
                    fail("%s: normals are not per vertex" % mesh.GetPath())
        print("%s: %d points, %d triangles, %d time samples"
              % (mesh.GetPath(), vertices, len(counts), len(times)))
        first += vertices
    if first * 3 != len(frames[0]):
        fail("the meshes hold %d points, the PC2 %d" % (first, len(frames[0]) // 3))
    print("ok")


main()
