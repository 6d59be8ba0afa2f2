// COLLADA matrix keys as glTF-style TRS channels (SPEC.md "COLLADA matrix keys"): each 4x4 key is
// decomposed (anim/polar_decomposition.h) and the parts are interpolated as glTF does, linear
// translation and scale and shortest-arc slerp of the rotation, which keeps a joint rigid
// between keys. Element-wise matrix interpolation, which COLLADA's LINEAR sampler literally
// describes, shrinks meshes between sparse keys; three.js, Blender and Assimp's consumers all
// decompose, so skinbake does too.
#pragma once

#include <optional>
#include <vector>

#include "scene/scene.h"

namespace skinbake {

// The translation, rotation and scale channels (in that order) equivalent to a kMatrix channel
// at its keys, with the same times, interpolation (STEP stays STEP) and extrapolation.
// Consecutive rotation keys are kept on one hemisphere. Returns nullopt when some key is not a
// TRS (decompose_trs): such a channel stays element-wise.
std::optional<std::vector<Channel>> split_matrix_channel(const Channel& matrix);

}  // namespace skinbake
