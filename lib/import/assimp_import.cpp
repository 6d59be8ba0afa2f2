#include "import/assimp_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Importer.hpp>
#include <glm/gtx/matrix_decompose.hpp>

#include "anim/matrix_keys.h"
#include "anim/pose.h"
#include "anim/sampler.h"
#include "core/error.h"
#include "import/collada_file.h"
#include "import/influence_packing.h"
#include "import/input_file.h"

namespace skinbake {
namespace {

// Assimp matrices are row-major with column vectors; glm is column-major: transpose on copy.
glm::mat4 to_glm(const aiMatrix4x4& m) {
  return glm::mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4,
                   m.b4, m.c4, m.d4);
}

bool finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
}

// Triangulate, merge identical vertices (smaller caches; the order that results is documented and
// stable for a given file and Assimp version), drop points and lines, flip V to glTF's top-left
// UV origin, and let Assimp validate what it built. No LimitBoneWeights: pack_influences keeps
// the 8 largest itself so that it can count what it drops.
constexpr unsigned kPostProcess = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_SortByPType | aiProcess_FlipUVs |
                                  aiProcess_ValidateDataStructure;

struct Importer {
  const std::string& path;
  const aiScene& ai;
  Diagnostics& diagnostics;
  Scene scene;
  std::vector<const aiNode*> ai_nodes;      // scene node -> its aiNode
  std::map<std::string, int> node_by_name;  // first node of each name
  std::vector<int> mesh_node;               // aiMesh index -> first scene node instancing it

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(fmt::format("{}: {}", path, what));
  }
  void error(const std::string& what) {
    scene.report.errors.push_back(fmt::format("{}: {}", path, what));
  }

  void import_nodes();
  int skin_for(const aiMesh& mesh, int mesh_index);
  void import_meshes();
  void import_clips();
  void use_file_matrices(const std::vector<MatrixTrack>& tracks);
};

void Importer::import_nodes() {
  mesh_node.assign(ai.mNumMeshes, -1);
  std::function<void(const aiNode*, int)> visit = [&](const aiNode* src, int parent) {
    const int index = static_cast<int>(scene.nodes.size());
    ai_nodes.push_back(src);
    Node node;
    node.name = src->mName.length ? src->mName.C_Str() : fmt::format("node_{}", index);
    node.parent = parent;
    // The root carries Assimp's up-axis and unit conversion; every node keeps its exact matrix.
    const glm::mat4 m = to_glm(src->mTransformation);
    if (!finite(m)) error(fmt::format("node '{}' has a non-finite transform", node.name));
    node.rest.matrix = glm::dmat4(m);
    glm::dvec3 skew;
    glm::dvec4 perspective;
    glm::decompose(*node.rest.matrix, node.rest.scale, node.rest.rotation, node.rest.translation,
                   skew, perspective);
    node_by_name.emplace(node.name, index);
    for (unsigned i = 0; i < src->mNumMeshes; ++i) {
      const unsigned mesh = src->mMeshes[i];
      if (mesh >= ai.mNumMeshes)
        fail(fmt::format("node '{}' refers to a missing mesh {}", node.name, mesh));
      if (mesh_node[mesh] < 0) {
        mesh_node[mesh] = index;
      } else {
        diagnostics.warn(
            fmt::format("{}: mesh {} is instanced more than once; only its first instance is used",
                        path, mesh));
      }
    }
    scene.nodes.push_back(std::move(node));
    if (parent >= 0) scene.nodes[parent].children.push_back(index);
    for (unsigned c = 0; c < src->mNumChildren; ++c) visit(src->mChildren[c], index);
  };
  visit(ai.mRootNode, -1);
}

