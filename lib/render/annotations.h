// Labels for training data, per rendered frame (README "Annotations"): every keypoint joint's
// world, camera and pixel position with a COCO visibility (2 visible, 1 occluded, 0 outside the
// image), the camera's intrinsics and extrinsics in the OpenCV and OpenGL conventions, the 2D box
// of the visible silhouette and the 3D box of the skinned mesh; and one COCO keypoints file for a
// whole render.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "anim/pose.h"
#include "core/diagnostics.h"
#include "image/image.h"
#include "render/camera.h"
#include "scene/scene.h"

namespace skinbake {

struct Keypoint {
  int node = -1;  // -1: a mapped keypoint this asset has no joint for (always visibility 0)
  std::string name;
};
struct KeypointSet {
  std::vector<Keypoint> keypoints;
  // Pairs of keypoint indices (0-based) that COCO's skeleton joins: the mapping file's, else each
  // keypoint and its nearest ancestor that is a keypoint too.
  std::vector<std::array<int, 2>> skeleton;
};

// The keypoints `spec` names: "a,b,c" (joint names, in that order), "@FILE.json" (a keypoint
// mapping, README "Annotations": named keypoints, each a joint name tried with every
// "joint_prefixes" entry, or null; examples/keypoints/mixamo_coco17.json), or every joint of every
// skin in skin order when empty. Throws InputError naming a joint the scene has not (a mapping's
// missing joints are warnings in `diagnostics` instead) or what is wrong with the file.
KeypointSet select_keypoints(const Scene& scene, const std::string& spec, Diagnostics& diagnostics);

// A pinhole model of `camera` for a width x height image: square pixels, principal point at the
// centre, pixel centres at .5, origin top-left, +y down.
struct PinholeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  glm::dmat4 world_to_opencv{1.0};  // +x right, +y down, +z forward
  glm::dmat4 world_to_opengl{1.0};  // +x right, +y up, -z forward (the view matrix)
  double near = 0, far = 0;
  // Pixel position and camera-space (OpenCV) position of a world point.
  glm::dvec2 project(const glm::dvec3& world, glm::dvec3* in_camera = nullptr) const;
  nlohmann::json to_json() const;
};
PinholeCamera pinhole(const Camera& camera, int width, int height);

// One frame's annotations. `image` is the rendered frame (alpha: coverage; depth: camera-space
// z, 0 where empty); a keypoint is occluded when the surface at its pixel is nearer than it by
// more than `epsilon` metres. `mesh_box`: the skinned mesh's world bounds at this frame.
nlohmann::json annotate_frame(int frame, double time, const Scene& scene, const Pose& pose,
                              const std::vector<Keypoint>& keypoints, const PinholeCamera& camera,
                              const Image& image, double epsilon, const Bounds& mesh_box);

// Gathers frames' annotations into one COCO keypoints file (images, annotations, categories).
class CocoWriter {
 public:
  CocoWriter(const KeypointSet& keypoints, const std::string& category);
  // `file_name`: the frame's image, as COCO's images[].file_name.
  void add(const nlohmann::json& frame_annotations, const std::string& file_name);
  const nlohmann::json& json() const { return coco_; }

 private:
  nlohmann::json coco_;
};

}  // namespace skinbake
