// The neutral scene model: plain data that every importer fills and everything downstream
// (sampling, skinning, info, render, bake) reads without knowing which importer ran.
//
// Conventions (SPEC.md):
// - World space is Y up, metres; importers convert before filling these structs.
// - Nodes are stored parents-first: nodes[i].parent < i for every non-root node, so one
//   forward pass composes global transforms.
// - Quaternions are glm order (w, x, y, z); key values stored as vec4 are (x, y, z, w) as
//   in glTF, see Channel.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace skinbake {

// Maximum influences per vertex that the scene model (and every skinner) carries.
inline constexpr int kMaxInfluences = 8;

// A node's rest local transform: either TRS or a full matrix (glTF `matrix`, COLLADA <matrix>).
// Double precision, as glTF's JSON numbers are: node world and skin matrices are composed in
// double and only rounded to float for the GPU.
struct LocalTransform {
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 scale{1.0};
  std::optional<glm::dmat4>
      matrix;  // when set, it is the rest transform and TRS is its decomposition
};

struct Node {
  std::string name;
  int parent = -1;  // index into Scene::nodes, -1 for a root; always < this node's index
  std::vector<int> children;
  LocalTransform rest;
  // Rest morph target weights of the meshes this node instances: glTF node.weights, else
  // mesh.weights; empty means all zero. Animated by kWeights channels.
  std::vector<float> weights;
};

struct Skin {
  std::string name;
  std::vector<int> joints;              // node indices; a vertex's joint j means joints[j]
  std::vector<glm::mat4> inverse_bind;  // one per joint, joint space <- bind space
  glm::mat4 bind_shape{1.0f};           // mesh space -> bind space (identity for glTF)
  int skeleton_root = -1;               // node index of the skeleton root, -1 if unknown
};

// An encoded image as found in the asset (decoding is the renderer's job, through OpenImageIO).
struct TextureImage {
  std::string name;
  std::string uri;                    // file path (relative to the asset) or empty when embedded
  std::string mime_type;              // e.g. "image/png", empty when unknown
  std::vector<std::uint8_t> encoded;  // file bytes; empty when the file could not be found
};

struct Material {
  std::string name;
  glm::vec4 base_color_factor{1.0f};  // linear RGBA
  int base_color_texture = -1;        // index into Scene::images, -1 for none
  int base_color_uv_set = 0;
};

// A morph target (blend shape): per-vertex offsets in the mesh's own space, added with the
// target's weight before skinning (SPEC.md "Morph targets").
struct MorphTarget {
  std::string name;                        // glTF mesh.extras.targetNames, else "target_<i>"
  std::vector<glm::vec3> position_deltas;  // empty (no offset) or one per position
  std::vector<glm::vec3> normal_deltas;    // empty (no offset) or one per position
};

// One drawable triangle mesh (a glTF primitive, an Assimp mesh). Skinned when skin >= 0.
struct Mesh {
  std::string name;
  int node = -1;  // the node that instances it: places rigid meshes; ignored for skinned vertices
  int skin = -1;  // index into Scene::skins, -1 for a rigid mesh

  std::vector<glm::vec3> positions;    // mesh space
  std::vector<glm::vec3> normals;      // empty or one per position
  std::vector<glm::vec2> uv0;          // empty or one per position
  std::vector<glm::vec4> colors;       // empty or one per position, linear RGBA
  std::vector<std::uint32_t> indices;  // triangle list, 3 per triangle

  // Skinning influences, one entry per position when skinned. Unused slots have weight 0.
  // Weights are as stored in the asset (not renormalized); the skinners normalize them.
  std::vector<std::array<std::uint16_t, kMaxInfluences>> joints;  // indices into Skin::joints
  std::vector<std::array<float, kMaxInfluences>> weights;

  // Morph targets, weighted by the node's weights (Node::weights, animated per pose).
  std::vector<MorphTarget> targets;

  Material material;
  bool skinned() const { return skin >= 0; }
};