// Builds (or reuses) the skin of a skinned mesh. Assimp keeps bones per mesh and only for joints
// that carry weights, so the skeleton is rebuilt from the node tree: every mesh-free node below
// the lowest common ancestor of the bones (so joints without weights still appear, as in the
// file, and still move their children). Joint order: the bones in Assimp's order, then the rest
// of the skeleton depth-first. Bones get their offset matrix as inverse
// bind (Assimp has already multiplied COLLADA's bind_shape_matrix into it, so bind_shape stays
// the identity); joints without a bone get the inverse of their rest world matrix.
int Importer::skin_for(const aiMesh& mesh, int mesh_index) {
  std::vector<int> bone_nodes;
  for (unsigned b = 0; b < mesh.mNumBones; ++b) {
    const aiBone* bone = mesh.mBones[b];
    auto it = node_by_name.find(bone->mName.C_Str());
    if (it == node_by_name.end())
      fail(fmt::format("mesh {} ('{}') is skinned to joint '{}', which is not a node of the scene",
                       mesh_index, mesh.mName.C_Str(), bone->mName.C_Str()));
    bone_nodes.push_back(it->second);
  }
  // Lowest common ancestor of the bone nodes.
  auto ancestors = [&](int n) {
    std::vector<int> chain;
    for (; n >= 0; n = scene.nodes[n].parent) chain.push_back(n);
    std::reverse(chain.begin(), chain.end());
    return chain;
  };
  std::vector<int> common = ancestors(bone_nodes[0]);
  for (int b : bone_nodes) {
    const std::vector<int> chain = ancestors(b);
    size_t k = 0;
    while (k < common.size() && k < chain.size() && common[k] == chain[k]) ++k;
    common.resize(k);
  }
  const int root = common.back();
  const bool root_is_bone =
      std::find(bone_nodes.begin(), bone_nodes.end(), root) != bone_nodes.end();

  // Bones first, in Assimp's order (COLLADA: the controller's joint order), then the other
  // mesh-free nodes of the skeleton subtree, depth-first.
  std::vector<int> joints = bone_nodes;
  std::function<void(int)> collect = [&](int n) {
    const bool is_bone = std::find(bone_nodes.begin(), bone_nodes.end(), n) != bone_nodes.end();
    if (!is_bone && ai_nodes[n]->mNumMeshes > 0)
      return;  // a mesh node under the skeleton is not a joint
    if (!is_bone && (n != root || root_is_bone)) joints.push_back(n);
    for (int c : scene.nodes[n].children) collect(c);
  };
  collect(root);

  Skin skin;
  skin.name = scene.nodes[root].name;
  skin.joints = joints;
  skin.skeleton_root = root;
  // Rest world matrices, for joints without a bone.
  std::vector<glm::dmat4> world(scene.nodes.size());
  for (size_t n = 0; n < scene.nodes.size(); ++n) {
    const glm::dmat4 local = rest_matrix(scene.nodes[n].rest);
    world[n] = scene.nodes[n].parent >= 0 ? world[scene.nodes[n].parent] * local : local;
  }
  for (int joint : joints) skin.inverse_bind.push_back(glm::mat4(glm::inverse(world[joint])));
  for (unsigned b = 0; b < mesh.mNumBones; ++b) {
    const size_t j = b;  // bones come first
    const glm::mat4 offset = to_glm(mesh.mBones[b]->mOffsetMatrix);
    if (!finite(offset))
      error(fmt::format("joint '{}' has a non-finite inverse bind matrix",
                        mesh.mBones[b]->mName.C_Str()));
    skin.inverse_bind[j] = offset;
  }

  // Share a skin between meshes bound to the same skeleton with the same inverse binds.
  for (size_t s = 0; s < scene.skins.size(); ++s) {
    const Skin& other = scene.skins[s];
    if (other.joints != skin.joints) continue;
    bool same = true;
    for (size_t j = 0; j < joints.size() && same; ++j)
      for (int c = 0; c < 4 && same; ++c)
        same = glm::all(glm::lessThanEqual(
            glm::abs(other.inverse_bind[j][c] - skin.inverse_bind[j][c]), glm::vec4(1e-6f)));
    if (same) return static_cast<int>(s);
  }
  scene.skins.push_back(std::move(skin));
  return static_cast<int>(scene.skins.size()) - 1;
}

