// Precision of the GPU path against an independent float64 evaluation of a real asset: the glTF
// is read here with tinygltf alone (no skinbake importer, sampler or pose code), its nodes kept in
// double as the JSON has them, its keys sampled and its skin evaluated in double; then every frame
// of GpuSkinner must be within 2e-6 of the frame's bounding-box diagonal. Only what BrainStem
// uses is supported (LINEAR keys, float accessors, unsigned-short joints): anything else fails.
#include <functional>

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "anim/frame_range.h"
#include "gl/gl_context.h"
#include "import/load_scene.h"
#include "skin/gpu_skinner.h"
#include "support/checked_frames.h"
#include "support/test_paths.h"

namespace skinbake {
namespace {

// Element e, component c of an accessor, as double.
struct AccessorView {
  const tinygltf::Model& model;
  const tinygltf::Accessor& a;
  const unsigned char* base;
  size_t stride;
  AccessorView(const tinygltf::Model& m, int index) : model(m), a(m.accessors.at(index)) {
    const tinygltf::BufferView& view = m.bufferViews.at(a.bufferView);
    base = m.buffers.at(view.buffer).data.data() + view.byteOffset + a.byteOffset;
    stride = a.ByteStride(view);
    if (a.sparse.isSparse) throw std::runtime_error("sparse accessor");
  }
  double get(size_t e, int c) const {
    const unsigned char* p = base + e * stride;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return reinterpret_cast<const float*>(p)[c];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return reinterpret_cast<const std::uint16_t*>(p)[c];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return p[c];
    }
    throw std::runtime_error("unsupported component type");
  }
};

struct Reference {
  tinygltf::Model model;
  std::vector<int> order;  // glTF nodes depth-first from the default scene (the cache order)
  std::vector<int> parent;

  explicit Reference(const std::string& path) {
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    if (!loader.LoadBinaryFromFile(&model, &err, &warn, path)) throw std::runtime_error(err);
    parent.assign(model.nodes.size(), -1);
    std::function<void(int)> visit = [&](int n) {
      order.push_back(n);
      for (int c : model.nodes[n].children) parent[c] = n, visit(c);
    };
    for (int root : model.scenes[std::max(model.defaultScene, 0)].nodes) visit(root);
  }

