#include "render/annotations.h"

#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"

namespace skinbake {

std::vector<Keypoint> select_keypoints(const Scene& scene, const std::string& names) {
  std::vector<Keypoint> keypoints;
  std::map<int, int> index_of_node;
  auto add = [&](int node) {
    if (index_of_node.count(node)) return;
    index_of_node[node] = static_cast<int>(keypoints.size());
    keypoints.push_back(Keypoint{node, scene.nodes[node].name, -1});
  };
  if (names.empty()) {
    for (const Skin& skin : scene.skins)
      for (int node : skin.joints) add(node);
  } else {
    std::stringstream list(names);
    for (std::string name; std::getline(list, name, ',');) {
      int found = -1;
      for (const Skin& skin : scene.skins)
        for (int node : skin.joints)
          if (found < 0 && scene.nodes[node].name == name) found = node;
      if (found < 0)
        throw InputError(
            fmt::format("{}: --keypoint-joints: no joint '{}' in any skin", scene.source, name));
      add(found);
    }
  }
  if (keypoints.empty())
    throw InputError(fmt::format("{}: has no joints to annotate (no skin)", scene.source));
  // Each keypoint's nearest keypoint ancestor: COCO's skeleton pairs.
  for (Keypoint& k : keypoints)
    for (int n = scene.nodes[k.node].parent; n >= 0; n = scene.nodes[n].parent)
      if (auto it = index_of_node.find(n); it != index_of_node.end()) {
        k.parent = it->second;
        break;
      }
  return keypoints;
}

PinholeCamera pinhole(const Camera& camera, int width, int height) {
  PinholeCamera p;
  p.width = width;
  p.height = height;
  // glm::perspective with a vertical field of view: the same focal length in both directions.
  p.fy = height * 0.5 / std::tan(glm::radians(camera.fov_y) * 0.5);
  p.fx = p.fy;
  p.cx = width * 0.5;
  p.cy = height * 0.5;
  p.world_to_opengl = camera.view();
  glm::dmat4 flip(1.0);
  flip[1][1] = -1.0;
  flip[2][2] = -1.0;
  p.world_to_opencv = flip * p.world_to_opengl;
  p.near = camera.near;
  p.far = camera.far;
  return p;
}

glm::dvec2 PinholeCamera::project(const glm::dvec3& world, glm::dvec3* in_camera) const {
  const glm::dvec3 c = glm::dvec3(world_to_opencv * glm::dvec4(world, 1.0));
  if (in_camera) *in_camera = c;
  return glm::dvec2(fx * c.x / c.z + cx, fy * c.y / c.z + cy);
}

namespace {

nlohmann::json rt_json(const glm::dmat4& m) {
  nlohmann::json r = nlohmann::json::array();
  for (int row = 0; row < 3; ++row) r.push_back({m[0][row], m[1][row], m[2][row]});
  return {{"R", r}, {"t", {m[3][0], m[3][1], m[3][2]}}};
}

nlohmann::json vec(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

}  // namespace

nlohmann::json PinholeCamera::to_json() const {
  return {{"K", {{fx, 0.0, cx}, {0.0, fy, cy}, {0.0, 0.0, 1.0}}},
          {"fx", fx},
          {"fy", fy},
          {"cx", cx},
          {"cy", cy},
          {"width", width},
          {"height", height},
          {"world_to_camera_opencv", rt_json(world_to_opencv)},
          {"world_to_camera_opengl", rt_json(world_to_opengl)},
          {"near", near},
          {"far", far}};
}

nlohmann::json annotate_frame(int frame, double time, const Scene& scene, const Pose& pose,
                              const std::vector<Keypoint>& keypoints, const PinholeCamera& camera,
                              const Image& image, double epsilon, const Bounds& mesh_box) {
  const std::vector<glm::dmat4> globals = global_matrices(scene, pose);
  nlohmann::json points = nlohmann::json::array();
  for (const Keypoint& k : keypoints) {
    const glm::dvec3 world = glm::dvec3(globals[k.node][3]);
    glm::dvec3 c;
    const glm::dvec2 pixel = camera.project(world, &c);
    int visibility = 0;
    if (c.z > camera.near && pixel.x >= 0 && pixel.y >= 0 && pixel.x < camera.width &&
        pixel.y < camera.height) {
      const size_t at = static_cast<size_t>(std::floor(pixel.y)) * camera.width +
                        static_cast<size_t>(std::floor(pixel.x));
      const float surface = image.depth.empty() ? 0.0f : image.depth[at];
      visibility = surface > 0.0f && surface < c.z - epsilon ? 1 : 2;
    }
    points.push_back({{"name", k.name},
                      {"world", vec(world)},
                      {"camera", vec(c)},
                      {"pixel", {pixel.x, pixel.y}},
                      {"visibility", visibility}});
  }
  // The visible silhouette: pixels with coverage.
  int x0 = camera.width, y0 = camera.height, x1 = -1, y1 = -1;
  long area = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!image.depth.empty() && image.depth[static_cast<size_t>(y) * image.width + x] > 0.0f) {
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
        ++area;
      }
  nlohmann::json box2d =
      area ? nlohmann::json{x0, y0, x1 - x0 + 1, y1 - y0 + 1} : nlohmann::json(nullptr);
  return {{"frame", frame},
          {"time", time},
          {"camera", camera.to_json()},
          {"keypoints", points},
          {"occlusion_epsilon", epsilon},
          {"bbox_2d", box2d},  // [x, y, width, height] in pixels, COCO's convention
          {"silhouette_area", area},
          {"bbox_3d", {{"min", vec(mesh_box.lo)}, {"max", vec(mesh_box.hi)}}}};
}

CocoWriter::CocoWriter(const std::vector<Keypoint>& keypoints, const std::string& category) {
  nlohmann::json names = nlohmann::json::array(), skeleton = nlohmann::json::array();
  for (size_t i = 0; i < keypoints.size(); ++i) {
    names.push_back(keypoints[i].name);
    if (keypoints[i].parent >= 0)  // COCO numbers keypoints from 1
      skeleton.push_back({keypoints[i].parent + 1, static_cast<int>(i) + 1});
  }
  coco_ = {{"info", {{"description", "skinbake render --annotations"}}},
           {"images", nlohmann::json::array()},
           {"annotations", nlohmann::json::array()},
           {"categories",
            {{{"id", 1},
              {"name", category},
              {"supercategory", "character"},
              {"keypoints", names},
              {"skeleton", skeleton}}}}};
}

void CocoWriter::add(const nlohmann::json& frame, const std::string& file_name) {
  const int id = static_cast<int>(coco_["images"].size()) + 1;
  const nlohmann::json& camera = frame["camera"];
  coco_["images"].push_back({{"id", id},
                             {"file_name", file_name},
                             {"width", camera["width"]},
                             {"height", camera["height"]},
                             {"frame", frame["frame"]}});
  nlohmann::json triples = nlohmann::json::array();
  int labelled = 0;
  for (const nlohmann::json& k : frame["keypoints"]) {
    const int v = k["visibility"];
    // COCO: an unlabelled keypoint (v = 0) is (0, 0, 0).
    triples.push_back(v ? k["pixel"][0].get<double>() : 0.0);
    triples.push_back(v ? k["pixel"][1].get<double>() : 0.0);
    triples.push_back(v);
    labelled += v > 0;
  }
  if (frame["bbox_2d"].is_null()) return;  // nothing on screen: an image without annotation
  coco_["annotations"].push_back({{"id", id},
                                  {"image_id", id},
                                  {"category_id", 1},
                                  {"bbox", frame["bbox_2d"]},
                                  {"area", frame["silhouette_area"]},
                                  {"iscrowd", 0},
                                  {"keypoints", triples},
                                  {"num_keypoints", labelled}});
}

}  // namespace skinbake
