// Generates examples/tube/tube.gltf: a vertex-coloured tube (2,112 vertices) skinned to a chain of
// five joints, with a 2-second wave travelling up the chain. Deterministic: the same build
// writes the same bytes. Usage: make_tube OUTPUT.gltf
#include <cmath>
#include <cstdio>
#include <numbers>

#include <glm/gtc/quaternion.hpp>

#include "gltf_builder.h"

namespace {

constexpr int kRings = 33;     // along the tube
constexpr int kSegments = 64;  // around it
constexpr int kJoints = 5;
constexpr float kLength = 2.0f;  // metres, along +Y
constexpr float kRadius = 0.15f;
constexpr float kBoneLength = kLength / (kJoints - 1);
constexpr float kDuration = 2.0f;  // seconds
constexpr int kKeysPerSecond = 30;

float smoothstep(float x) {
  return x * x * (3.0f - 2.0f * x);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.gltf\n", argv[0]);
    return 2;
  }
  skinbake::authoring::GltfBuilder b;

  std::vector<glm::vec3> positions, normals, colors;
  std::vector<glm::vec2> uvs;
  std::vector<glm::u8vec4> joints;
  std::vector<glm::vec4> weights;
  for (int r = 0; r < kRings; ++r) {
    const float v = static_cast<float>(r) / (kRings - 1);
    const float y = v * kLength;
    // Each ring blends its two nearest joints, smoothly, so bends stay round.
    const float u = std::min(y / kBoneLength, static_cast<float>(kJoints - 1) - 1e-6f);
    const int lower = static_cast<int>(u);
    const float f = smoothstep(u - lower);
    for (int s = 0; s < kSegments; ++s) {
      const float a = 2.0f * std::numbers::pi_v<float> * s / kSegments;
      const glm::vec3 n(std::cos(a), 0.0f, std::sin(a));
      positions.push_back(glm::vec3(n.x * kRadius, y, n.z * kRadius));
      normals.push_back(n);
      uvs.emplace_back(static_cast<float>(s) / kSegments, v);
      colors.push_back(glm::mix(glm::vec3(0.05f, 0.2f, 0.8f), glm::vec3(0.9f, 0.45f, 0.05f), v));
      joints.emplace_back(lower, lower + 1, 0, 0);
      weights.emplace_back(1.0f - f, f, 0.0f, 0.0f);
    }
  }
  std::vector<std::uint32_t> indices;
  for (int r = 0; r + 1 < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      const std::uint32_t i0 = r * kSegments + s, i1 = r * kSegments + (s + 1) % kSegments;
      const std::uint32_t j0 = i0 + kSegments, j1 = i1 + kSegments;
      indices.insert(indices.end(),
                     {i0, j0, i1, i1, j0, j1});  // counter-clockwise seen from outside
    }

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = b.add_vec3(positions, true);
  prim.attributes["NORMAL"] = b.add_vec3(normals);
  prim.attributes["TEXCOORD_0"] = b.add_vec2(uvs);
  prim.attributes["COLOR_0"] = b.add_vec3(colors);
  prim.attributes["JOINTS_0"] = b.add_joints_u8(joints);
  prim.attributes["WEIGHTS_0"] = b.add_vec4(weights);
  prim.indices = b.add_indices(indices);
  prim.material = 0;
  tinygltf::Material material;
  material.name = "tube";
  material.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
  material.pbrMetallicRoughness.roughnessFactor = 0.6;
  material.pbrMetallicRoughness.metallicFactor = 0.0;
  b.model.materials.push_back(material);
  tinygltf::Mesh mesh;
  mesh.name = "tube";
  mesh.primitives.push_back(prim);
  b.model.meshes.push_back(mesh);

  // Skeleton: a chain up +Y, each joint kBoneLength above its parent.
  const char* names[kJoints] = {"root", "spine_1", "spine_2", "spine_3", "tip"};
  tinygltf::Skin skin;
  skin.name = "tube_rig";
  std::vector<glm::mat4> inverse_bind;
  int parent = -1;
  for (int j = 0; j < kJoints; ++j) {
    const int node = b.add_node(names[j], parent);
    if (j > 0) b.model.nodes[node].translation = {0.0, kBoneLength, 0.0};
    skin.joints.push_back(node);
    inverse_bind.push_back(glm::mat4(1.0f));
    inverse_bind.back()[3] = glm::vec4(0.0f, -kBoneLength * j, 0.0f, 1.0f);
    parent = node;
  }
  skin.skeleton = skin.joints[0];
  skin.inverseBindMatrices = b.add_mat4(inverse_bind);
  b.model.skins.push_back(skin);
  const int tube = b.add_node("tube");
  b.model.nodes[tube].mesh = 0;
  b.model.nodes[tube].skin = 0;

  // The wave: joints 1..3 bend around Z with a phase lag up the chain; the root twists slowly.
  std::vector<float> times;
  for (int k = 0; k <= kDuration * kKeysPerSecond; ++k)
    times.push_back(static_cast<float>(k) / kKeysPerSecond);
  const int input = b.add_floats(times);
  tinygltf::Animation animation;
  animation.name = "wave";
  for (int j = 0; j < kJoints - 1; ++j) {
    std::vector<glm::vec4> rotations;
    for (float t : times) {
      const float phase = 2.0f * std::numbers::pi_v<float> * t / kDuration;
      const glm::quat q =
          j == 0 ? glm::angleAxis(0.4f * std::sin(phase), glm::vec3(0, 1, 0))
                 : glm::angleAxis(0.45f * std::sin(phase - 0.9f * j), glm::vec3(0, 0, 1));
      rotations.emplace_back(q.x, q.y, q.z, q.w);
    }
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = b.add_vec4(rotations);
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size()) - 1;
    channel.target_node = skin.joints[j];
    channel.target_path = "rotation";
    animation.channels.push_back(channel);
  }
  b.model.animations.push_back(animation);

  try {
    b.write(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_tube: %s\n", e.what());
    return 4;
  }
  return 0;
}
