#include "support/broken_assets.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "gltf_builder.h"
#include "support/gltf_json.h"
#include "support/temp_dir.h"
#include "support/test_paths.h"

namespace skinbake::test {
namespace {

using authoring::GltfBuilder;

GltfBuilder valid_rig() {
  GltfBuilder b;
  const int root = b.add_node("root");
  const int child = b.add_node("child", root);
  b.model.nodes[child].translation = {0, 1, 0};
  glm::mat4 ib1(1.0f);
  ib1[3] = glm::vec4(0, -1, 0, 1);
  const int skin = b.add_skin({root, child}, {glm::mat4(1.0f), ib1});
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = b.add_vec3({{0, 0, 0}, {1, 1, 0}, {0, 2, 0}}, true);
  prim.attributes["JOINTS_0"] = b.add_joints_u8({{0, 0, 0, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}});
  prim.attributes["WEIGHTS_0"] = b.add_vec4({{1, 0, 0, 0}, {0.5f, 0.5f, 0, 0}, {1, 0, 0, 0}});
  prim.indices = b.add_indices({0, 1, 2});
  tinygltf::Mesh mesh;
  mesh.name = "rig";
  mesh.primitives.push_back(prim);
  b.model.meshes.push_back(mesh);
  const int node = b.add_node("skinned");
  b.model.nodes[node].mesh = 0;
  b.model.nodes[node].skin = skin;
  tinygltf::Animation anim;
  tinygltf::AnimationSampler sampler;
  sampler.input = b.add_floats({0.0f, 1.0f});
  sampler.output = b.add_vec4({{0, 0, 0, 1}, {0, 0.7071068f, 0, 0.7071068f}});
  anim.samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = child;
  channel.target_path = "rotation";
  anim.channels.push_back(channel);
  b.model.animations.push_back(anim);
  return b;
}

// Writes the valid rig as .gltf, then lets `edit` change its JSON.
void write_edited(const std::filesystem::path& path,
                  const std::function<void(nlohmann::json&)>& edit) {
  valid_rig().write(path.string());
  nlohmann::json j;
  std::ifstream(path) >> j;
  edit(j);
  std::ofstream(path) << j.dump(1);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Rewrites the buffer's bytes: decode, let `edit` change them, encode again.
void write_with_buffer(const std::filesystem::path& path,
                       const std::function<void(GltfBuilder&)>& edit) {
  GltfBuilder b = valid_rig();
  edit(b);
  b.write(path.string());
}

int accessor_of(const GltfBuilder& b, const char* attribute) {
  return b.model.meshes[0].primitives[0].attributes.at(attribute);
}

void poke_float(GltfBuilder& b, int accessor, size_t element, float value) {
  const auto& a = b.model.accessors[accessor];
  const auto& view = b.model.bufferViews[a.bufferView];
  std::memcpy(&b.model.buffers[0].data[view.byteOffset + a.byteOffset + element * sizeof(float)],
              &value, sizeof(float));
}

// The valid rig with one morph target (POSITION deltas) whose weight a clip animates 0 -> 1.
// `deltas` and `weights` (per key, one target) let a case break one of them.
GltfBuilder morph_rig(const std::vector<glm::vec3>& deltas, const std::vector<float>& weights) {
  GltfBuilder b = valid_rig();
  b.model.meshes[0].primitives[0].targets.push_back({{"POSITION", b.add_vec3(deltas)}});
  tinygltf::AnimationSampler sampler;
  sampler.input = b.add_floats({0.0f, 1.0f});
  sampler.output = b.add_floats(weights);
  b.model.animations[0].samplers.push_back(sampler);
  tinygltf::AnimationChannel channel;
  channel.sampler = 1;
  channel.target_node = 2;  // the skinned mesh's node
  channel.target_path = "weights";
  b.model.animations[0].channels.push_back(channel);
  return b;
}

// Writes tests/data/three_joint_rig.dae with one exact piece of text replaced.
void write_collada_edit(const std::filesystem::path& path, const std::string& from,
                        const std::string& to) {
  std::string text = read_file(collada_rig());
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test edit not found: " + from);
  write_text(path, text.replace(at, from.size(), to));
}

}  // namespace

std::filesystem::path collada_rig() {
  return source_dir() / "tests/data/three_joint_rig.dae";
}

void write_valid_rig(const std::filesystem::path& path, bool binary) {
  valid_rig().write(path.string(), binary);
}

std::vector<BrokenAsset> broken_assets() {
  return {
      {"MissingFile", "missing.gltf", [](const std::filesystem::path&) {}, "no such file"},
      // Three of the COLLADA mutants that killed skinbake inside Assimp (issue 13's fuzzing).
      {"ColladaAssimpAssertOnAWeightIndex", "assert_v.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "<v>1 0  2 0", "<v>1 65536  2 0");
       },
       "the Assimp importer failed on it: it crashed (SIGABRT: ai_assert failure in"},
      {"ColladaAssimpAssertOnADuplicatedP", "assert_p.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "<p>0 1 2 0 2 3</p>", "<p>0 1 2 0 2 3</p><p>0 1 2 0 2 3</p>");
       },
       "the Assimp importer failed on it: it crashed (SIGABRT: ai_assert failure in"},
      {"ColladaHugeIndexToken", "huge_p.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "<p>0 1 2 0 2 3</p>", "<p>0 1 2 0 2 1e308</p>");
       },
       "<p> token 5 is not an index ('1e308')"},
      {"MorphTargetCountDiffers", "morph_count.gltf",
       [](const std::filesystem::path& p) {
         morph_rig({{0, 1, 0}, {0, 1, 0}}, {0.0f, 1.0f}).write(p.string());
       },
       "(POSITION of morph target 0 of mesh 0 ('rig') primitive 0): 2 elements for 3 positions"},
      {"MorphWeightsOutputLength", "morph_weights.gltf",
       [](const std::filesystem::path& p) {
         morph_rig({{0, 1, 0}, {0, 1, 0}, {0, 1, 0}}, {0.0f, 0.5f, 1.0f}).write(p.string());
       },
       "3 weights for 2 keys x 1 morph targets (expected 2)"},
      {"MorphDeltaNaN", "morph_nan.gltf",
       [](const std::filesystem::path& p) {
         const float nan = std::numeric_limits<float>::quiet_NaN();
         morph_rig({{0, 1, 0}, {0, nan, 0}, {0, 1, 0}}, {0.0f, 1.0f}).write(p.string());
       },
       "(POSITION of morph target 0 of mesh 0 ('rig') primitive 0): element 1 is not finite"},
      {"NotGltf", "notes.gltf",
       [](const std::filesystem::path& p) { write_text(p, "these are my notes\n"); },
       "not a readable glTF file"},
      {"TruncatedGlb", "truncated.glb",
       [](const std::filesystem::path& p) {
         valid_rig().write(p.string(), true);
         std::filesystem::resize_file(p, std::filesystem::file_size(p) / 2);
       },
       "not a readable glTF binary"},
      {"InvalidJson", "invalid.gltf",
       [](const std::filesystem::path& p) {
         valid_rig().write(p.string());
         std::ifstream in(p);
         std::stringstream s;
         s << in.rdbuf();
         const std::string text = s.str();
         write_text(p, text.substr(0, text.size() - 20));
       },
       "not a readable glTF file"},
      {"AccessorPastItsBuffer", "past.gltf",
       [](const std::filesystem::path& p) {
         write_edited(p, [](nlohmann::json& j) {
           const int a = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
           j["accessors"][a]["count"] = 1000;
         });
       },
       "run past the end of bufferView"},
      {"DeclaredSizesBeyondTheMemoryBudget", "declared.gltf",
       [](const std::filesystem::path& p) {
         // 64 morph targets sharing one sparse accessor of 89 M zero deltas: a few hundred bytes
         // declaring 68 GB of vertex data, refused before any of it is decoded.
         write_edited(p, [](nlohmann::json& j) {
           const int a = add_sparse_only_vec3_accessor(j, 89000000);
           for (int t = 0; t < 64; ++t)
             j["meshes"][0]["primitives"][0]["targets"].push_back({{"POSITION", a}});
         });
       },
       "the meshes and clips it declares: needs 65186 MiB, beyond the memory budget"},
      {"BufferViewPastItsBuffer", "view.gltf",
       [](const std::filesystem::path& p) {
         write_edited(p, [](nlohmann::json& j) { j["bufferViews"][0]["byteLength"] = 1 << 20; });
       },
       "bufferView"},
      {"JointIndexPastTheSkin", "joint.gltf",
       [](const std::filesystem::path& p) {
         write_with_buffer(p, [](GltfBuilder& b) {
           const auto& a = b.model.accessors[accessor_of(b, "JOINTS_0")];
           b.model.buffers[0].data[b.model.bufferViews[a.bufferView].byteOffset + 4 * 2] =
               7;  // vertex 2, slot 0
         });
       },
       "uses joint 7 but the skin has 2 joints"},
      {"NanWeights", "nan.gltf",
       [](const std::filesystem::path& p) {
         write_with_buffer(p, [](GltfBuilder& b) {
           poke_float(b, accessor_of(b, "WEIGHTS_0"), 5, std::numeric_limits<float>::quiet_NaN());
         });
       },
       "WEIGHTS_0 of mesh 0 ('rig') primitive 0): element 1 is not finite"},
      {"IndexPastTheVertices", "index.gltf",
       [](const std::filesystem::path& p) {
         write_with_buffer(p, [](GltfBuilder& b) {
           const auto& a = b.model.accessors[b.model.meshes[0].primitives[0].indices];
           b.model.buffers[0].data[b.model.bufferViews[a.bufferView].byteOffset + 4] = 99;
         });
       },
       "index 99 is out of range"},
      {"NodeCycle", "cycle.gltf",
       [](const std::filesystem::path& p) {
         write_edited(p, [](nlohmann::json& j) { j["nodes"][1]["children"] = {0}; });
       },
       "reached twice"},
      {"TooFewInverseBindMatrices", "ibm.gltf",
       [](const std::filesystem::path& p) {
         write_edited(p, [](nlohmann::json& j) {
           const int a = j["skins"][0]["inverseBindMatrices"];
           j["accessors"][a]["count"] = 1;
         });
       },
       "1 matrices for 2 joints"},
      {"AnimationOutputCountMismatch", "keys.gltf",
       [](const std::filesystem::path& p) {
         write_edited(p, [](nlohmann::json& j) {
           const int a = j["animations"][0]["samplers"][0]["output"];
           j["accessors"][a]["count"] = 1;
         });
       },
       "1 values for 2 keys"},
      {"MissingSkin", "skin.gltf",
       [](const std::filesystem::path& p) {
         write_edited(p, [](nlohmann::json& j) { j["nodes"][2]["skin"] = 5; });
       },
       "skin"},
      {"UnsupportedExtension", "rig.txt",
       [](const std::filesystem::path& p) { write_text(p, "a rig, described in words"); },
       "unsupported asset type"},
      // COLLADA, each a small edit of tests/data/three_joint_rig.dae.
      {"ColladaMalformedXml", "malformed.dae",
       [](const std::filesystem::path& p) {
         write_text(p, read_file(collada_rig()).substr(0, 3000));
       },
       "malformed XML"},
      {"ColladaSkinOfMissingGeometry", "geometry.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "<skin source=\"#strip-mesh\">", "<skin source=\"#nope-mesh\">");
       },
       "skin controller 'strip-skin' refers to a missing geometry 'nope-mesh'"},
      {"ColladaJointNotInScene", "joint.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "root upper lower<", "root upper elbow<");
       },
       "skinned to joint 'elbow', which is not a node of the scene"},
      {"ColladaArrayCountDisagrees", "count.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "bind_poses-array\" count=\"48\"",
                            "bind_poses-array\" count=\"32\"");
       },
       "float_array 'strip-skin-bind_poses-array' says count=\"32\" but holds 48 values"},
      {"ColladaAccessorPastItsArray", "accessor.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "<accessor source=\"#strip-skin-bind_poses-array\" count=\"3\"",
                            "<accessor source=\"#strip-skin-bind_poses-array\" count=\"4\"");
       },
       "reads 4 elements of stride 16 but the array holds 48 values"},
      {"ColladaWeightsShorterThanVcount", "weights.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "<v>1 0  2 0  1 1 2 1  1 0</v>", "<v>1 0  2 0  1 1 2 1</v>");
       },
       "Out of data while reading <vertex_weights>"},
      {"ColladaIndexPastTheVertices", "index.dae",
       [](const std::filesystem::path& p) {
         write_collada_edit(p, "<p>0 1 2 0 2 3</p>", "<p>0 1 2 0 2 7</p>");
       },
       "Invalid data index (7/4)"},
  };
}

}  // namespace skinbake::test