void Importer::import_meshes() {
  for (unsigned m = 0; m < ai.mNumMeshes; ++m) {
    const aiMesh& src = *ai.mMeshes[m];
    if (!(src.mPrimitiveTypes & aiPrimitiveType_TRIANGLE))
      continue;  // points/lines (SortByPType removed them)
    if (mesh_node[m] < 0) {
      diagnostics.warn(fmt::format("{}: mesh {} ('{}') is not placed by any node; skipped", path, m,
                                   src.mName.C_Str()));
      continue;
    }
    Mesh mesh;
    mesh.name = src.mName.length ? src.mName.C_Str() : fmt::format("mesh_{}", m);
    mesh.node = mesh_node[m];
    const unsigned n = src.mNumVertices;
    for (unsigned v = 0; v < n; ++v) {
      const aiVector3D& p = src.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        error(fmt::format("mesh '{}' vertex {} has a non-finite position", mesh.name, v));
        break;
      }
    }
    for (unsigned v = 0; v < n; ++v)
      mesh.positions.emplace_back(src.mVertices[v].x, src.mVertices[v].y, src.mVertices[v].z);
    if (src.mNormals)
      for (unsigned v = 0; v < n; ++v)
        mesh.normals.emplace_back(src.mNormals[v].x, src.mNormals[v].y, src.mNormals[v].z);
    if (src.mTextureCoords[0])
      for (unsigned v = 0; v < n; ++v)
        mesh.uv0.emplace_back(src.mTextureCoords[0][v].x, src.mTextureCoords[0][v].y);
    if (src.mColors[0])
      for (unsigned v = 0; v < n; ++v)
        mesh.colors.emplace_back(src.mColors[0][v].r, src.mColors[0][v].g, src.mColors[0][v].b,
                                 src.mColors[0][v].a);
    for (unsigned f = 0; f < src.mNumFaces; ++f) {
      const aiFace& face = src.mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= n)
          fail(fmt::format("mesh '{}' face {} uses a missing vertex {}", mesh.name, f,
                           face.mIndices[k]));
        mesh.indices.push_back(face.mIndices[k]);
      }
    }

    if (src.mNumBones > 0) {
      mesh.skin = skin_for(src, static_cast<int>(m));
      const Skin& skin = scene.skins[mesh.skin];
      std::vector<std::vector<std::pair<std::uint32_t, float>>> influences(n);
      for (unsigned b = 0; b < src.mNumBones; ++b) {
        const aiBone& bone = *src.mBones[b];
        const int node = node_by_name.at(bone.mName.C_Str());
        const auto joint = static_cast<std::uint32_t>(
            std::find(skin.joints.begin(), skin.joints.end(), node) - skin.joints.begin());
        for (unsigned w = 0; w < bone.mNumWeights; ++w) {
          const aiVertexWeight& vw = bone.mWeights[w];
          if (vw.mVertexId >= n)
            fail(fmt::format("joint '{}' weights vertex {} of mesh '{}', which has {} vertices",
                             bone.mName.C_Str(), vw.mVertexId, mesh.name, n));
          if (!std::isfinite(vw.mWeight) || vw.mWeight < 0.0f) {
            error(fmt::format("joint '{}' has an invalid weight {} on vertex {} of mesh '{}'",
                              bone.mName.C_Str(), vw.mWeight, vw.mVertexId, mesh.name));
            continue;
          }
          influences[vw.mVertexId].emplace_back(joint, vw.mWeight);
        }
      }
      mesh.joints.resize(n);
      mesh.weights.resize(n);
      std::vector<std::uint32_t> vj;
      std::vector<float> vw;
      for (unsigned v = 0; v < n; ++v) {
        vj.clear();
        vw.clear();
        for (const auto& [j, w] : influences[v]) vj.push_back(j), vw.push_back(w);
        pack_influences(vj, vw, mesh.joints[v], mesh.weights[v], scene.report);
      }
    }

    if (src.mMaterialIndex < ai.mNumMaterials) {
      const aiMaterial& material = *ai.mMaterials[src.mMaterialIndex];
      aiString name;
      if (material.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) mesh.material.name = name.C_Str();
      aiColor4D diffuse;
      if (material.Get(AI_MATKEY_BASE_COLOR, diffuse) == AI_SUCCESS ||
          material.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == AI_SUCCESS)
        mesh.material.base_color_factor = glm::vec4(diffuse.r, diffuse.g, diffuse.b, diffuse.a);
      aiString texture;
      if (material.GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS) {
        // A diffuse texture: COLLADA's factor is then the texture's alone (the colour is unused).
        mesh.material.base_color_factor = glm::vec4(1.0f);
        TextureImage image;
        image.uri = texture.C_Str();
        const std::filesystem::path file = std::filesystem::path(path).parent_path() / image.uri;
        std::ifstream in(file, std::ios::binary);
        if (const aiTexture* embedded = ai.GetEmbeddedTexture(texture.C_Str());
            embedded && embedded->mHeight == 0) {
          const auto* bytes = reinterpret_cast<const std::uint8_t*>(embedded->pcData);
          image.encoded.assign(bytes, bytes + embedded->mWidth);
          image.uri.clear();
        } else if (in) {
          image.encoded.assign(std::istreambuf_iterator<char>(in),
                               std::istreambuf_iterator<char>());
        } else {
          diagnostics.warn(fmt::format(
              "{}: texture '{}' could not be read; materials using it get their base colour "
              "factor alone",
              path, image.uri));
        }
        auto existing = std::find_if(
            scene.images.begin(), scene.images.end(),
            [&](const TextureImage& i) { return !image.uri.empty() && i.uri == image.uri; });
        if (existing != scene.images.end()) {
          mesh.material.base_color_texture = static_cast<int>(existing - scene.images.begin());
        } else {
          mesh.material.base_color_texture = static_cast<int>(scene.images.size());
          scene.images.push_back(std::move(image));
        }
      }
    }
    scene.meshes.push_back(std::move(mesh));
  }
}

