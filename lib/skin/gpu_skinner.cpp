#include "skin/gpu_skinner.h"

#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "anim/dual_quaternion.h"
#include "anim/pose.h"
#include "core/error.h"
#include "gl/gl_context.h"
#include "gl/shader_source.h"
#include "skin/morph.h"
#include "skin/skin_weights.h"

namespace skinbake {
namespace {

enum Attribute : GLuint { kPosition = 0, kNormal, kJoints0, kJoints1, kWeights0, kWeights1 };

template <typename T>
gl::Buffer upload(const std::vector<T>& data) {
  gl::Buffer buffer = gl::make_buffer();
  glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(),
               GL_STATIC_DRAW);
  return buffer;
}

gl::Program link_bake_program() {
  const gl::Shader vertex =
      gl::compile_shader(GL_VERTEX_SHADER, shader_source("bake_skin.vert"), "bake_skin.vert");
  return gl::link_program(
      {&vertex},
      [](GLuint program) {
        const std::pair<GLuint, const char*> attributes[] = {
            {kPosition, "a_position"}, {kNormal, "a_normal"},     {kJoints0, "a_joints0"},
            {kJoints1, "a_joints1"},   {kWeights0, "a_weights0"}, {kWeights1, "a_weights1"}};
        for (const auto& [location, name] : attributes)
          glBindAttribLocation(program, location, name);
        const char* varyings[] = {"v_position", "v_normal"};
        glTransformFeedbackVaryings(program, 2, varyings, GL_SEPARATE_ATTRIBS);
      },
      "bake_skin");
}

void append_columns(std::vector<float>& texels, const glm::dmat3& m) {
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) texels.push_back(static_cast<float>(m[c][r]));
    texels.push_back(0.0f);
  }
}

// Appends one joint's 7 texels (shaders/skinning.glsl). Linear: the skin matrix's columns, then
// its normal matrix's columns. Dual quaternion: the real and dual parts, then the stretch.
void append_joint(std::vector<float>& texels, const glm::dmat4& skin, SkinningMethod method) {
  if (method == SkinningMethod::kDualQuaternion) {
    const DqJoint joint = dq_joint(skin);
    for (const glm::dquat& q : {joint.rigid.real, joint.rigid.dual})
      for (double v : {q.x, q.y, q.z, q.w}) texels.push_back(static_cast<float>(v));
    append_columns(texels, joint.stretch);
    texels.insert(texels.end(), 8, 0.0f);  // 5 texels used: pad to the shared 7
    return;
  }
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) texels.push_back(static_cast<float>(skin[c][r]));
  append_columns(texels, glm::transpose(glm::inverse(glm::dmat3(skin))));
}

// A mesh's morph deltas as the shader reads them: per target, per vertex, position then normal.
std::vector<glm::vec4> morph_texels(const Mesh& mesh) {
  const size_t n = mesh.positions.size();
  std::vector<glm::vec4> texels(mesh.targets.size() * n * 2, glm::vec4(0.0f));
  for (size_t t = 0; t < mesh.targets.size(); ++t) {
    const MorphTarget& target = mesh.targets[t];
    for (size_t v = 0; v < target.position_deltas.size(); ++v)
      texels[(t * n + v) * 2] = glm::vec4(target.position_deltas[v], 0.0f);
    for (size_t v = 0; v < target.normal_deltas.size(); ++v)
      texels[(t * n + v) * 2 + 1] = glm::vec4(target.normal_deltas[v], 0.0f);
  }
  return texels;
}

}  // namespace