// kMatrix replaces the whole local transform: COLLADA <matrix> keys that have no TRS form, sampled
// element-wise (the others are split into TRS channels on import); glTF never uses it.
// kWeights animates a node's morph target weights (Channel::weights, not Channel::values).
enum class ChannelPath { kTranslation, kRotation, kScale, kMatrix, kWeights };
enum class Interpolation { kStep, kLinear, kCubicSpline };
// What a channel does outside its keys. glTF (and SPEC.md) always hold the end keys; Assimp
// channels may ask to extrapolate or repeat (aiNodeAnim::mPreState / mPostState).
enum class Extrapolation { kHold, kLinear, kRepeat };

// Keyframes of one property of one node.
struct Channel {
  int node = -1;
  ChannelPath path = ChannelPath::kTranslation;
  Interpolation interpolation = Interpolation::kLinear;
  std::vector<float> times;  // seconds, strictly increasing
  // Translation/scale use xyz; rotation uses xyzw (quaternion, as in glTF); a matrix key is four
  // values, its columns. kCubicSpline holds three values per key in glTF order: in-tangent,
  // value, out-tangent.
  std::vector<glm::vec4> values;
  // kWeights only: `targets` weights per value, as glTF lays them out: per key one value
  // (STEP, LINEAR) or, for kCubicSpline, all in-tangents, then all values, then all out-tangents.
  int targets = 0;
  std::vector<float> weights;
  Extrapolation before = Extrapolation::kHold;  // for t < times.front()
  Extrapolation after = Extrapolation::kHold;   // for t > times.back()
};

struct Clip {
  std::string name;
  float duration = 0.0f;  // seconds: the last key time over all channels, weights included
  std::vector<Channel> channels;
};

// What an importer noticed about the data; rendered by `info`, printed as warnings elsewhere.
struct ImportReport {
  int dropped_influences = 0;       // influences beyond kMaxInfluences that were dropped
  int vertices_over_limit = 0;      // vertices that had more than kMaxInfluences influences
  int max_influences_in_file = 0;   // largest number of non-zero influences seen on a vertex
  std::vector<std::string> errors;  // problems that make the asset unusable for skinning
  // COLLADA matrix channels read from the file in place of Assimp's decomposed keys; how many of
  // those Assimp had wrong (beyond 1e-4 relative), and by how much at most.
  int matrix_tracks = 0;
  int matrix_tracks_assimp_wrong = 0;
  double matrix_tracks_assimp_error = 0.0;
  // Joints whose matrix keys have no TRS form (shear, projection): interpolated element-wise
  // instead of decomposed (anim/matrix_keys.h). Each was warned about once.
  std::vector<std::string> elementwise_matrix_joints;
};

// A camera of the asset, attached to a node that looks down its local -Z with +Y up.
struct SceneCamera {
  int node = -1;
  float yfov_degrees = 0.0f;  // vertical field of view; 0 when not perspective or unknown
};

struct Scene {
  std::string source;  // the asset's path, as given
  std::vector<Node> nodes;
  std::vector<Skin> skins;
  std::vector<Mesh> meshes;  // in the documented cache order (SPEC.md "Vertex order of caches")
  std::vector<Clip> clips;
  std::vector<TextureImage> images;
  std::vector<SceneCamera> cameras;
  ImportReport report;
};

// T * R * S in float or double: the one place where local transforms are composed.
template <typename T, glm::qualifier Q>
glm::mat<4, 4, T, Q> trs_matrix(const glm::vec<3, T, Q>& t, const glm::qua<T, Q>& r,
                                const glm::vec<3, T, Q>& s) {
  glm::mat<4, 4, T, Q> m = glm::mat4_cast(r);
  m[0] *= s.x;
  m[1] *= s.y;
  m[2] *= s.z;
  m[3] = glm::vec<4, T, Q>(t, T(1));
  return m;
}

// The rest local matrix of a node (its matrix, or T * R * S).
glm::dmat4 rest_matrix(const LocalTransform& transform);

// Every mesh index of `scene` in order (0 .. meshes.size() - 1): what the renderer and the camera
// pass hand the skinners.
std::vector<int> all_meshes(const Scene& scene);

// Throws InputError naming scene.source when the structural invariants above do not hold
// (node order, index ranges, per-vertex array sizes, key counts).
void validate_scene(const Scene& scene);

}  // namespace skinbake
