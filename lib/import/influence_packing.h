// Fitting a vertex's skin influences into the scene model's kMaxInfluences slots; shared by
// every importer so that all formats drop and report influences the same way.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "scene/scene.h"

namespace skinbake {

// Keeps the kMaxInfluences largest non-zero weights of one vertex (ties: earlier slot first),
// unused slots get joint 0 / weight 0. Weights are not renormalized here (the skinners do it).
// Counts influences over the limit in `report`. joints and weights have the same length.
void pack_influences(std::span<const std::uint32_t> joints, std::span<const float> weights,
                     std::array<std::uint16_t, kMaxInfluences>& packed_joints,
                     std::array<float, kMaxInfluences>& packed_weights, ImportReport& report);

}  // namespace skinbake