  // Local matrices of every node at time t of animation 0.
  std::vector<glm::dmat4> locals(double t) const {
    std::vector<glm::dvec3> translation(model.nodes.size(), glm::dvec3(0.0)),
        scale(model.nodes.size(), glm::dvec3(1.0));
    std::vector<glm::dquat> rotation(model.nodes.size(), glm::dquat(1, 0, 0, 0));
    std::vector<bool> matrix(model.nodes.size(), false);
    for (size_t n = 0; n < model.nodes.size(); ++n) {
      const tinygltf::Node& node = model.nodes[n];
      if (node.matrix.size() == 16) matrix[n] = true;
      if (node.translation.size() == 3)
        translation[n] = {node.translation[0], node.translation[1], node.translation[2]};
      if (node.rotation.size() == 4)
        rotation[n] = glm::normalize(
            glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
      if (node.scale.size() == 3) scale[n] = {node.scale[0], node.scale[1], node.scale[2]};
    }
    for (const tinygltf::AnimationChannel& ch : model.animations.at(0).channels) {
      const tinygltf::AnimationSampler& s = model.animations[0].samplers[ch.sampler];
      if (s.interpolation != "LINEAR") throw std::runtime_error("only LINEAR keys");
      const AccessorView in(model, s.input), out(model, s.output);
      size_t k = 0;
      while (k + 1 < in.a.count && in.get(k + 1, 0) <= t) ++k;
      const size_t k1 = std::min(k + 1, in.a.count - 1);
      const double t0 = in.get(k, 0), t1 = in.get(k1, 0);
      const double u = (k1 == k || t <= t0) ? 0.0 : std::min(1.0, (t - t0) / (t1 - t0));
      matrix[ch.target_node] = false;
      if (ch.target_path == "rotation") {
        glm::dquat a(out.get(k, 3), out.get(k, 0), out.get(k, 1), out.get(k, 2));
        glm::dquat b(out.get(k1, 3), out.get(k1, 0), out.get(k1, 1), out.get(k1, 2));
        if (glm::dot(a, b) < 0) b = -b;
        rotation[ch.target_node] =
            glm::normalize(glm::slerp(glm::normalize(a), glm::normalize(b), u));
      } else {
        glm::dvec3 v;
        for (int c = 0; c < 3; ++c) v[c] = (1 - u) * out.get(k, c) + u * out.get(k1, c);
        (ch.target_path == "translation" ? translation : scale)[ch.target_node] = v;
      }
    }
    std::vector<glm::dmat4> out(model.nodes.size());
    for (size_t n = 0; n < model.nodes.size(); ++n) {
      if (matrix[n]) {
        out[n] = glm::make_mat4(model.nodes[n].matrix.data());
        continue;
      }
      glm::dmat4 m = glm::mat4_cast(rotation[n]);
      for (int c = 0; c < 3; ++c) m[c] *= scale[n][c];
      m[3] = glm::dvec4(translation[n], 1.0);
      out[n] = m;
    }
    return out;
  }

  // Skinned positions of every skinned primitive, in cache order, at time t.
  std::vector<glm::dvec3> skinned(double t) const {
    const std::vector<glm::dmat4> local = locals(t);
    std::vector<glm::dmat4> world(model.nodes.size());
    for (int n : order) world[n] = parent[n] >= 0 ? world[parent[n]] * local[n] : local[n];
    std::vector<glm::dvec3> out;
    for (int n : order) {
      const tinygltf::Node& node = model.nodes[n];
      if (node.mesh < 0 || node.skin < 0) continue;
      const tinygltf::Skin& skin = model.skins[node.skin];
      const AccessorView ibm(model, skin.inverseBindMatrices);
      std::vector<glm::dmat4> joint(skin.joints.size());
      for (size_t j = 0; j < skin.joints.size(); ++j) {
        glm::dmat4 inverse_bind;
        for (int i = 0; i < 16; ++i) glm::value_ptr(inverse_bind)[i] = ibm.get(j, i);
        joint[j] = world[skin.joints[j]] * inverse_bind;
      }
      for (const tinygltf::Primitive& prim : model.meshes[node.mesh].primitives) {
        const AccessorView p(model, prim.attributes.at("POSITION")),
            js(model, prim.attributes.at("JOINTS_0")), ws(model, prim.attributes.at("WEIGHTS_0"));
        for (size_t v = 0; v < p.a.count; ++v) {
          const glm::dvec4 rest(p.get(v, 0), p.get(v, 1), p.get(v, 2), 1.0);
          double total = 0.0;
          glm::dvec4 sum(0.0);
          for (int i = 0; i < 4; ++i) {
            const double w = ws.get(v, i);
            total += w;
            if (w != 0.0) sum += w * (joint[static_cast<size_t>(js.get(v, i))] * rest);
          }
          out.push_back(total > 0 ? glm::dvec3(sum) / total : glm::dvec3(rest));
        }
      }
    }
    return out;
  }
};

TEST(SkinPrecision, GpuBrainStemIsWithinTwoMillionthsOfAFloat64Evaluation) {
  SKIP_WITHOUT_SHARED_ASSETS();
  const std::string path = (test::shared_assets() / "gltf/BrainStem/BrainStem.glb").string();
  const Reference reference(path);
  Diagnostics diagnostics;
  const Scene scene = load_scene(path, diagnostics);
  std::vector<int> meshes;
  for (size_t m = 0; m < scene.meshes.size(); ++m)
    if (scene.meshes[m].skinned()) meshes.push_back(static_cast<int>(m));
  const auto context = create_gl_context(GlOptions{GlBackend::kEgl, -1});
  GpuSkinner gpu(scene, meshes);
  const FrameRange range = frame_range(scene.clips.at(0).duration, 30.0, "");
  double worst = 0.0;
  std::vector<glm::vec3> positions, normals;
  for (int frame : test::checked_frames(range)) {
    gpu.submit(sample_clip(scene, scene.clips[0], range.time(frame)));
    gpu.retrieve(positions, normals);
    const std::vector<glm::dvec3> expected = reference.skinned(range.time(frame));
    ASSERT_EQ(expected.size(), positions.size());
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::dvec3& p : expected) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diagonal = glm::length(hi - lo);
    for (size_t v = 0; v < expected.size(); ++v)
      worst = std::max(worst, glm::length(glm::dvec3(positions[v]) - expected[v]) / diagonal);
  }
  RecordProperty("worst_over_diagonal", std::to_string(worst));
  std::printf("worst GPU distance from the float64 evaluation: %.3g of the diagonal\n", worst);
  EXPECT_LE(worst, 2e-6);
}

}  // namespace
}  // namespace skinbake