GpuSkinner::GpuSkinner(const Scene& scene, std::vector<int> meshes, SkinningMethod method)
    : scene_(scene), method_(method) {
  program_ = link_bake_program();
  joint_base_uniform_ = glGetUniformLocation(program_.id(), "u_joint_base");
  morph_first_uniform_ = glGetUniformLocation(program_.id(), "u_morph_first");
  morph_count_uniform_ = glGetUniformLocation(program_.id(), "u_morph_count");
  morph_vertices_uniform_ = glGetUniformLocation(program_.id(), "u_morph_vertices");
  glUseProgram(program_.id());
  glUniform1i(glGetUniformLocation(program_.id(), "u_joints"), 0);
  glUniform1i(glGetUniformLocation(program_.id(), "u_morph_deltas"), 1);
  glUniform1i(glGetUniformLocation(program_.id(), "u_skinning"),
              method == SkinningMethod::kDualQuaternion ? 1 : 0);
  GLint max_texels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);

  // Palette layout: every skin a selected mesh uses, then one entry per rigid mesh.
  skin_base_.assign(scene.skins.size(), -1);
  for (int m : meshes) {
    const Mesh& mesh = scene.meshes.at(m);
    if (mesh.skinned() && skin_base_[mesh.skin] < 0) {
      skin_base_[mesh.skin] = palette_size_;
      palette_size_ += static_cast<int>(scene.skins[mesh.skin].joints.size());
    }
  }
  for (int m : meshes) {
    const Mesh& mesh = scene.meshes[m];
    MeshBuffers b;
    b.mesh = m;
    b.first_vertex = total_vertices_;
    b.vertices = mesh.positions.size();
    b.has_normals = !mesh.normals.empty();
    total_vertices_ += b.vertices;
    std::vector<glm::u16vec4> j0(b.vertices, glm::u16vec4(0)), j1(b.vertices, glm::u16vec4(0));
    std::vector<glm::vec4> w0(b.vertices, glm::vec4(1, 0, 0, 0)), w1(b.vertices, glm::vec4(0));
    if (mesh.skinned()) {
      b.joint_base = skin_base_[mesh.skin];
      const NormalizedWeights weights =
          normalize_weights(mesh);  // the same normalization as the CPU
      for (size_t v = 0; v < b.vertices; ++v) {
        const auto& j = mesh.joints[v];
        const auto& w = weights.weights[v];
        j0[v] = {j[0], j[1], j[2], j[3]};
        j1[v] = {j[4], j[5], j[6], j[7]};
        w0[v] = {w[0], w[1], w[2], w[3]};
        w1[v] = {w[4], w[5], w[6], w[7]};
      }
    } else {
      b.joint_base = palette_size_++;  // its node's world matrix, weight 1
    }
    b.vao = gl::make_vertex_array();
    glBindVertexArray(b.vao.id());
    b.positions = upload(mesh.positions);
    glVertexAttribPointer(kPosition, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(kPosition);
    if (b.has_normals) {
      b.normals = upload(mesh.normals);
      glVertexAttribPointer(kNormal, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(kNormal);
    }
    std::vector<glm::u16vec4> joints(2 * b.vertices);
    std::vector<glm::vec4> weights(2 * b.vertices);
    for (size_t v = 0; v < b.vertices; ++v) joints[2 * v] = j0[v], joints[2 * v + 1] = j1[v];
    for (size_t v = 0; v < b.vertices; ++v) weights[2 * v] = w0[v], weights[2 * v + 1] = w1[v];
    b.joints = upload(joints);
    glVertexAttribIPointer(kJoints0, 4, GL_UNSIGNED_SHORT, 16, nullptr);
    glVertexAttribIPointer(kJoints1, 4, GL_UNSIGNED_SHORT, 16, reinterpret_cast<const void*>(8));
    glEnableVertexAttribArray(kJoints0);
    glEnableVertexAttribArray(kJoints1);
    b.weights = upload(weights);
    glVertexAttribPointer(kWeights0, 4, GL_FLOAT, GL_FALSE, 32, nullptr);
    glVertexAttribPointer(kWeights1, 4, GL_FLOAT, GL_FALSE, 32, reinterpret_cast<const void*>(16));
    glEnableVertexAttribArray(kWeights0);
    glEnableVertexAttribArray(kWeights1);
    if (!mesh.targets.empty()) {
      const std::vector<glm::vec4> deltas = morph_texels(mesh);
      if (deltas.size() > static_cast<size_t>(max_texels))
        throw InputError(fmt::format(
            "{}: mesh '{}' has {} morph targets of {} vertices, more than this GL's buffer "
            "textures hold ({} texels)",
            scene.source, mesh.name, mesh.targets.size(), b.vertices, max_texels));
      b.morph_deltas = gl::make_buffer();
      glBindBuffer(GL_TEXTURE_BUFFER, b.morph_deltas.id());
      glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(deltas.size() * sizeof(glm::vec4)),
                   deltas.data(), GL_STATIC_DRAW);
      b.morph_texture = gl::make_texture();
      glBindTexture(GL_TEXTURE_BUFFER, b.morph_texture.id());
      glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, b.morph_deltas.id());
    }
    meshes_.push_back(std::move(b));
  }
  glBindVertexArray(0);

  // Per frame: the palette, then every target of every mesh at most (the active lists).
  size_t palette_texels = static_cast<size_t>(palette_size_) * 7;
  for (int m : meshes) palette_texels += scene.meshes[m].targets.size();
  for (Slot& slot : slots_) {
    slot.joint_data = gl::make_buffer();
    glBindBuffer(GL_TEXTURE_BUFFER, slot.joint_data.id());
    glBufferData(GL_TEXTURE_BUFFER,
                 static_cast<GLsizeiptr>(std::max<size_t>(palette_texels, 1) * 16), nullptr,
                 GL_STREAM_DRAW);
    slot.joint_texture = gl::make_texture();
    glBindTexture(GL_TEXTURE_BUFFER, slot.joint_texture.id());
    glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, slot.joint_data.id());
    for (gl::Buffer* out : {&slot.out_positions, &slot.out_normals}) {
      *out = gl::make_buffer();
      glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, out->id());
      glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER,
                   static_cast<GLsizeiptr>(std::max<size_t>(total_vertices_, 1) * 12), nullptr,
                   GL_STREAM_READ);
    }
  }
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  colour_ = gl::Renderbuffer(id);
  glBindRenderbuffer(GL_RENDERBUFFER, id);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 1, 1);
  glGenFramebuffers(1, &id);
  framebuffer_ = gl::Framebuffer(id);
  glBindFramebuffer(GL_FRAMEBUFFER, id);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_.id());
  SKINBAKE_GL_CHECK("setting up GPU skinning");
}

