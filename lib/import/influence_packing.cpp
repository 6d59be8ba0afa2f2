#include "import/influence_packing.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace skinbake {

void pack_influences(std::span<const std::uint32_t> joints, std::span<const float> weights,
                     std::array<std::uint16_t, kMaxInfluences>& packed_joints,
                     std::array<float, kMaxInfluences>& packed_weights, ImportReport& report) {
  std::vector<size_t> order;
  order.reserve(weights.size());
  for (size_t i = 0; i < weights.size(); ++i)
    if (weights[i] != 0.0f) order.push_back(i);
  // Largest first; stable so equal weights keep their slot order.
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return weights[a] > weights[b]; });

  const int nonzero = static_cast<int>(order.size());
  report.max_influences_in_file = std::max(report.max_influences_in_file, nonzero);
  if (nonzero > kMaxInfluences) {
    ++report.vertices_over_limit;
    report.dropped_influences += nonzero - kMaxInfluences;
  }
  packed_joints.fill(0);
  packed_weights.fill(0.0f);
  for (int slot = 0; slot < std::min(nonzero, kMaxInfluences); ++slot) {
    packed_joints[slot] = static_cast<std::uint16_t>(joints[order[slot]]);
    packed_weights[slot] = weights[order[slot]];
  }
}

}  // namespace skinbake