Extrapolation extrapolation(aiAnimBehaviour behaviour) {
  switch (behaviour) {
    case aiAnimBehaviour_LINEAR:
      return Extrapolation::kLinear;
    case aiAnimBehaviour_REPEAT:
      return Extrapolation::kRepeat;
    // DEFAULT ("the default node transformation") is what Assimp's importers set when the file
    // says nothing, so it follows SPEC.md's rule instead: hold the end keys, like CONSTANT.
    default:
      return Extrapolation::kHold;
  }
}

void Importer::import_clips() {
  for (unsigned a = 0; a < ai.mNumAnimations; ++a) {
    const aiAnimation& src = *ai.mAnimations[a];
    // Assimp documents mTicksPerSecond 0 as "not specified"; its tools then use 25 ticks/s.
    const double ticks_per_second = src.mTicksPerSecond > 0.0 ? src.mTicksPerSecond : 25.0;
    Clip clip;
    clip.name = src.mName.C_Str();
    for (unsigned c = 0; c < src.mNumChannels; ++c) {
      const aiNodeAnim& ch = *src.mChannels[c];
      auto node = node_by_name.find(ch.mNodeName.C_Str());
      if (node == node_by_name.end()) {
        diagnostics.warn(fmt::format("{}: animation '{}' drives '{}', which is not a node; ignored",
                                     path, clip.name, ch.mNodeName.C_Str()));
        continue;
      }
      // One channel per property, each with its own key times; keys at equal times keep the last.
      auto add = [&](ChannelPath path_kind, unsigned count, auto time_of, auto value_of) {
        if (count == 0) return;
        Channel channel;
        channel.node = node->second;
        channel.path = path_kind;
        channel.interpolation = Interpolation::kLinear;
        channel.before = extrapolation(ch.mPreState);
        channel.after = extrapolation(ch.mPostState);
        for (unsigned k = 0; k < count; ++k) {
          const float t = static_cast<float>(time_of(k) / ticks_per_second);
          const glm::vec4 v = value_of(k);
          if (!std::isfinite(t) || !std::isfinite(v.x) || !std::isfinite(v.y) ||
              !std::isfinite(v.z) || !std::isfinite(v.w)) {
            error(fmt::format("animation '{}' has a non-finite key on '{}'", clip.name,
                              ch.mNodeName.C_Str()));
            return;
          }
          if (!channel.times.empty() && t <= channel.times.back()) {
            if (t < channel.times.back())
              fail(fmt::format("animation '{}' keys on '{}' go back in time", clip.name,
                               ch.mNodeName.C_Str()));
            channel.values.back() = v;
            continue;
          }
          channel.times.push_back(t);
          channel.values.push_back(v);
        }
        clip.duration = std::max(clip.duration, channel.times.back());
        clip.channels.push_back(std::move(channel));
      };
      add(
          ChannelPath::kTranslation, ch.mNumPositionKeys,
          [&](unsigned k) { return ch.mPositionKeys[k].mTime; },
          [&](unsigned k) {
            const aiVector3D& v = ch.mPositionKeys[k].mValue;
            return glm::vec4(v.x, v.y, v.z, 0.0f);
          });
      add(
          ChannelPath::kRotation, ch.mNumRotationKeys,
          [&](unsigned k) { return ch.mRotationKeys[k].mTime; },
          [&](unsigned k) {
            const aiQuaternion& q = ch.mRotationKeys[k].mValue;
            return glm::vec4(q.x, q.y, q.z, q.w);
          });
      add(
          ChannelPath::kScale, ch.mNumScalingKeys,
          [&](unsigned k) { return ch.mScalingKeys[k].mTime; },
          [&](unsigned k) {
            const aiVector3D& v = ch.mScalingKeys[k].mValue;
            return glm::vec4(v.x, v.y, v.z, 0.0f);
          });
    }
    scene.clips.push_back(std::move(clip));
  }
}