void GpuSkinner::submit(const Pose& pose) {
  if (in_flight_ == kFramesInFlight)
    throw std::logic_error("GpuSkinner::submit with every slot in flight");
  Slot& slot = slots_[next_slot_];

  // The palette, in double on the CPU (the same matrices the CPU reference uses).
  const std::vector<glm::dmat4> globals = global_matrices(scene_, pose);
  texels_.clear();
  for (size_t s = 0; s < scene_.skins.size(); ++s) {
    if (skin_base_[s] < 0) continue;
    for (const glm::dmat4& m : skin_matrices(scene_.skins[s], globals))
      append_joint(texels_, m, method_);
  }
  for (const MeshBuffers& b : meshes_) {
    const Mesh& mesh = scene_.meshes[b.mesh];
    if (!mesh.skinned())
      append_joint(texels_, mesh.node >= 0 ? globals[mesh.node] : glm::dmat4(1.0), method_);
  }
  // The targets with a non-zero weight, per mesh: (index, weight) texels after the palette.
  morph_lists_.clear();
  for (const MeshBuffers& b : meshes_) {
    const Mesh& mesh = scene_.meshes[b.mesh];
    const int first = static_cast<int>(texels_.size() / 4);
    const std::vector<double> weights = mesh_morph_weights(mesh, pose);
    for (size_t t = 0; t < weights.size(); ++t)
      if (weights[t] != 0.0)
        texels_.insert(texels_.end(),
                       {static_cast<float>(t), static_cast<float>(weights[t]), 0.0f, 0.0f});
    morph_lists_.emplace_back(first, static_cast<int>(texels_.size() / 4) - first);
  }
  glBindBuffer(GL_TEXTURE_BUFFER, slot.joint_data.id());
  glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(texels_.size() * sizeof(float)),
                  texels_.data());

  glUseProgram(program_.id());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, slot.joint_texture.id());
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_.id());
  glEnable(GL_RASTERIZER_DISCARD);
  for (size_t i = 0; i < meshes_.size(); ++i) {
    const MeshBuffers& b = meshes_[i];
    if (b.vertices == 0) continue;
    glUniform1i(joint_base_uniform_, b.joint_base);
    glUniform1i(morph_first_uniform_, morph_lists_[i].first);
    glUniform1i(morph_count_uniform_, morph_lists_[i].second);
    glUniform1i(morph_vertices_uniform_, static_cast<GLint>(b.vertices));
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_BUFFER, b.morph_texture.id());
    glActiveTexture(GL_TEXTURE0);
    glBindVertexArray(b.vao.id());
    if (!b.has_normals) glVertexAttrib3f(kNormal, 0.0f, 0.0f, 0.0f);
    const auto offset = static_cast<GLintptr>(b.first_vertex * 12),
               size = static_cast<GLsizeiptr>(b.vertices * 12);
    glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 0, slot.out_positions.id(), offset, size);
    glBindBufferRange(GL_TRANSFORM_FEEDBACK_BUFFER, 1, slot.out_normals.id(), offset, size);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(b.vertices));
    glEndTransformFeedback();
  }
  glDisable(GL_RASTERIZER_DISCARD);
  glBindVertexArray(0);
  slot.done.insert();
  glFlush();  // start the GPU now; retrieve() waits on the fence
  SKINBAKE_GL_CHECK("GPU skinning");
  next_slot_ = (next_slot_ + 1) % kFramesInFlight;
  ++in_flight_;
}

