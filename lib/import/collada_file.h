// What skinbake reads from a COLLADA file itself, beside Assimp:
// - checks that Assimp lets through or reports vaguely (array counts, accessor ranges, skin and
//   controller references), so that bad files get a clear one-line error;
// - matrix animation keys. Blender and Mixamo animate joints with sampled 4x4 <matrix> channels;
//   Assimp turns them into decomposed TRS keys, which cannot hold every matrix (shear, mirrors)
//   and interpolate differently from COLLADA, whose LINEAR sampler interpolates each matrix
//   element. The Assimp importer checks Assimp's keys against these tracks and uses the tracks.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace skinbake {

struct MatrixTrack {
  std::string node_id;              // COLLADA node id (the channel target's first part)
  std::string node_name;            // the node's name attribute, or its id when it has none
  std::vector<float> times;         // seconds, as in the file
  std::vector<glm::mat4> matrices;  // local transform per key, column-major (COLLADA stores rows)
  bool step = false;                // the sampler's interpolation is STEP
};

struct ColladaFile {
  // Every <channel> in <library_animations> (nested <animation>s included) whose target is the
  // only <matrix> of a node's transform.
  std::vector<MatrixTrack> matrix_tracks;
  // Ids of <morph> controllers: Assimp 5.2 does not turn them into morph targets (see README).
  std::vector<std::string> morph_controllers;
};

// Parses and checks a .dae. Throws InputError naming the file and the problem: malformed XML,
// an array whose count disagrees with its contents, an accessor reaching past its array, a skin
// or controller instance referring to something missing.
ColladaFile read_collada_file(const std::string& path);

}  // namespace skinbake
