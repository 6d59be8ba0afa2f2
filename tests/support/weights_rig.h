// The hand-built weights rig several end-to-end tests draw (weights, render passes): four
// separate triangles facing +Z, each with one set of weights on all three corners.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace skinbake::test {

// Triangle centres (x) and their weights. A: all on joint 0. B: half on joint 1, in slot 2.
// C: all on joint 1, in slot 3. D: weights summing to 0.3 (unnormalized) on joint 0.
// Each triangle spans x = centre -0.8 .. +0.8, y = -0.8 .. 0.8, at z = 0.
inline constexpr float kCentres[4] = {-3.0f, -1.0f, 1.0f, 3.0f};

// Writes a glTF with joints "root" and "child" (its child) and one mesh node `name` skinned to
// them, with these per-vertex attributes and triangles. Returns the path. `child_rotation`
// (x, y, z, w), when given, turns the child at rest while its bind pose stays unrotated (identity
// inverse bind matrices), so the rest pose is already deformed.
std::string write_two_joint_mesh(const std::filesystem::path& path, const std::string& name,
                                 const std::vector<glm::vec3>& positions,
                                 const std::vector<glm::u8vec4>& joints,
                                 const std::vector<glm::vec4>& weights,
                                 const std::vector<std::uint32_t>& indices,
                                 const std::vector<double>& child_rotation = {});

// The four-triangle rig above, as mesh "triangles".
std::string write_rig(const std::filesystem::path& path);

// The pixel (x right, y down) of world point `p` in a width x height frame of the render whose
// manifest.json is in `dir` (its camera rebuilt with GLM, independently of the renderer).
glm::ivec2 manifest_pixel(const std::filesystem::path& dir, int width, int height, glm::dvec3 p);

}  // namespace skinbake::test