GpuSkinner::Output GpuSkinner::oldest_output() const {
  if (in_flight_ == 0) throw std::logic_error("GpuSkinner::oldest_output with nothing in flight");
  const Slot& slot = slots_[(next_slot_ + kFramesInFlight - in_flight_) % kFramesInFlight];
  return Output{slot.out_positions.id(), slot.out_normals.id()};
}

void GpuSkinner::discard() {
  if (in_flight_ == 0) throw std::logic_error("GpuSkinner::discard with nothing in flight");
  --in_flight_;  // later GL commands are ordered after the skinning: no wait needed
}

std::vector<size_t> GpuSkinner::first_vertices() const {
  std::vector<size_t> firsts;
  for (const MeshBuffers& b : meshes_) firsts.push_back(b.first_vertex);
  return firsts;
}

void GpuSkinner::retrieve(std::vector<glm::vec3>& positions, std::vector<glm::vec3>& normals) {
  if (in_flight_ == 0) throw std::logic_error("GpuSkinner::retrieve with nothing in flight");
  Slot& slot = slots_[(next_slot_ + kFramesInFlight - in_flight_) % kFramesInFlight];
  slot.done.wait();
  positions.resize(total_vertices_);
  normals.resize(total_vertices_);
  const auto bytes = static_cast<GLsizeiptr>(total_vertices_ * 12);
  if (bytes > 0) {
    glBindBuffer(GL_COPY_READ_BUFFER, slot.out_positions.id());
    glGetBufferSubData(GL_COPY_READ_BUFFER, 0, bytes, positions.data());
    glBindBuffer(GL_COPY_READ_BUFFER, slot.out_normals.id());
    glGetBufferSubData(GL_COPY_READ_BUFFER, 0, bytes, normals.data());
  }
  SKINBAKE_GL_CHECK("reading skinned vertices back");
  --in_flight_;
}

}  // namespace skinbake