// Replaces Assimp's decomposed TRS keys of matrix-animated nodes by the file's matrices, after
// measuring how far Assimp's keys are from them (reported by `info`).
void Importer::use_file_matrices(const std::vector<MatrixTrack>& tracks) {
  for (const MatrixTrack& track : tracks) {
    auto node = node_by_name.find(track.node_name);
    if (node == node_by_name.end()) node = node_by_name.find(track.node_id);
    if (node == node_by_name.end() || track.times.empty()) continue;
    for (Clip& clip : scene.clips) {
      std::vector<Channel> trs, others;
      for (Channel& channel : clip.channels)
        (channel.node == node->second ? trs : others).push_back(std::move(channel));
      if (trs.empty()) {
        clip.channels = std::move(others);
        continue;
      }
      // The file track, limited to the time span Assimp gave this clip for the node.
      float begin = trs[0].times.front(), end = trs[0].times.back();
      for (const Channel& c : trs)
        begin = std::min(begin, c.times.front()), end = std::max(end, c.times.back());
      Channel matrix;
      matrix.node = node->second;
      matrix.path = ChannelPath::kMatrix;
      matrix.interpolation = track.step ? Interpolation::kStep : Interpolation::kLinear;
      const float slack = 1e-4f * std::max(1.0f, end);
      for (size_t k = 0; k < track.times.size(); ++k) {
        if (track.times[k] < begin - slack || track.times[k] > end + slack) continue;
        if (!matrix.times.empty() && track.times[k] <= matrix.times.back()) continue;
        matrix.times.push_back(track.times[k]);
        for (int c = 0; c < 4; ++c) matrix.values.push_back(track.matrices[k][c]);
      }
      if (matrix.times.empty()) {
        for (Channel& c : trs) others.push_back(std::move(c));
        clip.channels = std::move(others);
        continue;
      }
      // Assimp's keys, composed back into matrices at the file's key times.
      Clip assimp_keys;
      assimp_keys.channels = trs;
      double worst = 0.0;
      for (size_t k = 0; k < matrix.times.size(); ++k) {
        const glm::dmat4 theirs =
            local_matrix(sample_clip(scene, assimp_keys, matrix.times[k])[node->second]);
        const glm::dmat4 file = sample_matrix_channel(matrix, matrix.times[k]);
        // Per element, relative to the element (absolute below 1): rotation/scale entries and
        // large translations are judged on their own scale.
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r)
            worst = std::max(
                worst, std::abs(file[c][r] - theirs[c][r]) / std::max(1.0, std::abs(file[c][r])));
      }
      ++scene.report.matrix_tracks;
      if (worst > 1e-4) ++scene.report.matrix_tracks_assimp_wrong;
      scene.report.matrix_tracks_assimp_error =
          std::max(scene.report.matrix_tracks_assimp_error, worst);
      clip.duration = std::max(clip.duration, matrix.times.back());
      if (std::optional<std::vector<Channel>> parts = split_matrix_channel(matrix)) {
        for (Channel& part : *parts) others.push_back(std::move(part));
      } else {
        // A shear or projective key has no TRS to interpolate: keep COLLADA's element-wise
        // interpolation for this joint, and say so once.
        const std::string& name = scene.nodes[node->second].name;
        std::vector<std::string>& joints = scene.report.elementwise_matrix_joints;
        if (std::find(joints.begin(), joints.end(), name) == joints.end()) {
          joints.push_back(name);
          diagnostics.warn(fmt::format(
              "{}: joint '{}' has matrix keys that are not translation-rotation-scale (shear or "
              "projection); they are interpolated element by element",
              path, name));
        }
        others.push_back(std::move(matrix));
      }
      clip.channels = std::move(others);
    }
  }
}

}  // namespace

