#include "support/weights_rig.h"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "gltf_builder.h"
#include "support/temp_dir.h"

namespace skinbake::test {

std::string write_two_joint_mesh(const std::filesystem::path& path, const std::string& name,
                                 const std::vector<glm::vec3>& positions,
                                 const std::vector<glm::u8vec4>& joints,
                                 const std::vector<glm::vec4>& weights,
                                 const std::vector<std::uint32_t>& indices,
                                 const std::vector<double>& child_rotation) {
  authoring::GltfBuilder b;
  const int root = b.add_node("root");
  const int child = b.add_node("child", root);
  b.model.nodes[child].rotation = child_rotation;
  tinygltf::Skin skin;
  skin.joints = {root, child};
  b.model.skins.push_back(skin);
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = b.add_vec3(positions, true);
  prim.attributes["JOINTS_0"] = b.add_joints_u8(joints);
  prim.attributes["WEIGHTS_0"] = b.add_vec4(weights);
  prim.indices = b.add_indices(indices);
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  b.model.meshes.push_back(mesh);
  const int node = b.add_node(name);
  b.model.nodes[node].mesh = 0;
  b.model.nodes[node].skin = 0;
  b.write(path.string());
  return path.string();
}

std::string write_rig(const std::filesystem::path& path) {
  std::vector<glm::vec3> positions;
  std::vector<glm::u8vec4> joints;
  std::vector<glm::vec4> weights;
  const glm::u8vec4 triangle_joints[4] = {{0, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}, {0, 0, 0, 0}};
  const glm::vec4 triangle_weights[4] = {
      {1, 0, 0, 0}, {0.5f, 0, 0.5f, 0}, {0, 0, 0, 1}, {0.3f, 0, 0, 0}};
  for (int t = 0; t < 4; ++t) {
    for (const glm::vec2& corner :
         {glm::vec2(-0.8f, -0.8f), glm::vec2(0.8f, -0.8f), glm::vec2(0.0f, 0.8f)}) {
      positions.emplace_back(kCentres[t] + corner.x, corner.y, 0.0f);
      joints.push_back(triangle_joints[t]);
      weights.push_back(triangle_weights[t]);
    }
  }
  return write_two_joint_mesh(path, "triangles", positions, joints, weights,
                              {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
}

glm::ivec2 manifest_pixel(const std::filesystem::path& dir, int width, int height, glm::dvec3 p) {
  const nlohmann::json camera = nlohmann::json::parse(read_file(dir / "manifest.json"))["camera"];
  auto vec = [](const nlohmann::json& j) {
    return glm::dvec3(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
  };
  const glm::dmat4 view =
      glm::lookAt(vec(camera["position"]), vec(camera["target"]), vec(camera["up"]));
  const glm::dmat4 projection = glm::perspective(glm::radians(camera["fov_y"].get<double>()),
                                                 double(width) / height, 0.01, 1000.0);
  const glm::dvec4 clip = projection * view * glm::dvec4(p, 1.0);
  return {static_cast<int>((clip.x / clip.w * 0.5 + 0.5) * width),
          static_cast<int>((0.5 - clip.y / clip.w * 0.5) * height)};
}

}  // namespace skinbake::test
