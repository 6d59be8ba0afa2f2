#include "anim/matrix_keys.h"

#include "anim/polar_decomposition.h"

namespace skinbake {

std::optional<std::vector<Channel>> split_matrix_channel(const Channel& matrix) {
  std::vector<Channel> parts(3);
  const ChannelPath paths[3] = {ChannelPath::kTranslation, ChannelPath::kRotation,
                                ChannelPath::kScale};
  for (int i = 0; i < 3; ++i) {
    parts[i].node = matrix.node;
    parts[i].path = paths[i];
    parts[i].interpolation = matrix.interpolation;
    parts[i].times = matrix.times;
    parts[i].before = matrix.before;
    parts[i].after = matrix.after;
  }
  glm::dquat previous(1.0, 0.0, 0.0, 0.0);
  for (size_t k = 0; k < matrix.times.size(); ++k) {
    const glm::dmat4 key(glm::dvec4(matrix.values[4 * k]), glm::dvec4(matrix.values[4 * k + 1]),
                         glm::dvec4(matrix.values[4 * k + 2]),
                         glm::dvec4(matrix.values[4 * k + 3]));
    const std::optional<TrsParts> trs = decompose_trs(key);
    if (!trs) return std::nullopt;
    glm::dquat q = trs->rotation;
    if (k > 0 && glm::dot(q, previous) < 0.0) q = -q;  // same hemisphere as the key before
    previous = q;
    parts[0].values.emplace_back(glm::vec3(trs->translation), 0.0f);
    parts[1].values.emplace_back(q.x, q.y, q.z, q.w);
    parts[2].values.emplace_back(glm::vec3(trs->scale), 0.0f);
  }
  return parts;
}

}  // namespace skinbake