bool is_assimp_extension(const std::string& extension) {
  return !extension.empty() && Assimp::Importer().IsExtensionSupported(extension);
}

Scene import_assimp(const std::string& path, Diagnostics& diagnostics) {
  require_readable_file(path);

  // COLLADA is read once by skinbake too: clear errors for what Assimp lets through, and the
  // file's own matrix keys.
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  std::optional<ColladaFile> collada;
  if (ext == ".dae") collada = read_collada_file(path);

  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_IMPORT_REMOVE_EMPTY_BONES, false);
  const aiScene* ai = importer.ReadFile(path, kPostProcess);
  if (!ai || !ai->mRootNode || (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    std::string reason = importer.GetErrorString();
    if (reason.empty()) reason = "the scene is incomplete";
    reason = reason.substr(0, reason.find('\n'));
    // Assimp 5.2's COLLADA reader fails on files with <morph> controllers (skin_and_morph.dae).
    if (collada && !collada->morph_controllers.empty())
      reason += fmt::format(
          " (the file has morph controller '{}': Assimp 5.2 cannot read COLLADA "
          "morph targets)",
          collada->morph_controllers.front());
    throw InputError(fmt::format("{}: Assimp could not read it: {}", path, reason));
  }
  Importer state{path, *ai, diagnostics, Scene{}, {}, {}, {}};
  state.scene.source = path;
  state.import_nodes();
  state.import_meshes();
  state.import_clips();
  // Assimp cameras sit at their node's origin looking down -Z with +Y up (the defaults COLLADA
  // and FBX exporters produce); a camera with another look-at is not supported. Assimp documents
  // mHorizontalFOV as half the angle, but its COLLADA importer stores COLLADA's full xfov there
  // (simpleBone.dae: xfov 49.13 degrees -> 0.8576 rad), so it is read as the full angle.
  for (unsigned c = 0; c < ai->mNumCameras; ++c) {
    const aiCamera& camera = *ai->mCameras[c];
    auto node = state.node_by_name.find(camera.mName.C_Str());
    if (node == state.node_by_name.end()) continue;
    const double aspect = camera.mAspect > 0 ? camera.mAspect : 1.0;
    const double yfov =
        2.0 * std::atan(std::tan(camera.mHorizontalFOV / 2.0) / aspect) * 180.0 / M_PI;
    state.scene.cameras.push_back(SceneCamera{node->second, static_cast<float>(yfov)});
  }
  if (collada) state.use_file_matrices(collada->matrix_tracks);
  // Morph targets that Assimp imports (aiAnimMesh, e.g. FBX blend shapes) are not applied yet:
  // say so instead of baking silently wrong.
  for (unsigned m = 0; m < ai->mNumMeshes; ++m)
    if (ai->mMeshes[m]->mNumAnimMeshes > 0) {
      diagnostics.warn(fmt::format(
          "{}: mesh {} has {} morph targets (blend shapes) that are not applied: only glTF morph "
          "targets are supported",
          path, m, ai->mMeshes[m]->mNumAnimMeshes));
      break;
    }
  validate_scene(state.scene);
  return std::move(state.scene);
}

}  // namespace skinbake
