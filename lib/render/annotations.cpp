#include "render/annotations.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/json_file.h"
#include "render/passes.h"

namespace skinbake {

namespace {

// The node of the skin joint called `name`, or -1.
int find_joint_node(const Scene& scene, const std::string& name) {
  for (const Skin& skin : scene.skins)
    for (int node : skin.joints)
      if (scene.nodes[node].name == name) return node;
  return -1;
}

// A keypoint mapping file (README "Annotations").
std::vector<Keypoint> read_keypoint_map(const Scene& scene, const std::filesystem::path& path,
                                        std::vector<std::array<int, 2>>& skeleton,
                                        Diagnostics& diagnostics) {
  const nlohmann::json map = read_json_file(path);
  if (!map.is_object() || !map.contains("keypoints") || !map["keypoints"].is_array() ||
      map["keypoints"].empty())
    throw InputError(fmt::format("{}: has no \"keypoints\" list", path.string()));
  std::vector<std::string> prefixes = {""};
  if (map.contains("joint_prefixes")) {
    if (!map["joint_prefixes"].is_array())
      throw InputError(fmt::format("{}: \"joint_prefixes\" is not a list", path.string()));
    prefixes.clear();
    for (const nlohmann::json& p : map["joint_prefixes"]) {
      if (!p.is_string())
        throw InputError(fmt::format("{}: \"joint_prefixes\" holds a non-string", path.string()));
      prefixes.push_back(p.get<std::string>());
    }
  }
  std::vector<Keypoint> keypoints;
  std::vector<std::string> missing;
  for (size_t i = 0; i < map["keypoints"].size(); ++i) {
    const nlohmann::json& entry = map["keypoints"][i];
    if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string() ||
        !entry.contains("joint") || !(entry["joint"].is_string() || entry["joint"].is_null()))
      throw InputError(
          fmt::format("{}: keypoints[{}] is not {{\"name\": ..., \"joint\": "
                      "name or null}}",
                      path.string(), i));
    Keypoint k{-1, entry["name"].get<std::string>()};
    if (entry["joint"].is_string()) {
      for (const std::string& prefix : prefixes)
        if (k.node < 0) k.node = find_joint_node(scene, prefix + entry["joint"].get<std::string>());
      if (k.node < 0) missing.push_back(k.name + " (" + entry["joint"].get<std::string>() + ")");
    }
    keypoints.push_back(k);
  }
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    diagnostics.warn(
        fmt::format("{}: {} has no joint for keypoints {}; they are labelled "
                    "visibility 0",
                    path.string(), scene.source, list));
  }
  if (map.contains("skeleton")) {
    const nlohmann::json& pairs = map["skeleton"];
    const int n = static_cast<int>(keypoints.size());
    for (size_t i = 0; pairs.is_array() && i < pairs.size(); ++i) {
      const nlohmann::json& pair = pairs[i];
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number_integer() ||
          !pair[1].is_number_integer() || pair[0].get<int>() < 1 || pair[0].get<int>() > n ||
          pair[1].get<int>() < 1 || pair[1].get<int>() > n)
        throw InputError(fmt::format("{}: skeleton[{}] is not a pair of keypoint numbers 1..{}",
                                     path.string(), i, n));
      skeleton.push_back({pair[0].get<int>() - 1, pair[1].get<int>() - 1});
    }
    if (!pairs.is_array())
      throw InputError(fmt::format("{}: \"skeleton\" is not a list", path.string()));
  }
  return keypoints;
}

}  // namespace

KeypointSet select_keypoints(const Scene& scene, const std::string& spec,
                             Diagnostics& diagnostics) {
  KeypointSet set;
  std::vector<Keypoint>& keypoints = set.keypoints;
  const bool mapped = !spec.empty() && spec[0] == '@';
  if (mapped) {
    keypoints = read_keypoint_map(scene, spec.substr(1), set.skeleton, diagnostics);
  } else if (spec.empty()) {
    for (int node : pass_joint_nodes(scene))
      keypoints.push_back(Keypoint{node, scene.nodes[node].name});
  } else {
    std::stringstream list(spec);
    for (std::string name; std::getline(list, name, ',');) {
      const int node = find_joint_node(scene, name);
      if (node < 0)
        throw InputError(
            fmt::format("{}: --keypoint-joints: no joint '{}' in any skin", scene.source, name));
      bool listed = false;
      for (const Keypoint& k : keypoints) listed = listed || k.node == node;
      if (!listed) keypoints.push_back(Keypoint{node, name});
    }
  }
  if (keypoints.empty())
    throw InputError(fmt::format("{}: has no joints to annotate (no skin)", scene.source));
  if (!mapped) {
    // Each keypoint joined to its nearest keypoint ancestor: COCO's skeleton pairs.
    std::map<int, int> index_of_node;
    for (size_t i = 0; i < keypoints.size(); ++i)
      index_of_node[keypoints[i].node] = static_cast<int>(i);
    for (size_t i = 0; i < keypoints.size(); ++i)
      for (int n = scene.nodes[keypoints[i].node].parent; n >= 0; n = scene.nodes[n].parent)
        if (auto it = index_of_node.find(n); it != index_of_node.end()) {
          set.skeleton.push_back({it->second, static_cast<int>(i)});
          break;
        }
  }
  return set;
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
    if (k.node < 0) {  // mapped, but this asset has no such joint
      points.push_back({{"name", k.name},
                        {"world", nullptr},
                        {"camera", nullptr},
                        {"pixel", nullptr},
                        {"visibility", 0}});
      continue;
    }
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

CocoWriter::CocoWriter(const KeypointSet& keypoints, const std::string& category) {
  nlohmann::json names = nlohmann::json::array(), skeleton = nlohmann::json::array();
  for (const Keypoint& k : keypoints.keypoints) names.push_back(k.name);
  for (const auto& [a, b] : keypoints.skeleton)
    skeleton.push_back({a + 1, b + 1});  // COCO numbers keypoints from 1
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
