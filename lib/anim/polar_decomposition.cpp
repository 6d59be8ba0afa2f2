#include "anim/polar_decomposition.h"

#include <algorithm>
#include <cmath>

namespace skinbake {
namespace {

double max_abs(const glm::dmat3& m) {
  double largest = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) largest = std::max(largest, std::abs(m[c][r]));
  return largest;
}

}  // namespace

PolarDecomposition polar_decompose(const glm::dmat3& a) {
  PolarDecomposition out;
  const double scale = max_abs(a);
  const double det = glm::determinant(a);
  // Below this the inverse in the iteration is meaningless (a joint scaled to nothing).
  if (scale == 0.0 || !std::isfinite(det) || std::abs(det) <= 1e-12 * scale * scale * scale) {
    out.stretch = a;
    out.singular = true;
    return out;
  }
  glm::dmat3 r = a;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const glm::dmat3 next = 0.5 * (r + glm::transpose(glm::inverse(r)));
    const double change = max_abs(next - r);
    r = next;
    if (change <= 1e-15) break;
  }
  if (det < 0.0) {  // r is a reflection: move it into the stretch's third axis
    r[2] = -r[2];
    out.reflected = true;
  }
  out.rotation = r;
  // S = R^T A exactly reproduces A (R is orthogonal); symmetrize away rounding in the
  // unreflected case, where S is symmetric by construction.
  glm::dmat3 s = glm::transpose(r) * a;
  if (!out.reflected) s = 0.5 * (s + glm::transpose(s));
  out.stretch = s;
  return out;
}

std::optional<TrsParts> decompose_trs(const glm::dmat4& m, double tolerance) {
  // Bottom row (column-major: the 4th element of every column) must be (0, 0, 0, 1).
  const double size = std::max({1.0, std::abs(m[3][0]), std::abs(m[3][1]), std::abs(m[3][2])});
  if (std::abs(m[0][3]) > 1e-6 || std::abs(m[1][3]) > 1e-6 || std::abs(m[2][3]) > 1e-6 ||
      std::abs(m[3][3] - 1.0) > 1e-6 * size)
    return std::nullopt;
  const PolarDecomposition polar = polar_decompose(glm::dmat3(m));
  if (polar.singular) return std::nullopt;
  const glm::dmat3& s = polar.stretch;
  const double limit = tolerance * max_abs(s);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (r != c && std::abs(s[c][r]) > limit) return std::nullopt;
  TrsParts parts;
  parts.translation = glm::dvec3(m[3]);
  parts.rotation = glm::normalize(glm::quat_cast(polar.rotation));
  parts.scale = glm::dvec3(s[0][0], s[1][1], s[2][2]);
  return parts;
}

}  // namespace skinbake
