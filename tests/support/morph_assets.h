// Hand-built glTF files with morph targets, shared by the importer/CPU tests (which check them
// against values computed by hand) and the GPU tests (which check GPU = CPU on them).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace skinbake::test {

// A rigid triangle on node "face" (translation (0, 0, 1)) with two targets:
//   positions (0,0,0), (1,0,0), (0,1,0); normals all (0,0,1);
//   target "A": position deltas (0,0,1), 0, 0 and normal delta (1,0,0) on vertex 0;
//   target "B": position delta (1,0,0) on every vertex, no normal deltas.
// mesh.weights = (0.5, 0). The clip animates the weights:
//   "LINEAR" / "STEP": keys t = 0, 1, 2 with (0, 0), (1, 0.5), (0, 1);
//   "CUBICSPLINE": keys t = 0, 2 with values (0, 0), (1, 1), out-tangent of key 0 (1, 0) and
//   in-tangent of key 1 (0, 2) (other tangents 0).
// With `node_weights` non-empty, node.weights is written too (it overrides mesh.weights).
void write_morph_triangle(const std::filesystem::path& path, const std::string& interpolation,
                          const std::vector<double>& node_weights = {});

// Morph and skin on one mesh: joints root (origin) and child (0,1,0), inverse binds T(0,-1,0) for
// the child; vertex 0 at (1,1,0) fully on the child, vertex 1 (0,0,0) on root, vertex 2 (0,1,0)
// half and half. One target moves vertex 0 by (1,0,0). Over t = 0..1 the child turns 0 -> 90
// degrees about +Z and the target weight goes 0 -> 1 (both LINEAR).
void write_morph_skin(const std::filesystem::path& path);

// write_morph_triangle's mesh (LINEAR clip) with target "B" stored as a sparse accessor without
// a bufferView: zeros, but vertex 1 gets (0, 2, 0).
void write_sparse_morph(const std::filesystem::path& path);

// A rigid triangle with `targets` targets: target t moves vertex (t mod 3) by
// ((t + 1) / 1000, 0, 0); node.weights[t] = 1 for even t, 0.5 for odd t; no animation.
void write_many_targets(const std::filesystem::path& path, int targets);

}  // namespace skinbake::test
